"""Tile edges as sampled geodesic arcs, for drawing the {p,q} tiling itself.

Every edge is a geodesic: an arc of a circle orthogonal to the unit circle (or a diameter).  Arcs
are sampled at equal angles about their circle's centre, with enough points that the distance
between the arc and each chord stays below ``pixel_size`` *as seen after the view* (a Möbius map
sends circles to circles, so sampling in view coordinates and mapping back keeps the points on the
edge).  An edge shared by two selected tiles is emitted once, by the tile that owns it in
:func:`tiler.group.adjacency.owned_edges` (the renderer's and the SVG writer's choice too).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.disc import compose_rows, mobius_rows
from tiler.group.adjacency import owned_edges
from tiler.group.tiles import Tiles, generators

__all__ = ["Edges", "edges"]


@dataclass(frozen=True)
class Edges:
    """Polylines, one per edge, packed: edge e is ``points[starts[e]:starts[e + 1]]``.

    ``frame`` says whether the points are in tiling coordinates (apply the view when drawing, like
    the tile matrices) or already in view coordinates.
    """

    points: np.ndarray
    starts: np.ndarray
    frame: str

    def __len__(self) -> int:
        return len(self.starts) - 1

    def polylines(self) -> list[np.ndarray]:
        """The edges as a list of complex arrays."""
        return np.split(self.points, self.starts[1:-1])


def edges(tiles: Tiles, pixel_size: float, *, view=None, frame: str = "tiling") -> Edges:
    """Edges of the given tiles as geodesic polylines with chord error below ``pixel_size``.

    Parameters
    ----------
    tiles : Tiles
        From :func:`tiler.group.tiles.tiles` (in symmetry modes, each tile counts once).
    pixel_size : float
        Largest allowed distance between an arc and its chords, in disc units after the view
        (1 px over the disc's radius in px).
    view : (2, 2) complex or View, optional
        Defaults to ``tiles.view``.
    frame : {"tiling", "view"}
        Return the points without the view (default, like ``tiles.matrices``) or with it.
    """
    pixel_size = float(pixel_size)
    if not (pixel_size > 0 and np.isfinite(pixel_size)):
        raise ValueError(f"pixel_size must be a positive number, got {pixel_size!r}")
    if frame not in ("tiling", "view"):
        raise ValueError(f"frame must be 'tiling' or 'view', got {frame!r}")
    g = generators(tiles.p, tiles.q)
    p = g.p
    V = np.asarray(getattr(view, "matrix", view) if view is not None else tiles.view, dtype=complex)
    va, vb = V[0, 0], V[0, 1]
    # each edge once, owned as the renderer owns it (exact neighbour lookup, no rounding)
    owned = owned_edges(tiles, np.asarray(tiles.a), np.asarray(tiles.b))
    wa, wb = compose_rows(va, vb, tiles.a[owned.tile], tiles.b[owned.tile])  # W = V · T
    u = mobius_rows(wa, wb, g.vertices[owned.side])
    w = mobius_rows(wa, wb, g.vertices[(owned.side + 1) % p])
    # circle orthogonal to the unit circle through u and w: 2 Re(u conj C) = |u|² + 1 (same for w)
    det = 2 * (u.real * w.imag - u.imag * w.real)
    ru = np.abs(u) ** 2 + 1
    rw = np.abs(w) ** 2 + 1
    with np.errstate(divide="ignore", invalid="ignore"):
        cx = (ru * w.imag - rw * u.imag) / det
        cy = (rw * u.real - ru * w.real) / det
        C = cx + 1j * cy
        r = np.sqrt(np.maximum(np.abs(C) ** 2 - 1, 0.0))
        tu = np.angle(u - C)
        dt = np.angle((w - C) / (u - C))
        sag = r * (1 - np.cos(0.5 * dt))
        step = 2 * np.arccos(np.clip(1 - pixel_size / r, -1.0, 1.0))
        nseg = np.ceil(np.abs(dt) / step)
    straight = ~np.isfinite(sag) | (sag <= pixel_size) | ~np.isfinite(nseg)
    nseg = np.where(straight, 1, nseg).astype(np.int64)
    npts = nseg + 1
    starts = np.zeros(len(npts) + 1, dtype=np.int64)
    np.cumsum(npts, out=starts[1:])
    e = np.repeat(np.arange(len(npts)), npts)
    k = np.arange(starts[-1]) - starts[e]
    t = k / nseg[e]
    pts = C[e] + r[e] * np.exp(1j * (tu[e] + dt[e] * t))
    lin = u[e] + (w[e] - u[e]) * t
    pts = np.where(straight[e], lin, pts)
    pts[starts[:-1]] = u
    pts[starts[1:] - 1] = w
    if frame == "tiling":
        # back through V⁻¹ = [[conj va, −vb], [−conj vb, va]]
        pts = mobius_rows(np.conj(va), -vb, pts)
    return Edges(points=pts, starts=starts, frame=frame)

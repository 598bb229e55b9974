"""Each edge of a tiling once: which tile draws it, as an instance of one base arc.

Drawing every tile's whole boundary draws each interior edge twice (once from each of the two
tiles sharing it), so its anti-aliased rim is blended twice and comes out bolder than an edge
drawn once (and twice the segments are spent). Here edge ``k`` of a tile (the geodesic arc from
its vertex ``k`` to vertex ``k + 1``) is drawn by exactly one tile: the tile across that edge
is looked up among the given tiles (by its predicted centre), and of two tiles sharing an edge
the one earlier in the tiles' arrays owns it; an edge whose neighbour is not among the tiles (the
selection's boundary) belongs to its only tile.

Every edge is the same geometry: the central tile's edge 0 moved to its own frame, where its
midpoint is 0 and the arc is a diameter segment (:func:`edge_arc`). The instance of edge ``k`` of
tile ``T`` is the map ``T · R(2πk/p) · E`` (``E`` the translation taking 0 to edge 0's midpoint),
so the per-instance culling and level of detail of :mod:`tiler.lod` see a tight bounding circle
about the edge and the width of a hyperbolic-width line at the edge's midpoint.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tiler import lod

__all__ = ["OwnedEdges", "edge_arc", "edge_frames", "edge_maps", "edge_motif", "owned_edges", "tile_rows"]

#: Segments of the finest level of the base arc (a power of two: every level keeps both ends).
SEGMENTS = 32
#: A predicted neighbour centre matches a tile's centre within this many hyperbolic units over
#: two (tile centres of any {p,q} lie at least 2 · inradius >= 1.09 apart; rounding is far below).
_MATCH = 0.05


@dataclass(frozen=True)
class OwnedEdges:
    """The edges drawn, one row each: ``tile[e]`` (a row of the tiles' arrays) draws its edge ``side[e]``."""

    tile: NDArray[np.int64]
    side: NDArray[np.int64]

    def __len__(self) -> int:
        return len(self.tile)


@lru_cache(maxsize=32)
def _frame(p: int, q: int) -> tuple[complex, complex, complex]:
    """``E``'s first row (ea, eb), and the centre of the central tile's neighbour across edge 0."""
    from core import regular

    m0 = complex(regular.edge_midpoint(p, q, 0))
    s = np.sqrt((1.0 - abs(m0)) * (1.0 + abs(m0)))
    ea, eb = 1.0 / s, m0 / s
    # the neighbour is the half-turn image of the tile about m0: its centre is E(m0)
    n0 = (ea * m0 + eb) / (np.conj(eb) * m0 + np.conj(ea))
    return complex(ea), complex(eb), complex(n0)


@lru_cache(maxsize=32)
def _arc(p: int, q: int, samples: int) -> NDArray[np.complex128]:
    from core import disc, regular

    ea, eb, _ = _frame(p, q)
    z = disc.geodesic(regular.vertex(p, q, 0), regular.vertex(p, q, 1), np.arange(samples + 1) / samples)
    # E⁻¹ = [[conj ea, −eb], [−conj eb, ea]]
    w = (np.conj(ea) * z - eb) / (-np.conj(eb) * z + ea)
    w.setflags(write=False)
    return w


def edge_arc(p: int, q: int, samples: int = SEGMENTS) -> NDArray[np.complex128]:
    """The base arc, an *open* polyline of ``samples + 1`` points: the central tile's edge 0 (vertex 0
    to vertex 1) in its own frame ``E⁻¹``, where it is a diameter segment centred at 0."""
    return _arc(int(p), int(q), int(samples))


def edge_frames(p: int, q: int) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """First rows ``(A[k], B[k])`` of ``R(2πk/p) · E``, k = 0 … p − 1: the base arc to the central
    tile's edge k."""
    ea, eb, _ = _frame(int(p), int(q))
    rot = np.exp(1j * np.pi * np.arange(p) / p)  # a of R(2πk/p)
    return rot * ea, rot * eb


def edge_motif(p: int, q: int) -> lod.Motif:
    """The base arc's levels of detail (open polylines) for :func:`tiler.lod.plan`."""
    return lod.Motif.from_curves([edge_arc(p, q)], closed=False)


def tile_rows(tiles: Any, ta: NDArray[np.complex128], tb: NDArray[np.complex128]) -> NDArray[np.int64]:
    """One row of the tiles' arrays per distinct tile (the first copy), in order.

    Rotated or reflected copies of the motif (symmetry modes) lie in the same tile: ``tiles.tile``
    says which rows belong together; without it, rows are grouped by their tile's centre.
    """
    tile_index = getattr(tiles, "tile", None)
    if tile_index is not None:
        _, first = np.unique(np.asarray(tile_index), return_index=True)
    else:
        centers = getattr(tiles, "centers", None)
        centers = tb / np.conj(ta) if centers is None else np.asarray(centers)
        keyc = np.round(np.column_stack([centers.real, centers.imag]) * 1e7).astype(np.int64)
        _, first = np.unique(keyc, axis=0, return_index=True)
    return np.sort(first).astype(np.int64)


def owned_edges(tiles: Any, ta: NDArray[np.complex128], tb: NDArray[np.complex128]) -> OwnedEdges:
    """The edges each tile draws so that every edge of the tiles is drawn exactly once.

    Parameters
    ----------
    tiles : Tiles
        Needs ``p`` and ``q``; uses ``tile`` (or the centres) to find the distinct tiles and
        ``view`` (the view the tiles were selected for, where they are best conditioned), if any.
    ta, tb : (N,) complex
        First rows of the tiles' maps (without the view).

    Returns
    -------
    OwnedEdges
        Rows ordered by tile, then by side.
    """
    from scipy.spatial import cKDTree

    p, q = int(tiles.p), int(tiles.q)
    rows = tile_rows(tiles, ta, tb)
    a, b = ta[rows], tb[rows]
    view = getattr(tiles, "view", None)
    if view is not None:
        v = np.asarray(getattr(view, "matrix", view), dtype=np.complex128)
        a, b = v[0, 0] * a + v[0, 1] * np.conj(b), v[0, 0] * b + v[0, 1] * np.conj(a)
    n = len(rows)
    if n == 0:
        return OwnedEdges(tile=np.zeros(0, np.int64), side=np.zeros(0, np.int64))
    _, _, n0 = _frame(p, q)
    nk = n0 * np.exp(2j * np.pi * np.arange(p) / p)  # neighbours' centres of the central tile
    centers = b / np.conj(a)
    pred = (a[:, None] * nk[None, :] + b[:, None]) / (np.conj(b)[:, None] * nk[None, :] + np.conj(a)[:, None])
    pred = pred.ravel()
    tree = cKDTree(np.column_stack([centers.real, centers.imag]))
    dist, j = tree.query(np.column_stack([pred.real, pred.imag]), k=1)
    r = np.abs(pred)
    found = dist <= _MATCH * (1.0 - r) * (1.0 + r)
    i = np.repeat(np.arange(n), p)
    own = ~found | (i < j)
    flat = np.flatnonzero(own)
    return OwnedEdges(tile=rows[flat // p], side=(flat % p).astype(np.int64))


def edge_maps(
    ta: NDArray[np.complex128], tb: NDArray[np.complex128], owned: OwnedEdges, p: int, q: int
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """First rows of the instance maps ``T · R(2πk/p) · E`` of the owned edges (``ta``, ``tb``: the
    tiles' maps, possibly already composed with a view)."""
    A, B = edge_frames(p, q)
    a, b = ta[owned.tile], tb[owned.tile]
    ka, kb = A[owned.side], B[owned.side]
    return a * ka + b * np.conj(kb), a * kb + b * np.conj(ka)

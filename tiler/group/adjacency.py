"""Tile adjacency: each edge of a tiling once, which tile owns it, and the map placing it.

Drawing every tile's whole boundary draws each interior edge twice (once from each of the two
tiles sharing it), so its anti-aliased rim is blended twice and comes out bolder than an edge
drawn once (and twice the segments are spent). Here edge ``k`` of a tile (the geodesic arc from
its vertex ``k`` to vertex ``k + 1``) is drawn by exactly one tile: the tile across that edge
is looked up among the given tiles (by its predicted centre), and of two tiles sharing an edge
the one earlier in the tiles' arrays owns it; an edge whose neighbour is not among the tiles (the
selection's boundary) belongs to its only tile. The lookup (:func:`neighbours`) is a hash grid,
or a kd-tree for tiles too far out for the grid's float64 coordinates.

Every edge is the same geometry: the central tile's edge 0 moved to its own frame, where its
midpoint is 0 and the arc is a diameter segment (:func:`edge_arc`). The instance of edge ``k`` of
tile ``T`` is the map ``T · R(2πk/p) · E`` (``E`` the translation taking 0 to edge 0's midpoint),
so the per-instance culling and level of detail of :mod:`tiler.render.lod` see a tight bounding circle
about the edge and the width of a hyperbolic-width line at the edge's midpoint.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core.disc import compose_rows, mobius_rows

__all__ = ["OwnedEdges", "edge_frame", "edge_frames", "edge_maps", "neighbours", "owned_edges", "tile_rows"]

#: A predicted neighbour centre matches a tile's centre within this many hyperbolic units over
#: two (tile centres of any {p,q} lie at least 2 · inradius >= 1.09 apart; rounding is far below).
_MATCH = 0.05
#: The hash grid of :func:`neighbours` is used while the hyperboloid coordinates stay below this.
_GRID_REACH = 1e6


@dataclass(frozen=True)
class OwnedEdges:
    """The edges drawn, one row each: ``tile[e]`` (a row of the tiles' arrays) draws its edge ``side[e]``."""

    tile: NDArray[np.int64]
    side: NDArray[np.int64]

    def __len__(self) -> int:
        return len(self.tile)


@lru_cache(maxsize=32)
def edge_frame(p: int, q: int) -> tuple[complex, complex, complex]:
    """``E``'s first row (ea, eb), and the centre of the central tile's neighbour across edge 0."""
    from core import regular

    m0 = complex(regular.edge_midpoint(p, q, 0))
    s = np.sqrt((1.0 - abs(m0)) * (1.0 + abs(m0)))
    ea, eb = 1.0 / s, m0 / s
    # the neighbour is the half-turn image of the tile about m0: its centre is E(m0)
    n0 = mobius_rows(ea, eb, m0)
    return complex(ea), complex(eb), complex(n0)


def edge_frames(p: int, q: int) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """First rows ``(A[k], B[k])`` of ``R(2πk/p) · E``, k = 0 … p − 1: the base arc to the central
    tile's edge k."""
    ea, eb, _ = edge_frame(int(p), int(q))
    rot = np.exp(1j * np.pi * np.arange(p) / p)  # a of R(2πk/p)
    return rot * ea, rot * eb


def tile_rows(tiles: Any, ta: NDArray[np.complex128], tb: NDArray[np.complex128]) -> NDArray[np.int64]:
    """One row of the tiles' arrays per distinct tile (the first copy), in order.

    Rotated or reflected copies of the motif (symmetry modes) lie in the same tile: ``tiles.tile``
    says which rows belong together; without it, rows whose tile centres coincide (within a small
    hyperbolic distance: distinct tiles' centres are >= 1.09 apart) are one tile.
    """
    tile_index = getattr(tiles, "tile", None)
    if tile_index is not None:
        _, first = np.unique(np.asarray(tile_index), return_index=True)
        return np.sort(first).astype(np.int64)
    from scipy.spatial import cKDTree

    centers = getattr(tiles, "centers", None)
    centers = tb / np.conj(ta) if centers is None else np.asarray(centers, dtype=np.complex128).ravel()
    n = len(centers)
    if n == 0:
        return np.zeros(0, np.int64)
    pts = np.column_stack([centers.real, centers.imag])
    # the copies of a tile (at most 2p) are each other's nearest centres
    k = min(n, 2 * int(getattr(tiles, "p", 16)) + 1)
    dist, idx = cKDTree(pts).query(pts, k=k)
    dist, idx = dist.reshape(n, k), idx.reshape(n, k)
    r = np.abs(centers)
    same = dist <= (_MATCH * (1.0 - r) * (1.0 + r))[:, None]
    rep = np.where(same, idx, n).min(axis=1)  # the first row of the tile (a row is its own copy)
    return np.flatnonzero(rep == np.arange(n)).astype(np.int64)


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
    p, q = int(tiles.p), int(tiles.q)
    rows = tile_rows(tiles, ta, tb)
    a, b = ta[rows], tb[rows]
    view = getattr(tiles, "view", None)
    if view is not None:
        v = np.asarray(getattr(view, "matrix", view), dtype=np.complex128)
        a, b = compose_rows(v[0, 0], v[0, 1], a, b)
    n = len(rows)
    if n == 0:
        return OwnedEdges(tile=np.zeros(0, np.int64), side=np.zeros(0, np.int64))
    _, _, n0 = edge_frame(p, q)
    nk = n0 * np.exp(2j * np.pi * np.arange(p) / p)  # neighbours' centres of the central tile
    centers = b / np.conj(a)
    pred = mobius_rows(a[:, None], b[:, None], nk[None, :])
    j = neighbours(centers, pred.ravel(), p, q)
    i = np.repeat(np.arange(n), p)
    own = (j < 0) | (i < j)
    flat = np.flatnonzero(own)
    return OwnedEdges(tile=rows[flat // p], side=(flat % p).astype(np.int64))


def _plane(w: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """The hyperboloid model's horizontal coordinates ``2w / (1 − |w|²)`` (as a complex number)."""
    r = np.abs(w)
    return 2.0 * w / ((1.0 - r) * (1.0 + r))


def neighbours(centers: NDArray[np.complex128], points: NDArray[np.complex128], p: int, q: int,
               method: str = "auto") -> NDArray[np.int64]:
    """For each point, the index of the tile centre at it (within a small hyperbolic distance), else −1.

    Tile centres of {p,q} lie at least ``D = 2 · inradius`` apart. ``"grid"``: a hash grid of cell
    ``D / 2`` in the hyperboloid's horizontal coordinates ``X``, where Euclidean distances are
    never shorter than hyperbolic ones, so no cell holds two centres; a point's centre is in the
    point's cell or, for a point within 1/16 cell of a side, possibly across it. Used while
    float64 keeps ``X`` exact to far below that margin (``|X| <= 1e6``, within hyperbolic
    distance ~14 of the origin: errors there are ~1e-3 cell). ``"tree"``: a kd-tree on the
    disc's coordinates (2-3x slower, exact at any scale). ``"auto"``: the grid where it applies.
    """
    from core import regular

    if method not in ("auto", "grid", "tree"):
        raise ValueError(f"method must be 'auto', 'grid' or 'tree', got {method!r}")
    r = np.abs(points)
    tol = _MATCH * (1.0 - r) * (1.0 + r)
    xc, xp = _plane(centers), _plane(points)
    if method == "grid" or (method == "auto" and max(np.max(np.abs(xc)), np.max(np.abs(xp))) <= _GRID_REACH):
        h = float(regular.inradius(p, q))
        off = int(_GRID_REACH / h) + 4
        span = 2 * off + 1

        def key(ix, iy):
            return (ix + off) * span + (iy + off)

        keys = key(np.floor(xc.real / h).astype(np.int64), np.floor(xc.imag / h).astype(np.int64))
        order = np.argsort(keys)
        sk = keys[order]

        def look(sel, ix, iy):
            k = key(ix, iy)
            pos = np.minimum(np.searchsorted(sk, k), len(sk) - 1)
            cand = order[pos]
            hit = (sk[pos] == k) & (np.abs(points[sel] - centers[cand]) <= tol[sel])
            j[sel[hit]] = cand[hit]

        fx, fy = xp.real / h, xp.imag / h
        ix, iy = np.floor(fx).astype(np.int64), np.floor(fy).astype(np.int64)
        j = np.full(len(points), -1, np.int64)
        look(np.arange(len(points)), ix, iy)
        # a point this near a cell's side may have its centre across it
        ex, ey = fx - ix, fy - iy
        sx = np.where(ex < 1 / 16, -1, np.where(ex > 15 / 16, 1, 0))
        sy = np.where(ey < 1 / 16, -1, np.where(ey > 15 / 16, 1, 0))
        for use_x, use_y in ((1, 0), (0, 1), (1, 1)):  # across a side, or a corner
            sel = np.flatnonzero((j < 0) & ((sx != 0) | (not use_x)) & ((sy != 0) | (not use_y)))
            if len(sel):
                look(sel, ix[sel] + use_x * sx[sel], iy[sel] + use_y * sy[sel])
        return j
    from scipy.spatial import cKDTree

    tree = cKDTree(np.column_stack([centers.real, centers.imag]))
    dist, j = tree.query(np.column_stack([points.real, points.imag]), k=1)
    return np.where(dist <= tol, j, -1).astype(np.int64)


def edge_maps(
    ta: NDArray[np.complex128], tb: NDArray[np.complex128], owned: OwnedEdges, p: int, q: int
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """First rows of the instance maps ``T · R(2πk/p) · E`` of the owned edges (``ta``, ``tb``: the
    tiles' maps, possibly already composed with a view)."""
    A, B = edge_frames(p, q)
    a, b = ta[owned.tile], tb[owned.tile]
    ka, kb = A[owned.side], B[owned.side]
    return compose_rows(a, b, ka, kb)

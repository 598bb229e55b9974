"""Triangulated interiors of a motif (one closed curve or a network of several), for filling.

Fill rule: **even–odd**. A point is inside when a ray from it crosses the motif's curves an odd
number of times, whatever their orientation and whether they cross themselves or each other.
Even–odd (not nonzero) because every curve is turned counterclockwise, so a hole drawn as a
curve inside another has winding number 2 and would fill under nonzero; under even–odd it stays
a hole, and every point of every curve lies on the boundary between inside and outside (so an
outline, or an anti-aliasing rim drawn along the curves, always follows the fill's edge). The
SVG writer (:mod:`tiler.render.svg`) uses ``fill-rule="evenodd"``, so both outputs agree.

How (details in :func:`triangulate`): curves that cross or touch are resolved into simple,
non-crossing rings by Clipper (pyclipper, an even–odd union on an integer grid of 2⁻²⁹, far
below a pixel), which also handles touching and overlapping edges. Small motifs are then
ear-clipped (mapbox-earcut, exact on simple rings and fastest at that size, but growing like n²
on finely sampled curves), and ear clipping's slivers are flipped into the constrained Delaunay
triangulation of the same polygon (Lawson's flips; llvmpipe fills fat triangles faster). Large
ones become a constrained Delaunay triangulation of the edges (Shewchuk's Triangle, divide and
conquer, O(n log n)) whose triangles are kept by parity, flooding the triangulation from its
hull and toggling across every constrained edge; Triangle itself splits edges that cross
properly, so there Clipper is needed only for degenerate contacts. The same triangles are drawn
for every tile, mirrored copies included (fill triangles are drawn without face culling, so a
copy's orientation does not matter); a Möbius map keeps which side of each vertex triple is
which except for near-degenerate slivers, whose error stays far below a pixel.
"""

from __future__ import annotations

import numpy as np
from core.compiling import Notice
from numba import njit
from numpy.typing import NDArray

__all__ = ["contains", "resolve", "triangulate", "SCALE", "NOTICE"]

#: The first fill in a fresh install compiles this module's numba kernels (about 9 s of CPU on the
#: 2-core build machine, after the solver's): said once on stderr.
NOTICE = Notice("the fill triangulation", "5-15 s", lambda: _delaunay_flips)

#: Clipper works on integers: curve coordinates (inside the unit disc) are rounded to multiples
#: of 1/SCALE. 2**29 keeps every coordinate below Clipper's 2**30 fast-arithmetic range.
SCALE = float(1 << 29)


def contains(polygon: NDArray[np.complex128], points: NDArray[np.complex128]) -> NDArray[np.bool_]:
    """Even–odd point-in-polygon test (crossings of a horizontal ray), vectorized over points."""
    z = np.asarray(points, dtype=np.complex128).reshape(-1, 1)
    p = np.asarray(polygon, dtype=np.complex128).reshape(1, -1)
    q = np.roll(p, -1, axis=1)
    y, py, qy = z.imag, p.imag, q.imag
    straddle = (py > y) != (qy > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = p.real + (y - py) * (q.real - p.real) / (qy - py)
    crossings = np.count_nonzero(straddle & (z.real < x_cross), axis=1)
    return (crossings % 2 == 1).reshape(np.shape(points))


def _check(curves: list) -> list[NDArray[np.complex128]]:
    out = []
    for k, c in enumerate(curves):
        arr = np.asarray(c)
        if arr.ndim == 2 and arr.shape[1] == 2 and not np.iscomplexobj(arr):
            arr = arr[:, 0] + 1j * arr[:, 1]
        arr = np.asarray(arr, dtype=np.complex128).ravel()
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"fill: curve {k} has non-finite vertices")
        if arr.size and np.max(np.abs(arr)) > 1.0:
            raise ValueError(f"fill: curve {k} leaves the closed unit disc (max |z| = {float(np.max(np.abs(arr))):.6g})")
        out.append(arr)
    return out


def _grid(curves: list[NDArray[np.complex128]]) -> list[list[list[int]]]:
    """The curves with at least 3 vertices on Clipper's integer grid, as the lists pyclipper takes."""
    return [np.rint(np.column_stack([c.real, c.imag]) * SCALE).astype(np.int64).tolist() for c in curves if len(c) >= 3]


def _clipper(curves: list[NDArray[np.complex128]], tree: bool):
    import pyclipper

    pc = pyclipper.Pyclipper()
    added = False
    for ring in _grid(curves):
        try:
            pc.AddPath(ring, pyclipper.PT_SUBJECT, True)
            added = True
        except pyclipper.ClipperException:
            continue  # a ring of zero area (all vertices collinear or equal) bounds nothing
    if not added:
        return None
    run = pc.Execute2 if tree else pc.Execute
    return run(pyclipper.CT_UNION, pyclipper.PFT_EVENODD, pyclipper.PFT_EVENODD)


def resolve(curves: list[NDArray[np.complex128]]) -> list[NDArray[np.int64]]:
    """The even–odd interior of ``curves`` as simple rings on Clipper's integer grid.

    Parameters
    ----------
    curves : list of (n,) complex arrays
        Closed curves (closed implicitly), inside the closed unit disc; they may cross
        themselves and each other. Curves with fewer than 3 vertices bound nothing.

    Returns
    -------
    list of (m, 2) int64 arrays
        Rings in units of ``1 / SCALE`` that do not cross (they may touch at vertices): outer
        boundaries counterclockwise, holes clockwise, their even–odd interior the curves'.

    Raises
    ------
    ValueError
        For non-finite vertices or vertices outside the closed unit disc.
    """
    rings = _clipper(_check(curves), tree=False)
    return [np.asarray(r, dtype=np.int64) for r in rings or () if len(r) >= 3]


@njit(cache=True)
def _flood(neighbors: NDArray[np.int32], wall: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Parity of each triangle: 0 on the outer side of the hull, toggled across each wall.

    ``neighbors[t, k]`` is the triangle across the edge opposite corner k of t (−1: the hull);
    ``wall[t, k]``: that edge lies on a ring.
    """
    n = neighbors.shape[0]
    parity = np.full(n, -1, np.int8)
    stack = np.empty(n, np.int64)
    top = 0
    for t in range(n):
        for k in range(3):
            if neighbors[t, k] < 0 and parity[t] < 0:
                parity[t] = 1 if wall[t, k] else 0
                stack[top] = t
                top += 1
        while top > 0:
            top -= 1
            s = stack[top]
            for k in range(3):
                j = neighbors[s, k]
                if j >= 0 and parity[j] < 0:
                    parity[j] = parity[s] ^ (1 if wall[s, k] else 0)
                    stack[top] = j
                    top += 1
    return parity == 1


def _segments(xy: NDArray, lengths: list[int]) -> tuple[NDArray[np.float64], NDArray[np.int32], bool]:
    """Unique vertices of closed rings ``xy`` (concatenated, ``lengths`` each) and their edges as
    index pairs, an edge walked an even number of times dropped (it separates nothing under
    even–odd); plus whether any position repeated."""
    xy = np.ascontiguousarray(xy)
    rows = xy.view(np.dtype((np.void, xy.dtype.itemsize * 2))).ravel()
    _, first, index = np.unique(rows, return_index=True, return_inverse=True)
    index = index.ravel()
    points = xy[first].astype(np.float64)
    ends = np.cumsum(lengths)
    nxt = np.arange(1, len(xy) + 1)
    nxt[ends - 1] = ends - np.asarray(lengths)
    a, b = index, index[nxt]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    key, mult = np.unique(lo[lo != hi].astype(np.int64) * len(points) + hi[lo != hi], return_counts=True)
    key = key[mult % 2 == 1]
    segments = np.column_stack([key // len(points), key % len(points)]).astype(np.int32)
    return points, segments, len(points) < len(xy)


def _cdt(points: NDArray[np.float64], segments: NDArray[np.int32], strict: bool) -> tuple[NDArray[np.float64], NDArray[np.int64]] | None:
    """Constrained Delaunay triangulation of ``segments`` kept by even–odd parity.

    Triangle splits segments where they cross, adding the crossing points. The parity flood is
    exact when every added vertex is a proper crossing of exactly two segments and no segment
    passes through another's vertex or overlaps it; that shows in the counts (each crossing adds
    one vertex and two subsegments, every subsegment between two input vertices is an input
    segment). Otherwise this returns None (``strict``: raises) and the caller resolves with Clipper.
    """
    import triangle

    if len(segments) < 3:
        return points[:0], np.zeros((0, 3), np.int64)
    out = triangle.triangulate({"vertices": points, "segments": segments}, "pnQ")
    n_in, n_out = len(points), len(out["vertices"])
    sub = np.sort(out["segments"].astype(np.int64), axis=1)
    nv = n_out  # key base: edge (i, j), i < j, as i * nv + j
    s = np.sort(segments.astype(np.int64), axis=1)
    in_key = np.sort(s[:, 0] * nv + s[:, 1])
    sub_key = sub[:, 0] * nv + sub[:, 1]
    old = sub[:, 1] < n_in  # both ends input vertices (sorted pair: the larger one decides)
    exact = len(sub) == len(segments) + 2 * (n_out - n_in)
    if exact and np.any(old):
        pos = np.minimum(np.searchsorted(in_key, sub_key[old]), len(in_key) - 1)
        exact = bool(np.all(in_key[pos] == sub_key[old]))
    if not exact:
        if strict:
            raise RuntimeError("fill: Triangle split the resolved rings (they should not cross)")
        return None
    tri = out["triangles"].astype(np.int64)
    e0, e1 = np.roll(tri, -1, axis=1), np.roll(tri, -2, axis=1)  # the edge opposite corner k
    edge_key = np.minimum(e0, e1) * nv + np.maximum(e0, e1)
    sub_key.sort()
    pos = np.minimum(np.searchsorted(sub_key, edge_key), len(sub_key) - 1)
    inside = _flood(out["neighbors"].astype(np.int32), sub_key[pos] == edge_key)
    return out["vertices"], tri[inside]


@njit(cache=True)
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True)
def _delaunay_flips(xy: NDArray[np.float64], tri: NDArray[np.int64]) -> NDArray[np.int64]:
    """Lawson's edge flips: turn a triangulation of a polygon (with holes) into its constrained
    Delaunay triangulation, same vertices, same boundary edges, same covered region.

    Ear clipping leaves long slivers fanned across the motif; llvmpipe rasterizes a triangle at a
    cost that grows with its perimeter in tiles and blocks, not with its area, so the fatter
    triangles of the same polygon fill faster. An interior edge (shared by two triangles) is
    flipped while the far vertex of one lies strictly inside the other's circumcircle and the
    quadrilateral is strictly convex; boundary edges (one triangle) are never touched. Each
    flip increases the sorted angle vector, so this terminates; a cap guards against rounding.
    """
    t_count = tri.shape[0]
    out = tri.copy()
    for t in range(t_count):  # counterclockwise, so that neighbours walk each shared edge oppositely
        a, b, c = out[t, 0], out[t, 1], out[t, 2]
        if _orient(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1], xy[c, 0], xy[c, 1]) < 0.0:
            out[t, 1], out[t, 2] = c, b
    # nbr[t, i]: the triangle across the edge out[t, i] -> out[t, (i + 1) % 3] (-1: the boundary),
    # found through each vertex's outgoing edges (compressed rows: no hashing)
    n_v = xy.shape[0]
    start = np.zeros(n_v + 1, np.int64)
    for t in range(t_count):
        for i in range(3):
            start[out[t, i] + 1] += 1
    for v in range(n_v):
        start[v + 1] += start[v]
    fill_at = start[:-1].copy()
    head = np.empty(3 * t_count, np.int64)  # the edge's end vertex
    edge = np.empty(3 * t_count, np.int64)  # t * 3 + i
    for t in range(t_count):
        for i in range(3):
            u = out[t, i]
            head[fill_at[u]] = out[t, (i + 1) % 3]
            edge[fill_at[u]] = t * 3 + i
            fill_at[u] += 1
    nbr = np.full((t_count, 3), -1, np.int64)
    for t in range(t_count):
        for i in range(3):
            u, v = out[t, i], out[t, (i + 1) % 3]
            for k in range(start[v], start[v + 1]):  # the neighbour walks the edge as v -> u
                if head[k] == u:
                    nbr[t, i] = edge[k] // 3
                    break
    stack = np.empty(3 * t_count + 16, np.int64)
    top = 0
    for t in range(t_count):
        for i in range(3):
            if nbr[t, i] > t:
                stack[top] = t * 3 + i
                top += 1
    budget = 20 * t_count + 100
    while top > 0 and budget > 0:
        top -= 1
        t1, i1 = stack[top] // 3, stack[top] % 3
        t2 = nbr[t1, i1]
        if t2 < 0:
            continue
        a, b, c = out[t1, i1], out[t1, (i1 + 1) % 3], out[t1, (i1 + 2) % 3]
        i2 = 0
        while out[t2, i2] != b:
            i2 += 1
        d = out[t2, (i2 + 2) % 3]
        # in-circle test of d against the counterclockwise (a, b, c), relative to d
        adx, ady = xy[a, 0] - xy[d, 0], xy[a, 1] - xy[d, 1]
        bdx, bdy = xy[b, 0] - xy[d, 0], xy[b, 1] - xy[d, 1]
        cdx, cdy = xy[c, 0] - xy[d, 0], xy[c, 1] - xy[d, 1]
        ad2, bd2, cd2 = adx * adx + ady * ady, bdx * bdx + bdy * bdy, cdx * cdx + cdy * cdy
        det = (adx * (bdy * cd2 - bd2 * cdy) - ady * (bdx * cd2 - bd2 * cdx) + ad2 * (bdx * cdy - bdy * cdx))
        scale = (abs(adx * (bdy * cd2)) + abs(adx * (bd2 * cdy)) + abs(ady * (bdx * cd2)) + abs(ady * (bd2 * cdx))
                 + abs(ad2 * (bdx * cdy)) + abs(ad2 * (bdy * cdx)))
        if not det > 1e-12 * scale:
            continue
        ax, ay, bx, by = xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1]
        cx, cy, dx, dy = xy[c, 0], xy[c, 1], xy[d, 0], xy[d, 1]
        if not (_orient(ax, ay, dx, dy, cx, cy) > 0.0 and _orient(dx, dy, bx, by, cx, cy) > 0.0):
            continue  # not strictly convex: the flip would fold a triangle over
        n_bc, n_ca = nbr[t1, (i1 + 1) % 3], nbr[t1, (i1 + 2) % 3]
        n_ad, n_db = nbr[t2, (i2 + 1) % 3], nbr[t2, (i2 + 2) % 3]
        out[t1, 0], out[t1, 1], out[t1, 2] = c, a, d
        nbr[t1, 0], nbr[t1, 1], nbr[t1, 2] = n_ca, n_ad, t2
        out[t2, 0], out[t2, 1], out[t2, 2] = d, b, c
        nbr[t2, 0], nbr[t2, 1], nbr[t2, 2] = n_db, n_bc, t1
        if n_ad >= 0:  # its edge d -> a now borders t1
            for k in range(3):
                if out[n_ad, k] == d and out[n_ad, (k + 1) % 3] == a:
                    nbr[n_ad, k] = t1
        if n_bc >= 0:  # its edge c -> b now borders t2
            for k in range(3):
                if out[n_bc, k] == c and out[n_bc, (k + 1) % 3] == b:
                    nbr[n_bc, k] = t2
        if top + 4 > stack.shape[0]:
            stack = np.concatenate((stack, np.empty_like(stack)))
        for e in (t1 * 3, t1 * 3 + 1, t2 * 3, t2 * 3 + 1):
            stack[top] = e
            top += 1
        budget -= 1
    return out


def _earcut(tree) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Ear clipping of each outer ring of a Clipper PolyTree with its holes (exact: the rings are simple)."""
    import mapbox_earcut

    pts, tris, base = [], [], 0
    stack = list(tree.Childs)
    while stack:
        node = stack.pop()  # an outer boundary
        rings = [node.Contour] + [h.Contour for h in node.Childs]
        for hole in node.Childs:
            stack.extend(hole.Childs)
        verts = np.concatenate([np.asarray(r, dtype=np.float64) for r in rings])
        ends = np.cumsum([len(r) for r in rings]).astype(np.uint32)
        local = mapbox_earcut.triangulate_float64(verts, ends).astype(np.int64)
        pts.append(verts)
        tris.append(local + base)
        base += len(verts)
    if not pts:
        return np.zeros((0, 2)), np.zeros((0, 3), np.int64)
    return np.concatenate(pts), np.concatenate(tris).reshape(-1, 3)


def _any_contact(xy: NDArray[np.float64], starts: NDArray[np.int64], ends: NDArray[np.int64]) -> bool:
    """Whether any two edges of the closed rings ``xy[starts[r]:ends[r]]`` meet other than at the
    vertex two consecutive edges share (or nearly: within 1e-12, so the answer errs towards True).

    Edges are swept in order of their smallest x; each is compared with those starting within its
    x-range, so this costs O(n log n + n c), c the edges a vertical line meets. The sort is numpy's
    (numba's own argsort would add seconds to the first run's compile).
    """
    xy = np.ascontiguousarray(xy, dtype=np.float64)
    n = xy.shape[0]
    nxt = np.empty(n, np.int64)
    prv = np.empty(n, np.int64)
    for s, e in zip(np.asarray(starts, np.int64), np.asarray(ends, np.int64)):  # a ring per curve: few
        nxt[s:e] = np.roll(np.arange(s, e), -1)
        prv[s:e] = np.roll(np.arange(s, e), 1)
    lox = np.minimum(xy[:, 0], xy[nxt, 0])
    return _any_contact_sorted(xy, nxt, prv, np.argsort(lox))


@njit(cache=True)
def _any_contact_sorted(xy, nxt, prv, order) -> bool:
    """:func:`_any_contact`'s sweep, given each vertex's next and previous one in its ring and the
    edges' order by their smallest x."""
    n = xy.shape[0]
    ax, ay = xy[:, 0], xy[:, 1]
    bx, by = ax[nxt], ay[nxt]
    lox, hix = np.minimum(ax, bx), np.maximum(ax, bx)
    loy, hiy = np.minimum(ay, by), np.maximum(ay, by)
    eps = 1e-12
    for p in range(n):
        i = order[p]
        ux, uy = bx[i] - ax[i], by[i] - ay[i]
        if ux == 0.0 and uy == 0.0:
            return True  # a repeated vertex
        for q in range(p + 1, n):
            j = order[q]
            if lox[j] > hix[i] + eps:
                break
            if loy[j] > hiy[i] + eps or loy[i] > hiy[j] + eps:
                continue
            vx, vy = bx[j] - ax[j], by[j] - ay[j]
            if j == nxt[i] or j == prv[i]:
                # consecutive edges meet at their shared vertex; they overlap only folding back
                if nxt[j] == i and prv[j] == i:
                    return True  # a two-vertex ring
                if abs(ux * vy - uy * vx) <= eps and ux * vx + uy * vy < 0.0:
                    return True
                continue
            d1 = vx * (ay[i] - ay[j]) - vy * (ax[i] - ax[j])
            d2 = vx * (by[i] - ay[j]) - vy * (bx[i] - ax[j])
            if (d1 > eps and d2 > eps) or (d1 < -eps and d2 < -eps):
                continue
            d3 = ux * (ay[j] - ay[i]) - uy * (ax[j] - ax[i])
            d4 = ux * (by[j] - ay[i]) - uy * (bx[j] - ax[i])
            if (d3 > eps and d4 > eps) or (d3 < -eps and d4 < -eps):
                continue
            return True
    return False


def _earcut_nested(curves: list[NDArray[np.complex128]]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Ear clipping of curves that neither cross nor touch: a curve inside an odd number of others
    is a hole of the curve directly around it (even–odd for such curves)."""
    import mapbox_earcut

    k = len(curves)
    inside = np.zeros((k, k), bool)  # inside[i, j]: curve j lies inside curve i
    for j in range(k):
        for i in range(k):
            if i != j:
                inside[i, j] = contains(curves[i], curves[j][:1])[0]
    depth = inside.sum(axis=0)
    offsets = np.cumsum([0] + [len(c) for c in curves])
    points = np.concatenate(curves)
    tris = []
    for i in np.flatnonzero(depth % 2 == 0):
        rings = [i] + [j for j in range(k) if inside[i, j] and depth[j] == depth[i] + 1]
        verts = np.concatenate([curves[r] for r in rings])
        ends = np.cumsum([len(curves[r]) for r in rings]).astype(np.uint32)
        local = mapbox_earcut.triangulate_float64(np.column_stack([verts.real, verts.imag]), ends).astype(np.int64)
        glob = np.concatenate([np.arange(offsets[r], offsets[r + 1]) for r in rings])
        tris.append(glob[local])
    tri = np.concatenate(tris).reshape(-1, 3) if tris else np.zeros((0, 3), np.int64)
    return np.column_stack([points.real, points.imag]), tri


#: Up to this many vertices in all, the rings Clipper resolves are ear-clipped (fast for small
#: polygons, but quadratic in the worst case); above it the constrained Delaunay path is used.
EARCUT_MAX = 4096


def triangulate(curves: list[NDArray[np.complex128]]) -> tuple[NDArray[np.float64], NDArray[np.uint32]]:
    """Triangles covering the even–odd interior of ``curves`` (module docstring).

    Curves that neither cross nor touch (checked by a sweep, :func:`_any_contact`) need no
    resolving: up to :data:`EARCUT_MAX` vertices they are ear-clipped as they are, each outer
    curve with its holes. Otherwise, up to :data:`EARCUT_MAX` vertices, Clipper resolves them into
    simple rings and earcut triangulates each outer ring with its holes. Above it, Triangle's
    constrained Delaunay triangulation of the curves' edges is kept by parity directly when the
    curves only cross properly (Triangle adds the crossing points), and of Clipper's rings
    otherwise (touching or overlapping edges, a curve through another's vertex).

    Parameters
    ----------
    curves : list of (n,) complex arrays
        Closed curves (closed implicitly) inside the closed unit disc; they may cross themselves
        and each other, touch, or repeat edges. Curves with fewer than 3 vertices bound nothing.

    Returns
    -------
    points : (V, 2) float64
        Triangle vertices: the curves' vertices (on the Clipper path rounded to multiples of
        ``1 / SCALE``, repeated and collinear ones merged) and the points where curves cross.
    indices : (3 T,) uint32
        Vertex indices into ``points``, three per triangle.

    Raises
    ------
    ValueError
        For non-finite vertices or vertices outside the closed unit disc.
    """
    curves = [c for c in _check(curves) if len(c) >= 3]
    if not curves:
        return np.zeros((0, 2), np.float64), np.zeros(0, np.uint32)
    NOTICE()
    total = sum(len(c) for c in curves)
    z = np.concatenate(curves)
    xy = np.column_stack([z.real, z.imag])
    ends = np.cumsum([len(c) for c in curves])
    simple = not _any_contact(xy, ends - np.array([len(c) for c in curves]), ends)
    out = None
    if simple and total <= EARCUT_MAX:
        out = _earcut_nested(curves)  # the common case: no crossings, nothing to resolve
    elif total <= EARCUT_MAX:
        tree = _clipper(curves, tree=True)
        if tree is not None:
            pts, tri = _earcut(tree)
            out = pts / SCALE, tri
    else:
        points, segments, repeated = _segments(xy, [len(c) for c in curves])
        if not repeated:
            out = _cdt(points, segments, strict=False)
        if out is None:
            rings = resolve(curves)
            if rings:
                points, segments, _ = _segments(np.concatenate(rings), [len(r) for r in rings])
                pts, tri = _cdt(points, segments, strict=True)
                out = pts / SCALE, tri
    if out is None:
        return np.zeros((0, 2), np.float64), np.zeros(0, np.uint32)
    points = np.asarray(out[0], np.float64)
    tri = out[1].reshape(-1, 3).astype(np.int64)
    if total <= EARCUT_MAX and len(tri):
        tri = _delaunay_flips(np.ascontiguousarray(points), tri)  # ear clipping's slivers -> fat triangles
    return points, tri.ravel().astype(np.uint32)

"""Triangulated interiors of a motif (one closed curve or a network of several), for filling.

Each curve is a polygon (closed implicitly). Interiors follow the even–odd rule for curves that
do not cross each other: a curve inside an odd number of others is a hole of the curve directly
around it. Triangulation is mapbox-earcut's (ear clipping with hole bridging). The same
triangles are drawn for every tile: a Möbius map keeps which side of each vertex triple is
which except for near-degenerate slivers, whose error stays far below a pixel.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["contains", "triangulate"]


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


def triangulate(curves: list[NDArray[np.complex128]]) -> tuple[NDArray[np.float64], NDArray[np.uint32]]:
    """Triangles covering the even–odd interior of ``curves``.

    Returns
    -------
    points : (V, 2) float64
        All curves' vertices, curve after curve, in the order given.
    indices : (3 T,) uint32
        Vertex indices into ``points``, three per triangle.
    """
    curves = [np.asarray(c, dtype=np.complex128).ravel() for c in curves]
    import mapbox_earcut

    offsets = np.cumsum([0] + [len(c) for c in curves])
    points = np.concatenate(curves) if curves else np.zeros(0, np.complex128)
    # nesting depth of each curve = how many other curves contain its first vertex
    depth = np.zeros(len(curves), dtype=int)
    parent = [-1] * len(curves)
    for j, cj in enumerate(curves):
        if len(cj) < 3:
            continue
        for i, ci in enumerate(curves):
            if i != j and len(ci) >= 3 and contains(ci, cj[:1])[0]:
                depth[j] += 1
    for j in range(len(curves)):
        # the parent of a hole is the containing curve of depth one less
        if depth[j] % 2 == 1:
            for i in range(len(curves)):
                if i != j and depth[i] == depth[j] - 1 and contains(curves[i], curves[j][:1])[0]:
                    parent[j] = i
                    break
    out = []
    for i, ci in enumerate(curves):
        if len(ci) < 3 or depth[i] % 2 == 1:
            continue
        rings = [i] + [j for j in range(len(curves)) if parent[j] == i]
        verts = np.concatenate([curves[r] for r in rings])
        ends = np.cumsum([len(curves[r]) for r in rings]).astype(np.uint32)
        local = mapbox_earcut.triangulate_float64(np.column_stack([verts.real, verts.imag]), ends)
        # map ring-local indices back to global ones
        glob = np.concatenate([np.arange(offsets[r], offsets[r + 1]) for r in rings])
        out.append(glob[local.astype(np.int64)])
    indices = np.concatenate(out).astype(np.uint32) if out else np.zeros(0, np.uint32)
    return np.column_stack([points.real, points.imag]), indices

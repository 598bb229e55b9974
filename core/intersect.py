"""Self-intersection check of closed hyperbolic polygons (the paper notes Algorithm 2 can self-intersect).

The polygon's edges are geodesic arcs. The map ``z ↦ 2z / (1 + |z|²)`` from the Poincaré disc to
the Klein disc is a homeomorphism sending geodesics to straight chords, so two geodesic edges
cross exactly when their Klein images — straight segments — cross. The count is the number of
pairs of non-adjacent edges that meet (cross or touch), by orientation tests on those segments,
in blocks to bound memory (O(n²) work, fine for a few thousand vertices).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["self_intersections"]

_BLOCK = 256


def _orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Sign of the cross product (b − a) × (c − a)."""
    return np.sign(np.imag(np.conj(b - a) * (c - a)))


def self_intersections(curve: ArrayLike) -> int:
    """Number of pairs of non-adjacent edges of the closed polygon ``curve`` that intersect.

    Edge k joins vertex k to vertex k + 1 (the last one closes the polygon); edges sharing a
    vertex are adjacent and not compared. A simple polygon gives 0; a figure eight gives 1.
    """
    z = np.asarray(curve, dtype=np.complex128).reshape(-1)
    n = z.size
    if n < 4:
        return 0
    k = 2.0 * z / (1.0 + np.abs(z) ** 2)
    a, b = k, np.roll(k, -1)
    lo = np.minimum(a.real, b.real), np.minimum(a.imag, b.imag)
    hi = np.maximum(a.real, b.real), np.maximum(a.imag, b.imag)
    count = 0
    for start in range(0, n, _BLOCK):
        i = np.arange(start, min(start + _BLOCK, n))[:, None]
        j = np.arange(n)[None, :]
        pair = (j > i + 1) & ~((i == 0) & (j == n - 1))
        # bounding boxes first: most pairs are far apart
        pair &= (lo[0][i] <= hi[0][j]) & (lo[0][j] <= hi[0][i]) & (lo[1][i] <= hi[1][j]) & (lo[1][j] <= hi[1][i])
        ii, jj = np.nonzero(pair)
        if ii.size == 0:
            continue
        ii = ii + start
        p1, p2, p3, p4 = a[ii], b[ii], a[jj], b[jj]
        d1, d2 = _orient(p3, p4, p1), _orient(p3, p4, p2)
        d3, d4 = _orient(p1, p2, p3), _orient(p1, p2, p4)
        proper = (d1 * d2 < 0) & (d3 * d4 < 0)
        # touching or collinear: an endpoint on the other segment (boxes already overlap)
        touch = ((d1 == 0) | (d2 == 0) | (d3 == 0) | (d4 == 0)) & (d1 * d2 <= 0) & (d3 * d4 <= 0)
        count += int(np.count_nonzero(proper | touch))
    return count

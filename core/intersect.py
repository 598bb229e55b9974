"""Self-intersection check of closed hyperbolic polygons (the paper notes Algorithm 2 can self-intersect).

The polygon's edges are geodesic arcs. The map ``z ↦ 2z / (1 + |z|²)`` from the Poincaré disc to
the Klein disc is a homeomorphism sending geodesics to straight chords, so two geodesic edges
cross exactly when their Klein images — straight segments — cross. The count is the number of
pairs of non-adjacent edges that meet (cross or touch), by orientation tests on those segments,
with candidate pairs from a sweep in x.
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
    Candidate pairs come from a sweep in x (edges sorted by their left end; a pair is tested only
    if their x-ranges overlap), so a curve costs about O(n log n + n c) with c the number of edges
    a vertical line meets, instead of O(n²).
    """
    z = np.asarray(curve, dtype=np.complex128).reshape(-1)
    n = z.size
    if n < 4:
        return 0
    k = 2.0 * z / (1.0 + np.abs(z) ** 2)
    a, b = k, np.roll(k, -1)
    lox, hix = np.minimum(a.real, b.real), np.maximum(a.real, b.real)
    loy, hiy = np.minimum(a.imag, b.imag), np.maximum(a.imag, b.imag)
    order = np.argsort(lox, kind="stable")
    lo_sorted = lox[order]
    # for sorted position p, the edges at sorted positions p+1 .. last[p] start within its x-range
    last = np.searchsorted(lo_sorted, hix[order], side="right") - 1
    counts = np.maximum(last - np.arange(n), 0)
    count = 0
    starts = np.concatenate(([0], np.cumsum(counts)))
    for p0 in range(0, n, _BLOCK):
        p1 = min(p0 + _BLOCK, n)
        c = counts[p0:p1]
        total = int(c.sum())
        if total == 0:
            continue
        pos = np.repeat(np.arange(p0, p1), c)
        offset = np.arange(total) - np.repeat(starts[p0:p1] - starts[p0], c)
        i = order[pos]
        j = order[pos + 1 + offset]
        gap = np.abs(i - j)
        keep = (gap > 1) & (gap < n - 1)  # not adjacent (edge 0 and edge n-1 share vertex 0)
        keep &= (loy[i] <= hiy[j]) & (loy[j] <= hiy[i])
        i, j = i[keep], j[keep]
        if i.size == 0:
            continue
        p1_, p2_, p3_, p4_ = a[i], b[i], a[j], b[j]
        d1, d2 = _orient(p3_, p4_, p1_), _orient(p3_, p4_, p2_)
        d3, d4 = _orient(p1_, p2_, p3_), _orient(p1_, p2_, p4_)
        proper = (d1 * d2 < 0) & (d3 * d4 < 0)
        # touching or collinear: an endpoint on the other segment (boxes already overlap)
        touch = ((d1 == 0) | (d2 == 0) | (d3 == 0) | (d4 == 0)) & (d1 * d2 <= 0) & (d3 * d4 <= 0)
        count += int(np.count_nonzero(proper | touch))
    return count

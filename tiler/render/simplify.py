"""Fewer vertices where a curve is straight: the level-of-detail polygons of a closed curve.

A level of detail (:mod:`tiler.render.lod`) is drawn for copies up to some size on screen. Every
``2^k``-th vertex (the old rule) spends as many segments on a straight side as on a tight bend,
and it cuts corners: a sharp corner's vertex is kept only if its index happens to be a multiple
of the stride (on the bat → butterfly in-between, copies of 8-128 px were off their motif by
0.7-1.4 px at corners). Here each level keeps the vertices it needs instead: a chord may replace
a run of vertices if every vertex of the run lies within ``tol`` of it (so corners are kept,
and the polygon is never farther than ``tol`` from the finest one) and the chord is at most
``lmax`` long. The second bound is there because a copy is the motif under a Möbius map, which
bends straight lines into circular arcs: a chord of screen length ``L`` on a copy drawn at ``s``
pixels per unit of the disc departs from the arc it stands for by about ``L² / (4 s)`` pixels
(the map's second derivative, ``|b| |conj(b) z + conj(a)| ≈ 1/s`` for a far tile), so a chord
of ``lmax`` motif units is within ``tol`` pixels-worth when ``lmax² ≈ 4 tol / s``.

The chords are found greedily (from a kept vertex, the farthest vertex that a valid chord
reaches, by doubling then bisection: O(n log n) per level), so straight runs cost one test per
doubling. A curve with a k-fold rotational symmetry (vertex ``i + n/k`` the turn of vertex ``i``
by ``2π/k`` about 0, as the tiler's motifs with ``symmetry="tile"``) is simplified on one
sector and the sector repeated, so its levels keep the symmetry exactly, as power-of-two
strides did.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["simplify", "chord_error", "rotational_order"]


@njit(cache=True, inline="always")
def _distance2(x, y, k, ax, ay, dx, dy, inv):
    """Squared distance of vertex ``k`` (mod n) to the segment from ``(ax, ay)`` by ``(dx, dy)``
    (``inv`` = 1 / its squared length, 0 for a point)."""
    n = x.size
    px = x[k % n] - ax
    py = y[k % n] - ay
    h = (px * dx + py * dy) * inv
    if h < 0.0:
        h = 0.0
    elif h > 1.0:
        h = 1.0
    ex = px - h * dx
    ey = py - h * dy
    return ex * ex + ey * ey


@njit(cache=True)
def _chord_ok(x, y, i, j, tol2, lmax2):
    """Whether the chord from vertex ``i`` to vertex ``j`` (indices mod n, i < j) stays within
    ``sqrt(tol2)`` of every vertex between and is at most ``sqrt(lmax2)`` long."""
    n = x.size
    ax = x[i % n]
    ay = y[i % n]
    dx = x[j % n] - ax
    dy = y[j % n] - ay
    length2 = dx * dx + dy * dy
    if length2 > lmax2:
        return False
    inv = 1.0 / length2 if length2 > 0.0 else 0.0
    for k in range(i + 1, j):
        if _distance2(x, y, k, ax, ay, dx, dy, inv) > tol2:
            return False
    return True


@njit(cache=True)
def _greedy(x, y, start, stop, tol, lmax):
    """Indices ``start <= i < stop`` kept on the run from vertex ``start`` to vertex ``stop``
    (both kept; ``stop`` may be ``n``, vertex 0 again), each chord the longest valid one found."""
    tol2 = tol * tol
    lmax2 = lmax * lmax
    out = np.empty(stop - start, np.int64)
    m = 0
    i = start
    last = 2  # the previous chord's span: the next is probably about as long
    while i < stop:
        out[m] = i
        m += 1
        good = i + 1  # one original segment is always drawn as it is
        bad = -1
        step = max(last, 2)
        while bad < 0 and good < stop:  # doubling from the last span, to the first chord too far
            j = min(i + step, stop)
            if _chord_ok(x, y, i, j, tol2, lmax2):
                good = j
                step *= 2
            else:
                bad = j
        if bad > 0:
            lo = good
            hi = bad
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if _chord_ok(x, y, i, mid, tol2, lmax2):
                    lo = mid
                else:
                    hi = mid
            good = lo
        last = good - i
        i = good
    return out[:m]


@njit(cache=True)
def _chord_error(x, y, keep):
    """The largest distance of a vertex of the closed curve ``(x, y)`` to the chord of the run of
    ``keep`` (ascending kept indices) it lies on: how far the kept polygon is from the curve."""
    n = x.size
    m = keep.size
    worst = 0.0
    for r in range(m):
        i = keep[r]
        j = keep[r + 1] if r + 1 < m else keep[0] + n
        ax = x[i]
        ay = y[i]
        dx = x[j % n] - ax
        dy = y[j % n] - ay
        length2 = dx * dx + dy * dy
        inv = 1.0 / length2 if length2 > 0.0 else 0.0
        for k in range(i + 1, j):
            worst = max(worst, _distance2(x, y, k, ax, ay, dx, dy, inv))
    return np.sqrt(worst)


def chord_error(curve: NDArray[np.complex128], keep: NDArray[np.int64]) -> float:
    """How far the polygon of the vertices ``keep`` (ascending indices) of the closed ``curve``
    is from it: the largest distance of a vertex of the curve to its run's chord."""
    c = np.asarray(curve, dtype=np.complex128)
    return float(_chord_error(np.ascontiguousarray(c.real), np.ascontiguousarray(c.imag), np.asarray(keep, np.int64)))


def rotational_order(curve: NDArray[np.complex128], rtol: float = 1e-12) -> int:
    """The largest k dividing ``len(curve)`` with vertex ``i + n/k`` equal to vertex ``i`` turned
    by ``2π/k`` about 0 (to ``rtol`` of the curve's size), else 1."""
    c = np.asarray(curve, dtype=np.complex128)
    n = len(c)
    scale = float(np.max(np.abs(c))) if n else 0.0
    if n < 4 or not scale > 0.0:
        return 1
    small = [d for d in range(1, int(np.sqrt(n)) + 1) if n % d == 0]
    probe = np.unique(np.linspace(0, n - 1, 16).astype(np.int64))  # a cheap test before the whole curve's
    for k in sorted({*small, *(n // d for d in small)}, reverse=True):
        if not 2 <= k <= n // 2:
            continue
        turn = np.exp(2j * np.pi / k)
        if np.max(np.abs(c[(probe + n // k) % n] - c[probe] * turn)) > rtol * scale:
            continue
        if np.max(np.abs(np.roll(c, -(n // k)) - c * turn)) <= rtol * scale:
            return k
    return 1


def simplify(curve: NDArray[np.complex128], tol: float, lmax: float, order: int = 1) -> NDArray[np.int64]:
    """Indices of the vertices of the closed ``curve`` kept at chord tolerance ``tol`` and chord
    length at most ``lmax`` (module docstring), ascending, vertex 0 among them.

    ``order``: the curve's rotational symmetry (:func:`rotational_order`); the result then has
    the same symmetry (one sector simplified, then repeated).
    """
    c = np.asarray(curve, dtype=np.complex128)
    n = len(c)
    if n <= 3:
        return np.arange(n, dtype=np.int64)
    x = np.ascontiguousarray(c.real)
    y = np.ascontiguousarray(c.imag)
    if order > 1 and n % order == 0:
        q = n // order
        sector = _greedy(x, y, 0, q, float(tol), float(lmax))
        return (sector[None, :] + q * np.arange(order, dtype=np.int64)[:, None]).ravel()
    return _greedy(x, y, 0, n, float(tol), float(lmax))

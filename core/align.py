"""Correspondence that aligns features: a monotone reparametrisation mapping corners to corners.

:func:`core.correspond` with ``align="shift"`` matches equal arc-length samples after one cyclic
shift, so a corner at 30 % of one outline blends with whatever lies at 30 % of the other: at
t = ½ both ends' corners show at half strength in different places. ``align="features"``
(:func:`feature_correspond`) instead finds a monotone map between the two arc-length
parameters by dynamic programming (dynamic time warping) over the curves' exterior-angle
profiles ``δ`` (the turning of the hyperbolic polygon at each vertex, eq. 5):

1. both curves are resampled uniformly to ``M`` points and the target is shifted as today
   (:func:`core.correspond.best_shift`, passed in by :func:`core.correspond`), fixing where the
   map starts;
2. the cheapest monotone path from (0, 0) to (M, M) through the grid of sample pairs, where a
   diagonal step costs ``(p⁰_i − p¹_j)²`` and a step along one curve only costs that plus
   :data:`STEP_PENALTY` × the profiles' mean square (so flat stretches stay in step), pairs
   corners with corners. The profile is the corner strength with a little of its sign,
   ``p = |δ| + SIGN · δ`` (:data:`SIGN`), smoothed by ``[1, 2, 1] / 4``: on the signed ``δ``
   a butterfly's deep wing notch costs less matched to a flat stretch of the bat (or to a small
   notch far along it) than to the bat's wing tip beside it, so the notch faded out where the tip
   faded in; on ``|δ|`` alone convex and concave corners are interchangeable and a star's tips
   pair with its inner corners as readily as with the other curve's tips;
3. the path is read as two monotone maps ``a(u)``, ``b(u)`` of its own arc parameter u, mixed
   with ``u`` by :data:`MIX` so that both are strictly increasing (no two vertices coincide), and
   both input curves are sampled at ``n`` equal steps of u: every vertex lies on its input
   polygon (the corresponded curves trace their inputs).

:func:`corner_ratio` is the measure of feature alignment used to tune and test this. On the
built-in pairs at 256 vertices (shift → features): bat → butterfly 1.33 → 1.00, wolf → bird
1.27 → 0.87, fish → bird 1.40 → 1.00, wolf → fish 1.27 → 0.80, star → heart 0.50 → 0.40. The
constants were chosen over STEP_PENALTY 0.05 … 0.8 and SIGN 0 … 1, on these pairs as placed by
:func:`core.shapes.get`, fitted into a {7,3} tile, moved by a Möbius map and with rolled start
vertices (the signed ``δ`` left bat → butterfly at 1.06, ``|δ|`` alone took wolf → fish to
0.47); a term for the centred positions and a search over the start pair were tried and left
out (no pair improved; fish → bird rose above 1.05). Known limit: the map need not be mirror
symmetric for a mirror-symmetric pair. Star → heart pairs the heart's bottom tip with one of
the star's two lower tips, since the symmetric map (onto the star's bottom inner corner) matches
worse, so that in-between leans to one side.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray
from typing import Callable

__all__ = ["feature_correspond", "profile", "warp_path", "at_fractions", "corner_ratio", "corner_count", "STEP_PENALTY", "SIGN", "MIX", "MAX_SAMPLES"]

Complex = NDArray[np.complex128]
Real = NDArray[np.float64]

#: Cost of a step along one curve only, in units of the profiles' mean square.
STEP_PENALTY = 0.1
#: Weight of the exterior angle's sign in the matched profile ``|δ| + SIGN · δ`` (module docstring).
SIGN = 0.3
#: Largest alignment grid ``M``: the dynamic programme holds (M + 1)² cells (9 bytes each), so
#: n = 65,536 curves are aligned on 1,024 samples (corners placed to 1/1,024 of the perimeter)
#: and the map is interpolated to n.
MAX_SAMPLES = 1024
#: Fraction of the identity mixed into the warp, keeping both maps strictly increasing.
MIX = 0.005


@njit(cache=True)
def _dtw(da: np.ndarray, db: np.ndarray, penalty: float) -> tuple[np.ndarray, np.ndarray]:
    """Cheapest monotone lattice path from (0, 0) to (m, m) (cyclic profiles, closing pair (m, m) = (0, 0))."""
    m = da.size
    inf = 1e300
    cost = np.full((m + 1, m + 1), inf)
    move = np.zeros((m + 1, m + 1), dtype=np.int8)
    cost[0, 0] = 0.0
    for i in range(m + 1):
        for j in range(m + 1):
            if i == 0 and j == 0:
                continue
            c = (da[i % m] - db[j % m]) ** 2
            best = inf
            mv = 0
            if i > 0 and j > 0 and cost[i - 1, j - 1] < best:
                best = cost[i - 1, j - 1]
                mv = 0
            if i > 0 and cost[i - 1, j] + penalty < best:
                best = cost[i - 1, j] + penalty
                mv = 1
            if j > 0 and cost[i, j - 1] + penalty < best:
                best = cost[i, j - 1] + penalty
                mv = 2
            cost[i, j] = best + c
            move[i, j] = mv
    pi = np.empty(2 * m + 1, dtype=np.int64)
    pj = np.empty(2 * m + 1, dtype=np.int64)
    i, j, k = m, m, 0
    while True:
        pi[k] = i
        pj[k] = j
        k += 1
        if i == 0 and j == 0:
            break
        mv = move[i, j]
        if mv == 0:
            i -= 1
            j -= 1
        elif mv == 1:
            i -= 1
        else:
            j -= 1
    return pi[:k][::-1].copy(), pj[:k][::-1].copy()


def _angles(z: Complex) -> Real:
    from core.polygon import invariants

    return np.asarray(invariants(z)[1], dtype=np.float64)


def profile(curve: ArrayLike) -> Real:
    """The profile :func:`feature_correspond` matches: ``|δ| + SIGN · δ`` per vertex, smoothed."""
    delta = _angles(np.asarray(curve, dtype=np.complex128))
    return _smooth(np.abs(delta) + SIGN * delta)


def _smooth(x: Real) -> Real:
    """``[1, 2, 1] / 4`` cyclic smoothing: a corner split over two samples becomes one peak."""
    return 0.25 * (np.roll(x, 1) + 2.0 * x + np.roll(x, -1))


def warp_path(da: ArrayLike, db: ArrayLike, penalty: float | None = None) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The dynamic-programming path ``(i_k, j_k)`` pairing two cyclic profiles (:func:`profile`).

    Monotone in both indices, from (0, 0) to (m, m); each step advances one or both by 1.
    """
    da = np.ascontiguousarray(da, dtype=np.float64)
    db = np.ascontiguousarray(db, dtype=np.float64)
    if da.shape != db.shape:
        raise ValueError(f"profiles must have the same length, got {da.size} and {db.size}")
    scale = float(np.mean(da * da) + np.mean(db * db)) * 0.5
    # the aligner is compiled just before the solver on a first run: the notice comes before both
    from core.blend import SOLVER_NOTICE

    SOLVER_NOTICE()
    return _dtw(da, db, (STEP_PENALTY if penalty is None else penalty) * scale)


def at_fractions(curve: ArrayLike, fractions: ArrayLike) -> Complex:
    """Points of a closed polygon at the given fractions of its hyperbolic perimeter from vertex 0.

    Each point lies on the geodesic side it falls in (the polygon itself), so the points trace it.
    """
    from core.disc import dist, geodesic

    z = np.asarray(curve, dtype=np.complex128)
    nxt = np.roll(z, -1)
    d = dist(z, nxt)
    cum = np.concatenate([[0.0], np.cumsum(d)])
    s = np.mod(np.asarray(fractions, dtype=np.float64), 1.0) * cum[-1]
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, z.size - 1)
    frac = np.where(d[k] > 0, (s - cum[k]) / np.where(d[k] > 0, d[k], 1.0), 0.0)
    return geodesic(z[k], nxt[k], np.clip(frac, 0.0, 1.0))


def feature_correspond(
    source: Complex,
    target: Complex,
    n: int,
    shift: Callable[[Complex, Complex], int] | None = None,
    samples: int | None = None,
) -> tuple[Complex, Complex]:
    """Source and target (counterclockwise closed curves) resampled to ``n`` along a feature-aligning map.

    See the module docstring. ``shift(a, b)`` gives the cyclic shift of the target's uniform
    resample ``b`` matched to the source's ``a`` (:func:`core.correspond` passes its
    ``best_shift``; default none); ``samples`` is the alignment grid ``M`` (default ``n`` clipped to
    256 .. :data:`MAX_SAMPLES`).
    """
    from core.resample import resample

    m = min(max(n, 256), MAX_SAMPLES) if samples is None else int(samples)
    a = resample(source, m, label="source")
    b = resample(target, m, label="target")
    shift = 0 if shift is None else int(shift(a, b))
    b = np.roll(b, -shift)
    pi, pj = warp_path(profile(a), profile(b))
    u = (pi + pj) / (2.0 * m)
    fa, fb = pi / m, pj / m
    grid = np.arange(n) / n
    ua = np.interp(grid, u, fa)
    ub = np.interp(grid, u, fb)
    ua = (1.0 - MIX) * ua + MIX * grid
    ub = (1.0 - MIX) * ub + MIX * grid
    # vertex i of the uniform resample is at fraction i/m of its input's perimeter: sample the
    # inputs themselves, so that every vertex lies on its input polygon
    return at_fractions(source, ua), at_fractions(target, ub + shift / m)


# -- the measure ---------------------------------------------------------------------------------


def _peaks(x: Real, tau: float) -> int:
    return int(np.sum((x > np.roll(x, 1)) & (x >= np.roll(x, -1)) & (x > tau)))


def corner_count(curve: ArrayLike, tau: float) -> int:
    """Sharp corners of a closed polygon: local maxima of ``|δ|`` above ``tau``."""
    return _peaks(np.abs(_angles(np.asarray(curve, dtype=np.complex128))), tau)


def corner_ratio(source: ArrayLike, target: ArrayLike, middle: ArrayLike) -> float:
    """Corners of the in-between ``middle`` over the larger count at either end (issue 13's measure).

    The issue's wording: "the number of sharp corners (local maxima of |exterior angle| above ¼
    of the ends' median corner strength) divided by the larger count at either end ... each
    resampled to 256 vertices, then corresponded, blended at t = ½ and counted after resampling
    the in-between uniformly". Read here as:

    - all three curves are resampled uniformly (hyperbolic arc length, 256 vertices, from their
      own first vertex) and counted on their hyperbolic exterior angles ``δ`` (eq. 5);
    - a sharp corner is a cyclic local maximum of ``|δ|`` (strictly above its predecessor, at
      least its successor) above the threshold ``τ``, one ``τ`` for all three curves;
    - ``τ`` is ¼ of the median strength ``|δ|`` of the ends' corners, both ends pooled, where a
      corner of an end for this median is a local maximum above that end's mean ``|δ|``. The
      wording leaves "corner" in "median corner strength" open: taking every local maximum would
      let the ripples of smooth stretches set ``τ`` (the heart has 34 local maxima and 2 corners,
      and its ``τ`` would count all 34).

    The caller blends the corresponded curves at t = ½ and passes the in-between; the ends are
    passed as given to :func:`core.correspond` (already 256 vertices in the issue's set-up).
    1 means every corner travels; above 1, corners of the two ends show apart (doubled). Below 1,
    corners were lost at t = ½: a corner that meets an opposite turn on the other end passes
    through straight near t = ½ (a notch turning into a tip in place), and one weaker than
    ``2 τ`` without a partner is below ``τ`` at half strength.
    """
    from core.resample import resample

    curves = [resample(np.asarray(c, dtype=np.complex128), 256) for c in (source, target, middle)]
    deltas = [np.abs(_angles(c)) for c in curves]
    ends = [x[(x > np.roll(x, 1)) & (x >= np.roll(x, -1)) & (x > np.mean(x))] for x in deltas[:2]]
    tau = 0.25 * float(np.median(np.concatenate(ends)))
    return _peaks(deltas[2], tau) / max(_peaks(deltas[0], tau), _peaks(deltas[1], tau))

"""Intrinsic description of a closed hyperbolic polygon (paper §4, eqs. 6, 9–11, 17–20).

A closed polygon is ``n`` vertices ``z_0 … z_{n−1}`` of the Poincaré disc; the edge
``z_{n−1} → z_0`` closes it (the first vertex is not repeated). Its invariants are

- side lengths ``d_k = d(z_k, z_{k+1})`` (indices mod n),
- exterior angles ``δ_k``: the counterclockwise turn at ``z_k`` from the incoming to the
  outgoing geodesic, in ``(−π, π]`` (eq. 11 at ``z_0``),
- discrete geodesic curvatures ``κ_k = 2 δ_k / (d_{k−1} + d_k)`` (eq. 6).

A frame walked along the polygon obeys ``G_{k+1} = G_k L(d_k) R(δ_{k+1})``, so the polygon
closes iff ``S = M_0 M_1 … M_{n−1} = ±I`` with ``M_k = R(δ_k) L(d_k)`` (eq. 9; −I for a simple
counterclockwise polygon, docs/solver.md §2). The vertices are the prefix products
``P_k = M_0 … M_{k−1}`` applied to 0 and placed by one isometry (eqs. 17–20).

SU(1,1) matrices ``[[a, b], [conj b, conj a]]`` are carried here as their pair ``(a, b)``;
products of such pairs keep that form exactly, so no rounding drift leaves the group's shape.
"""

from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from core import disc
from core.trig import half_angle_rotations

__all__ = [
    "Invariants",
    "invariants",
    "start_direction",
    "closure_matrix",
    "closure_residual",
    "is_closed",
    "rebuild",
    "invariants_and_direction",
    "describe",
    "turning_number",
    "turning_from", "turning_of", "middle_vertex",
    "perimeter",
    "HAIRPIN",
]

Complex = NDArray[np.complex128]
Real = NDArray[np.float64]


class Invariants(NamedTuple):
    """Side lengths ``d_k``, exterior angles ``δ_k`` and discrete geodesic curvatures ``κ_k``.

    ``lengths[k]`` is the edge ``z_k → z_{k+1}``; ``angles[k]`` and ``curvatures[k]`` belong to ``z_k``.
    """

    lengths: Real
    angles: Real
    curvatures: Real


def _as_polygon(z: ArrayLike) -> Complex:
    z = np.asarray(z)
    if z.ndim != 1:
        raise ValueError(f"a polygon must be a 1-D array of complex vertices, got shape {z.shape}")
    if z.size < 3:
        raise ValueError(f"a closed polygon needs at least 3 vertices, got {z.size}")
    if not np.issubdtype(z.dtype, np.number):
        raise ValueError(f"polygon vertices must be numbers, got dtype {z.dtype}")
    z = z.astype(np.complex128)
    if not np.all(np.isfinite(z)):
        raise ValueError("polygon vertices contain NaN or inf")
    if np.any(np.abs(z) >= 1.0):
        k = int(np.argmax(np.abs(z) >= 1.0))
        raise ValueError(f"vertex {k} = {z[k]} lies on or outside the unit circle (|z| = {float(abs(z[k])):.17g})")
    return z


#: half-width of the band about ±π in which an exterior angle counts as a hairpin (a cusp whose
#: sign rounding decides, see :func:`_resolve_hairpins` and docs/solver.md §3)
HAIRPIN = 1e-8


@njit(cache=True)
def _walk_invariants(z):
    """``(d, δ, κ, α, k, m)`` in one pass, with the boundary-safe forms of :mod:`core.disc`.

    ``1 − |z|²`` as ``(1 − |z|)(1 + |z|)``; directions at ``z_k`` pulled back to 0 by
    ``w ↦ (w − p)/((1 − |p|²) + conj(p)(p − w))``, whose derivative at p is real and positive.
    ``α`` is the angle of the first edge's tangent at ``z_0``; ``k`` the first zero-length edge
    (−1 if none); ``m`` the turning number (see :func:`turning_number`). Hairpins (``|δ_k|``
    within :data:`HAIRPIN` of π) get the sign of :func:`_resolve_hairpins`.
    """
    n = z.size
    d = np.empty(n)
    delta = np.empty(n)
    kappa = np.empty(n)
    h = np.empty(n)
    outs = np.empty(n, dtype=np.complex128)
    incs = np.empty(n, dtype=np.complex128)
    for k in range(n):
        x = z[k].real
        y = z[k].imag
        r = np.sqrt(x * x + y * y)  # (|z| < 1: no overflow; an underflow leaves h = 1 exactly anyway)
        h[k] = (1.0 - r) * (1.0 + r)
    zero = -1
    big = 0.0
    for k in range(n):
        j = k + 1 if k + 1 < n else 0  # (no integer division: a third of this kernel's time)
        dz = z[k] - z[j]
        e2 = dz.real * dz.real + dz.imag * dz.imag
        e = np.sqrt(e2) if e2 > 1e-200 else abs(dz)  # (hypot, 0.15 of this kernel, only where e² underflows)
        if e > big:
            big = e
        d[k] = 2.0 * np.arcsinh(e / np.sqrt(h[k] * h[j]))
        if zero < 0 and d[k] == 0.0:
            zero = k
    # edges scaled by a power of two to the longest one, so that the products below cannot
    # underflow for curves of Euclidean size 1e−300 (exact: only the exponent changes)
    scale = 1.0
    if big > 0.0:
        scale = 2.0 ** (-np.floor(np.log2(big)))
    for k in range(n):
        p = z[k]
        nxt = z[k + 1] if k + 1 < n else z[0]
        prv = z[k - 1]
        # only directions matter: multiply by the conjugate denominators instead of dividing
        outs[k] = ((nxt - p) * scale) * np.conj(h[k] + np.conj(p) * (p - nxt))
        incs[k] = ((p - prv) * scale) * np.conj(h[k] + np.conj(p) * (p - prv))
        v = outs[k] * np.conj(incs[k])
        delta[k] = np.arctan2(v.imag, v.real)
    _resolve_hairpins(delta)
    # Euclidean turning of the circular arc z_k → z_{k+1} (|β_k| < π): with the exterior angles
    # (conformal, so the same in both pictures) it makes up the tangent's total turn, 2π m.
    # Only the sum's multiple of 2π is used, so small β (short arcs) take a series for atan.
    total = 0.0
    for k in range(n):
        v = (incs[k + 1] if k + 1 < n else incs[0]) * np.conj(outs[k])
        if v.real > 0.0 and abs(v.imag) <= 0.2 * v.real:
            x = v.imag / v.real
            x2 = x * x
            beta = x * (1.0 - x2 * (1.0 / 3.0 - x2 * (0.2 - x2 / 7.0)))  # |error| < x⁹/9 < 6e−8
        else:
            beta = np.arctan2(v.imag, v.real)
        total += delta[k] + beta
    m = round(total / (2.0 * np.pi))  # as np.round (half to even), without its array machinery
    for k in range(n):
        dsum = d[k - 1] + d[k]
        kappa[k] = 2.0 * delta[k] / dsum if dsum > 0.0 else 0.0  # 0: a zero-length edge, refused later
    alpha = np.arctan2(outs[0].imag, outs[0].real)
    return d, delta, kappa, alpha, zero, m


@njit(cache=True, inline="always")
def _resolve_hairpins(delta):
    """Give every hairpin (``π − |δ_k| < HAIRPIN``) the sign opposite to its neighbours' turning.

    At a cusp the walk reverses, and which way it turned is decided by rounding (a 1e−15 move
    flips ``δ_k`` between ≈ π and ≈ −π, which changes the blend). The rule: a spike's tip turns
    back against the turning of the vertices beside it (an outward spike of a counterclockwise
    curve turns about −π/2 at each base and +π at the tip, an inward notch the other way), so
    ``δ_k = −π sign(δ_{k−1} + δ_{k+1})``, neighbours that are hairpins themselves counted with
    their computed value; where that sum is within HAIRPIN of 0 the tip keeps ``+π``. Each
    hairpin is decided from its neighbours alone, so several hairpins are resolved independently
    and the result is the same under perturbations far smaller than HAIRPIN.
    """
    n = delta.size
    any_hairpin = False
    for k in range(n):
        if np.pi - abs(delta[k]) < HAIRPIN:
            any_hairpin = True
            break
    if not any_hairpin:
        return
    raw = delta.copy()
    for k in range(n):
        if np.pi - abs(raw[k]) < HAIRPIN:
            s = raw[k - 1] + raw[(k + 1) % n]
            # a neighbour that is itself a hairpin has an undetermined sign: count it as 0
            if np.pi - abs(raw[k - 1]) < HAIRPIN:
                s -= raw[k - 1]
            if np.pi - abs(raw[(k + 1) % n]) < HAIRPIN:
                s -= raw[(k + 1) % n]
            delta[k] = -np.pi if s > HAIRPIN else np.pi


@njit(cache=True)
def perimeter(lengths: Real) -> float:
    """``Σ_k d_k`` in a compiled loop (a tenth of ``np.sum``'s call overhead on small arrays)."""
    total = 0.0
    for k in range(lengths.size):
        total += lengths[k]
    return total


def describe(z: Complex) -> tuple[Invariants, float, int]:
    """:func:`invariants`, :func:`start_direction` and :func:`turning_number` of an already validated polygon.

    Returns ``(invariants, α, m)``: α is the angle with the x-axis of the first edge's tangent
    at ``z_0``, m the turning number.
    """
    d, delta, kappa, alpha, zero, m = _walk_invariants(z)
    if zero >= 0:
        raise ValueError(f"vertices {zero} and {(zero + 1) % z.size} coincide (zero-length edge)")
    return Invariants(d, delta, kappa), float(alpha), int(m)


def invariants_and_direction(z: Complex) -> tuple[Invariants, float]:
    """:func:`invariants` and :func:`start_direction` of an already validated polygon: ``(invariants, α)``."""
    inv, alpha, _ = describe(z)
    return inv, alpha


def turning_number(z: ArrayLike) -> int:
    """Rotation index of the closed geodesic polygon: its tangent's total turn over 2π.

    The exterior angles (hairpins resolved as in :func:`invariants`) plus the Euclidean turn of
    each circular-arc edge add up to exactly ``2π m``: +1 for a simple counterclockwise
    polygon, −1 clockwise, 0 for a figure eight. By Gauss–Bonnet ``Σ δ_k = 2π m + A`` with A
    the (signed) enclosed area, A > 0 for a simple counterclockwise polygon.
    """
    return int(_walk_invariants(_as_polygon(z))[5])


def turning_from(lengths: ArrayLike, angles: ArrayLike) -> int | None:
    """Turning number of the closed polygon with these side lengths and (unwrapped) exterior angles.

    The angles may lie outside ``(−π, π]`` (a closing solver's ``δ + ε``, or Alg. 2's
    curvatures turned back into angles): each full turn beyond that range is a turn of the
    tangent that the vertices alone cannot show. The polygon is walked from 0, its vertex turning
    number taken (:func:`turning_number`), and every ``2π`` by which ``Σ angles`` exceeds the
    vertices' own exterior angles added. Along a continuous family of closed polygons (a
    solution branch in t) this number cannot change, so a closed polygon whose turning number
    differs from both ends' is another curve, not an in-between. ``None`` where the walk
    cannot be placed in the disc (vertices rounding onto the circle, curves of hyperbolic size
    in the hundreds) or has a zero-length edge.

    The walk is float64's: a polygon closed only to double-double (far out on curves of large
    hyperbolic size) does not close in it (its float64 walk may end 0.45 away from its start), and
    its turning number is then read off vertices placed in double-double instead
    (:func:`turning_of` with :meth:`core.extended.Walk.vertices`).
    """
    d = np.ascontiguousarray(lengths, dtype=np.float64)
    th = np.ascontiguousarray(angles, dtype=np.float64)
    z, finite = _walk_from_middle(th, d)  # (a polygon reaching 36 from vertex 0 is off float64's disc)
    return turning_of(z, th) if finite else None


def _invariants(z: Complex) -> Invariants:
    """:func:`invariants` of an already validated polygon."""
    return invariants_and_direction(z)[0]


def invariants(z: ArrayLike) -> Invariants:
    """Side lengths, exterior angles and discrete geodesic curvatures of a closed polygon.

    Parameters
    ----------
    z : array_like of complex, shape (n,)
        Vertices inside the unit disc, closed implicitly (do not repeat the first vertex).

    Returns
    -------
    Invariants
        ``lengths`` ``d_k = d(z_k, z_{k+1})``; ``angles`` ``δ_k ∈ (−π, π]``, counterclockwise
        positive; ``curvatures`` ``κ_k = 2 δ_k / (d_{k−1} + d_k)``.

    Raises
    ------
    ValueError
        On a malformed polygon (see :func:`core.blend`), including a zero-length edge.
    """
    return _invariants(_as_polygon(z))


def start_direction(z: ArrayLike) -> float:
    """Angle with the x-axis of the first edge's tangent at ``z_0`` (of ``log_{z_0} z_1``, eq. 18)."""
    z = np.asarray(z, dtype=np.complex128)
    return float(np.angle(disc.to_origin(z[1], z[0])))


@njit(cache=True, fastmath={"contract"})
def half_cosh_sinh_into(d, ch, sh):
    """``cosh(d/2), sinh(d/2)`` into ``ch, sh``, from one ``expm1`` per length (numba's array cosh
    and sinh cost twice that, 1.5 ms at n = 10,000); both to an ulp or two, small lengths included."""
    for k in range(d.size):
        m = math.expm1(0.5 * d[k])
        q = m / (1.0 + m)  # 1 − e^{−d/2}
        sh[k] = 0.5 * (m + q)
        ch[k] = 1.0 + 0.5 * m * q


@njit(cache=True)
def half_cosh_sinh(d):
    """:func:`half_cosh_sinh_into` in fresh arrays: ``(ch, sh)``."""
    ch = np.empty(d.size)
    sh = np.empty(d.size)
    half_cosh_sinh_into(d, ch, sh)
    return ch, sh


@njit(cache=True, fastmath={"contract"})
def prefix_into(theta, ch, sh, pa, pb, ma, mb):
    """Prefix products ``P_k = M_0 … M_{k−1}``, ``M_k = R(θ_k) L(d_k)``, written into ``pa, pb``.

    ``ch, sh`` are ``cosh(d_k / 2), sinh(d_k / 2)``; ``pa, pb`` (length n + 1) receive the pairs
    ``(a_k, b_k)`` of ``P_k``, with ``P_0 = I`` and ``P_n = S``; ``ma, mb`` (complex, length n)
    are work arrays (the factors ``M_k``).
    """
    n = theta.size
    half_angle_rotations(theta, ch, sh, ma, mb)  # (vectorized; the recursion below cannot be)
    a = 1.0 + 0.0j
    b = 0.0 + 0.0j
    pa[0] = a
    pb[0] = b
    for k in range(n):
        a, b = a * ma[k] + b * np.conj(mb[k]), a * mb[k] + b * np.conj(ma[k])
        pa[k + 1] = a
        pb[k + 1] = b


@njit(cache=True, inline="always")
def prefix_work(cwork, n):
    """``pa, pb`` (n + 1) and ``ma, mb`` (n) for :func:`prefix_into`, views of a complex work
    array of at least 4 n + 2 entries (:func:`walk_into`, :func:`core.closure.scratch`)."""
    return cwork[0:n + 1], cwork[n + 1:2 * n + 2], cwork[2 * n + 2:3 * n + 2], cwork[3 * n + 2:4 * n + 2]


@njit(cache=True)
def prefix_products(theta, lengths):
    """Prefix products ``P_k = M_0 … M_{k−1}``, ``M_k = R(θ_k) L(d_k)``, as pairs ``(a_k, b_k)``.

    Returns two complex arrays of length n + 1; ``P_0 = I`` and ``P_n = S``.
    """
    n = theta.size
    pa = np.empty(n + 1, dtype=np.complex128)
    pb = np.empty(n + 1, dtype=np.complex128)
    ch, sh = half_cosh_sinh(lengths)
    prefix_into(theta, ch, sh, pa, pb, np.empty(n, dtype=np.complex128), np.empty(n, dtype=np.complex128))
    return pa, pb


def closure_matrix(lengths: ArrayLike, angles: ArrayLike) -> Complex:
    """The closure matrix ``S = R(δ_0) L(d_0) R(δ_1) L(d_1) … R(δ_{n−1}) L(d_{n−1})`` (eq. 9).

    Returns a complex (2, 2) SU(1,1) matrix; the polygon closes iff it is ``±I``
    (Proposition 4.1), ``−I`` for a simple counterclockwise polygon.
    """
    d = np.ascontiguousarray(lengths, dtype=np.float64)
    th = np.ascontiguousarray(angles, dtype=np.float64)
    if d.shape != th.shape or d.ndim != 1:
        raise ValueError(f"lengths and angles must be 1-D of one length, got {d.shape} and {th.shape}")
    pa, pb = prefix_products(th, d)
    s1, s2 = pa[-1], pb[-1]
    return np.array([[s1, s2], [np.conj(s2), np.conj(s1)]])


def closure_residual(s: ArrayLike) -> Real:
    """The three closure equations ``(Re s2, Im s2, Im s1)`` of ``S = [[s1, s2], [conj s2, conj s1]]``.

    With ``|s1|² − |s2|² = 1`` they vanish exactly when ``S = ±I``; unlike the paper's ``|tr S| = 2,
    s2 conj(s2) = 0`` (eq. 13) their gradients stay independent at a solution. Shape (..., 3).
    """
    s = np.asarray(s, dtype=np.complex128)
    return np.stack([s[..., 0, 1].real, s[..., 0, 1].imag, s[..., 0, 0].imag], axis=-1)


def is_closed(lengths: ArrayLike, angles: ArrayLike, tol: float = 1e-10) -> bool:
    """Proposition 4.1: the polygon with these invariants closes iff ``S = ±I`` (to ``tol``)."""
    s = closure_matrix(lengths, angles)
    return bool(np.max(np.abs(np.abs(s) - np.eye(2))) <= tol and abs(s[0, 0].imag) <= tol)


@njit(cache=True, inline="always")
def _place(pa: np.ndarray, pb: np.ndarray, start: complex, phi: float) -> tuple[np.ndarray, bool]:
    """Vertices ``H P_k · 0`` with ``H = T(start) R(phi)``, kept strictly inside the disc, and
    whether all of them are finite."""
    n = pa.size - 1
    out = np.empty(n, dtype=np.complex128)
    r0 = abs(start)
    s = 1.0 / np.sqrt((1.0 - r0) * (1.0 + r0))
    ha = s * np.exp(0.5j * phi)
    hb = s * start * np.exp(-0.5j * phi)
    inside = 1.0 - 2.0**-51  # 4 ulps: numpy's |z| and numba's differ by up to 2 near the circle
    finite = True
    for k in range(n):
        ga = ha * pa[k] + hb * np.conj(pb[k])
        gb = ha * pb[k] + hb * np.conj(pa[k])
        g2 = ga.real * ga.real + ga.imag * ga.imag
        # gb / conj(ga) as gb ga / |ga|²: a third of the time of a complex division (|ga|² is
        # the conformal factor's scale, far from overflow on any walk that closed)
        z = (gb * ga) / g2 if 0.0 < g2 < 1e300 else gb / np.conj(ga)
        if z.real * z.real + z.imag * z.imag > 0.999:  # (hypot only near the circle)
            m = abs(z)
            if m >= inside:  # within 4 ulps of the circle (or rounded past it): pulled in to 4 ulps
                z = z * (inside / m)  # from it, so that every hypot (numba's, numpy's) reads |z| < 1
        if not (np.isfinite(z.real) and np.isfinite(z.imag)):
            finite = False
        out[k] = z
    return out, finite


@njit(cache=True)
def walk(theta, lengths, start, direction):
    """Rebuild and measure in one pass: ``(vertices, closure_error, c, perimeter, finite)``.

    ``closure_error = d(z_n, z_0) = 2 asinh |s2|`` (H is an isometry, so it is read off
    ``S = P_n`` without the rounding of the final placement); ``c = max_k |P_k|²`` is the scale
    by which the walk amplifies rounding (~e^{d(z_0, z_k)}); ``perimeter = Σ_k d_k``; ``finite``
    whether every vertex is finite.
    """
    n = theta.size
    return walk_into(theta, lengths, start, direction, np.empty(2 * n), np.empty(4 * n + 2, dtype=np.complex128))


@njit(cache=True, fastmath={"contract"})
def walk_into(theta, lengths, start, direction, work, cwork):
    """:func:`walk` with its work arrays carved from ``work`` (at least 2 n floats) and ``cwork``
    (at least 4 n + 2 complex numbers), e.g. :func:`core.closure.scratch`'s; only the vertices
    are new memory."""
    n = theta.size
    ch = work[0:n]
    sh = work[n:2 * n]
    half_cosh_sinh_into(lengths, ch, sh)
    pa, pb, ma, mb = prefix_work(cwork, n)
    prefix_into(theta, ch, sh, pa, pb, ma, mb)
    c = 0.0
    for k in range(n + 1):
        a = pa[k]
        b = pb[k]
        ck = a.real * a.real + a.imag * a.imag + b.real * b.real + b.imag * b.imag
        if ck > c:
            c = ck
    err = 2.0 * np.arcsinh(abs(pb[n]))
    z, finite = _place(pa, pb, start, direction - theta[0])
    return z, err, c, perimeter(lengths), finite


def rebuild(start: complex, direction: float, lengths: ArrayLike, angles: ArrayLike) -> Complex:
    """Vertices from the start point, start direction, side lengths and exterior angles (eqs. 17–20).

    Parameters
    ----------
    start : complex
        ``z_0``, inside the unit disc.
    direction : float
        Angle with the x-axis of the first edge's tangent at ``z_0``.
    lengths, angles : array_like of float, shape (n,)
        ``d_k`` and ``δ_k``; ``angles[0]`` is the exterior angle at ``z_0``, needed because
        the walk is written with ``M_0 = R(δ_0) L(d_0)``.

    Returns
    -------
    ndarray of complex, shape (n,)
        ``z_0 … z_{n−1}`` (the walk's ``z_n`` is dropped; it equals ``z_0`` when ``S = ±I``).
    """
    d = np.ascontiguousarray(lengths, dtype=np.float64)
    th = np.ascontiguousarray(angles, dtype=np.float64)
    return walk(th, d, complex(start), float(direction))[0]


def place(pa: np.ndarray, pb: np.ndarray, start: complex, phi: float) -> tuple[np.ndarray, bool]:
    """Vertices ``T(start) R(phi) P_k · 0`` of the prefix products ``(pa, pb)`` (n + 1), kept strictly
    inside the disc, and whether all are finite (for walks made elsewhere, e.g. :mod:`core.extended`)."""
    return _place(np.ascontiguousarray(pa), np.ascontiguousarray(pb), complex(start), float(phi))


#: how close to the circle :func:`turning_from` lets a vertex be (nearer, ``1 − |z|²`` may round to 0)
_INSIDE = 1.0 - 1e-15


def _walk_from_middle(theta: np.ndarray, lengths: np.ndarray) -> tuple[np.ndarray, bool]:
    """The polygon's vertices walked from vertex 0 at the origin, or, where some of them would lie
    within :data:`_INSIDE` of the circle, from its middle vertex (:func:`middle_vertex`; the cyclic
    shift of the polygon that starts there, moved by an isometry: the same closed curve).

    A closed polygon whose prefix products reach ``max_k |P_k|² ~ 1e15`` has vertices about 36
    from vertex 0, where ``|z| = tanh(18)`` rounds to 1; from the middle of its diameter the
    same polygon stays some 18 out, at ``1 − |z| ~ 1e−8``. The three walks that find that vertex
    run only here, where the walk from vertex 0 failed. Returns ``(vertices, finite)``."""
    z, _, _, _, finite = walk(theta, lengths, 0j, 0.0)
    if not finite or np.all(np.abs(z) < _INSIDE):
        return z, finite

    def cosh_from(j: int) -> np.ndarray:
        pa, pb = prefix_products(np.roll(theta, -j), np.roll(lengths, -j))
        return np.roll((np.abs(pa) ** 2 + np.abs(pb) ** 2)[:-1], j)

    m = middle_vertex(cosh_from)
    z, _, _, _, finite = walk(np.roll(theta, -m), np.roll(lengths, -m), 0j, 0.0)
    return z, finite


def turning_of(vertices: Complex, angles: ArrayLike) -> int | None:
    """Turning number of the closed polygon with these vertices, walked with these (unwrapped)
    exterior angles: its vertex turning number plus every ``2π`` by which ``Σ angles`` exceeds the
    vertices' own exterior angles (see :func:`turning_from`, which walks the vertices in float64;
    :meth:`core.extended.Walk.vertices` places them in double-double). ``None`` where a vertex is
    within :data:`_INSIDE` of the circle or an edge has zero length."""
    z = np.ascontiguousarray(vertices, dtype=np.complex128)
    if not np.all(np.abs(z) < _INSIDE):
        return None
    _, delta, _, _, zero, m = _walk_invariants(z)
    if zero >= 0:
        return None
    return int(m) + int(round((float(np.sum(angles)) - float(np.sum(delta))) / (2.0 * math.pi)))


def middle_vertex(cosh_from: Callable[[int], np.ndarray]) -> int:
    """A vertex near the middle of a closed polygon's diameter, from ``cosh_from(j)``, the
    ``cosh d(z_j, z_k)`` of every vertex k from vertex j.

    A is the vertex farthest from vertex 0, B the one farthest from A, and the middle vertex the
    one whose larger distance to A and B is the least. Seen from it, a polygon that reaches
    ``max_k |P_k|² ~ 1e15`` from vertex 0 stays some 18 out (``1 − |z| ~ 1e−8``) instead of
    rounding onto the circle. (The vertex whose distance from vertex 0 is half the largest is not
    enough: on a tripod with arms of 8, 30 and 30 walked from the short arm's tip it lies 11 out
    along a long arm, 41 from the other long arm's tip.) Each distance
    is to come from a walk that starts at vertex j: read off the products of a walk from vertex
    0, the distances between two far vertices cancel to nothing in float64."""
    far = int(np.argmax(cosh_from(0)))
    from_a = cosh_from(far)
    from_b = cosh_from(int(np.argmax(from_a)))
    return int(np.argmin(np.maximum(from_a, from_b)))

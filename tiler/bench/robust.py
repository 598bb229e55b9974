"""Held-out robustness benchmark of the closing solver (issue #10): curves of the kind users bring.

Random pairs are generated here (not from core's own example curves): smooth Fourier curves,
star polygons, jagged traces and deep non-convex outlines, n from 3 to 2000 (log-uniform), each
curve placed by its own random Möbius map. For every pair and method a :class:`core.Blender`
is swept over a grid of t, and

- a **discontinuity** is a grid interval whose vertex change does not shrink when bisected down
  to Δt = 1e−6 (a jump > 1e−3 in the disc); it counts as *unlisted* unless it lies within 1e−6 of
  one of the Blender's ``folds``;
- a **false failure** is a ``BlendError`` at a t where an independent SQP started at ε = 0
  (written here in plain numpy, sharing no solver code) closes the polygon with the turning
  number of an end (a closed polygon that winds another number of times is another curve, not
  an in-between, and the solver refuses it); on the large curves of :func:`measure_large` also
  where multiple shooting from any of four start vertices closes it (:func:`_shoots_as_ends`), as
  the SQP from 0 diverges there;
- a **wrong turning** is a returned blend whose turning number (of its vertices, every full turn
  of an angle ``δ_k + ε_k`` beyond ``(−π, π]`` added) neither input curve has;
- a **non-minimum** is a returned correction that is not stationary (no KKT point:
  :func:`_stationarity` above :data:`STATIONARY_TOL`, as the closed polygons of multiple
  shooting are) or whose reduced Hessian (the Lagrangian's Hessian on the tangent space of the
  closure constraints, built densely here) has an eigenvalue ≤ 1e−9 of its largest (checked
  for n ≤ 200); ``minimal_misreported`` counts the blends whose ``Blend.minimal`` (the solver's
  own second-order word, ``core.descent.is_strict_minimum``) contradicts this check;
- a **worse** result has an objective above 1.001× the best other closed solution found at the
  same t (the other end's branch, and the independent SQP from 0).

:func:`measure` returns the shares (of pairs, or of blends for the last three) and the cases;
:func:`format_table` prints them. No argument parsing here: the CLI wires it up.
"""

from __future__ import annotations

import math
import time
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

from core import descent

__all__ = ["measure", "measure_large", "format_table", "FAMILIES", "LARGE_PAIRS", "LARGE_RADII"]

Complex = NDArray[np.complex128]

#: jump size (max vertex move in the disc) that counts as a discontinuity
JUMP = 1e-3
#: bisection stops at this Δt
DT = 1e-6


# --- held-out curves ------------------------------------------------------------------------------


def _fourier(n: int, rng: np.random.Generator) -> Complex:
    phi = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    r = np.ones(n)
    for k in range(2, 7):
        r += rng.uniform(-0.12, 0.12) / (k - 1) * np.cos(k * phi + rng.uniform(0, 2 * np.pi))
    return r * np.exp(1j * phi)


def _star(n: int, rng: np.random.Generator) -> Complex:
    p = int(rng.integers(3, 10))
    inner = rng.uniform(0.35, 0.8)
    k = np.arange(2 * p)
    corners = np.where(k % 2 == 0, 1.0, inner) * np.exp(1j * (np.pi / 2 + np.pi * k / p))
    if n <= 2 * p:  # too few vertices for every corner: the first n corners' hull is still a polygon
        return np.exp(1j * (np.pi / 2 + 2 * np.pi * np.arange(n) / n)) * np.where(np.arange(n) % 2 == 0, 1.0, inner)
    s = np.arange(n) * (2 * p / n)
    j = np.floor(s).astype(int)
    f = s - j
    return corners[j] * (1 - f) + corners[(j + 1) % (2 * p)] * f


def _jagged(n: int, rng: np.random.Generator) -> Complex:
    phi = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    walk = np.cumsum(rng.normal(0, 1, n))
    walk -= np.linspace(0, walk[-1], n)  # closes
    r = 1 + 0.25 * walk / max(1.0, float(np.max(np.abs(walk)))) + 0.03 * rng.normal(0, 1, n)
    return np.maximum(r, 0.2) * np.exp(1j * phi)


def _nonconvex(n: int, rng: np.random.Generator) -> Complex:
    phi = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    k = int(rng.integers(2, 6))
    depth = rng.uniform(0.45, 0.7)
    return (1 + depth * np.cos(k * (phi - np.pi / 2))) * np.exp(1j * phi)


FAMILIES: dict[str, Callable[[int, np.random.Generator], Complex]] = {
    "fourier": _fourier,
    "star": _star,
    "jagged": _jagged,
    "nonconvex": _nonconvex,
}


def _placed(z: Complex, rng: np.random.Generator) -> Complex:
    """Scaled to a Euclidean radius 0.15–0.5 about 0, then moved by a random Möbius map."""
    z = z / np.max(np.abs(z)) * rng.uniform(0.15, 0.5)
    a = rng.uniform(0, 0.6) * np.exp(2j * np.pi * rng.uniform())
    rot = np.exp(2j * np.pi * rng.uniform())
    w = rot * (z + a) / (1 + np.conj(a) * z)
    return w


def _pair(rng: np.random.Generator, n_max: int) -> tuple[str, Complex, Complex]:
    n = int(round(math.exp(rng.uniform(math.log(3), math.log(n_max)))))
    names = list(FAMILIES)
    fa, fb = names[int(rng.integers(len(names)))], names[int(rng.integers(len(names)))]
    return f"{fa}->{fb} n={n}", _placed(FAMILIES[fa](n, rng), rng), _placed(FAMILIES[fb](n, rng), rng)


# --- an independent SQP from ε = 0, and the second-order check ---------------------------------


def _problem(z0: Complex, z1: Complex, method: str, t: float):
    from core import polygon

    return _problem_of(polygon.invariants(z0), polygon.invariants(z1), method, t)


def _solved_problem(blender, t: float):
    """The closing problem at t exactly as ``blender``'s solver interpolates it (``core.closure.interpolate``)."""
    from core import closure

    p = blender._pair
    return closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, t)


def _problem_of(i0, i1, method: str, t: float):
    """:func:`_problem` from the two curves' invariants."""
    d = (1 - t) * i0.lengths + t * i1.lengths
    dsum = np.roll(d, 1) + d
    if method == "angle":
        delta = (1 - t) * i0.angles + t * i1.angles
    else:
        delta = 0.5 * ((1 - t) * i0.curvatures + t * i1.curvatures) * dsum
    return d, delta, 4.0 / dsum**2


def _frames(d, theta):
    """Prefix products P_k (k = 0..n) as (n+1, 2, 2) matrices, by plain sequential products."""
    n = d.size
    out = np.empty((n + 1, 2, 2), dtype=np.complex128)
    p = np.eye(2, dtype=np.complex128)
    out[0] = p
    for k in range(n):
        r = np.exp(0.5j * theta[k])
        c, s = math.cosh(0.5 * d[k]), math.sinh(0.5 * d[k])
        m = np.array([[r * c, r * s], [np.conj(r) * s, np.conj(r) * c]])
        p = p @ m
        out[k + 1] = p
    return out


def _f(s):
    return np.array([s[0, 1].real, s[0, 1].imag, s[0, 0].imag])


def _jacobian(frames):
    """∂F/∂ε_k from ∂S/∂ε_k = P_k X P_k⁻¹ S, X = diag(i/2, −i/2)."""
    s = frames[-1]
    x = np.diag([0.5j, -0.5j])
    jac = np.empty((3, frames.shape[0] - 1))
    for k in range(frames.shape[0] - 1):
        p = frames[k]
        pinv = np.array([[p[1, 1], -p[0, 1]], [-p[1, 0], p[0, 0]]])
        jac[:, k] = _f(p @ x @ pinv @ s)
    return jac, s


def _least_norm_steps(d, delta, w, eps, iterations: int, *, sqp: bool) -> tuple[float, NDArray[np.float64]]:
    """Least-norm steps on the closure conditions from ``eps``, each halved until the (scaled)
    residual decreases; ``(residual, ε)``.

    With ``sqp`` each step is the SQP step toward the smallest correction whose linearised
    polygon closes, ``−W⁻¹Jᵀμ − ε``; without, a Gauss–Newton pull-back onto the closed polygons,
    ``−W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹F``, which moves ε as little as it can.
    """
    sigma = min(1.0, float(d.sum()))
    row = np.array([1 / sigma, 1 / sigma, 1.0])
    eps = np.array(eps, dtype=np.float64)

    def resid(e):
        fr = _frames(d, delta + e)
        return float(np.max(np.abs(_f(fr[-1]) * row))), fr

    r, fr = resid(eps)
    for _ in range(iterations):
        if not np.isfinite(r):
            break
        jac, s = _jacobian(fr)
        jac = jac * row[:, None]
        f = _f(s) * row
        pull = eps if sqp else np.zeros_like(eps)
        try:
            mu = np.linalg.solve((jac / w) @ jac.T, f - jac @ pull)
        except np.linalg.LinAlgError:
            break
        step = -(jac.T @ mu) / w - pull
        if r < 1e-11 and np.max(np.abs(step)) < 1e-10:
            break
        a = 1.0
        while a > 1e-6:
            r_try, fr_try = resid(eps + a * step)
            if np.isfinite(r_try) and r_try < (1 - 1e-4 * a) * r + 1e-13:
                break
            a *= 0.5
        if a <= 1e-6:
            break
        eps, r, fr = eps + a * step, r_try, fr_try
    return r, eps


def _sqp_from_zero(d, delta, w, iterations: int = 80) -> tuple[bool, NDArray[np.float64]]:
    """Least-norm SQP steps from ε = 0 with residual backtracking; ``(closed, ε)``."""
    r, eps = _least_norm_steps(d, delta, w, np.zeros(d.size), iterations, sqp=True)
    return bool(r < 1e-9), eps


def _turning(d, theta) -> int | None:
    """Turning number of the closed polygon with lengths ``d`` and unwrapped angles ``theta``:
    its vertices ``P_k · 0`` from :func:`_frames`, their turning number, and one more for every
    ``2π`` by which ``Σ θ`` exceeds the vertices' own exterior angles (None if it cannot be placed)."""
    from core import polygon

    fr = _frames(d, theta)[:-1]
    z = fr[:, 0, 1] / np.conj(fr[:, 0, 0])
    if not np.all(np.isfinite(z)) or np.any(np.abs(z) >= 1.0):
        return None
    try:
        inv = polygon.invariants(z)
    except ValueError:
        return None
    return polygon.turning_number(z) + int(round((float(np.sum(theta)) - float(np.sum(inv.angles))) / (2 * math.pi)))


def _closes_as_ends(d, delta, w, ends) -> tuple[bool, NDArray[np.float64]]:
    """The independent SQP from ε = 0: ``(closed, ε)``, closed only with one of the ends' turning
    numbers (a closure that winds another number of times is another curve, not a solution)."""
    closed, eps = _sqp_from_zero(d, delta, w)
    return closed and _turning(d, delta + eps) in ends, eps


#: the start vertices (as fractions of n) that the large-curve check shoots from (:func:`_shoots_as_ends`)
SHOOTING_ANCHORS = (0.0, 0.25, 0.5, 0.75)


def _shoots_as_ends(z0: Complex, z1: Complex, method: str, t: float, ends) -> tuple[bool, int | None]:
    """The second check for curves of large size: multiple shooting, from four start vertices.

    For each start vertex k (:data:`SHOOTING_ANCHORS`; both curves' vertex lists rotated to begin
    there, which rotates the interpolated problem and its solutions alike), a frame at every vertex
    started at the two rotated walks interpolated along geodesics (``core.shooting.frames_guess``),
    the correction and frames found by the penalty path (``core.shooting.penalty_path``), then,
    rotated back, Gauss–Newton pull-back steps on the single product written here
    (:func:`_least_norm_steps`) and the turning number of the closed polygon (:func:`_turning`).
    The solver's own last resort (``core.shooting.Shooting``) shoots from vertex 0 alone with a
    pull-back of its own: this is a wider search with the same penalty path, not code independent
    of it (the SQP from ε = 0 of this module is). ``(closed with an end's turning number at some
    start, turning number of a closed polygon or None)``: the first start that closes as an end
    does, else the first that closes at all.
    """
    from core import polygon, shooting

    d, delta, w = _problem(z0, z1, method, t)
    n = d.size
    other = None
    for fraction in SHOOTING_ANCHORS:
        k = int(fraction * n)
        i0, i1 = polygon.invariants(np.roll(z0, -k)), polygon.invariants(np.roll(z1, -k))
        theta0, theta1 = _problem_of(i0, i1, method, 0.0)[1], _problem_of(i0, i1, method, 1.0)[1]
        frames = shooting.frames_guess(i0.lengths, i1.lengths, theta0, theta1, t)
        eps = shooting.penalty_path(np.roll(d, -k), np.roll(delta, -k), np.roll(w, -k), frames)[0]
        if not np.all(np.isfinite(eps)):
            continue
        r, eps = _least_norm_steps(d, delta, w, np.roll(eps, k), 30, sqp=False)
        m = _turning(d, delta + eps) if r < 1e-9 else None
        if m is not None and m in ends:
            return True, m
        other = m if other is None else other
    return False, other


def _reduced_hessian_min(d, delta, w, eps) -> float:
    """Smallest eigenvalue of the Lagrangian Hessian on the constraints' tangent space, over its largest."""
    fr = _frames(d, delta + eps)
    jac, s = _jacobian(fr)
    lam = np.linalg.lstsq(jac.T, -w * eps, rcond=None)[0]
    n = d.size
    x = np.diag([0.5j, -0.5j])
    ys = np.empty((n, 2, 2), dtype=np.complex128)
    for k in range(n):
        p = fr[k]
        ys[k] = p @ x @ np.array([[p[1, 1], -p[0, 1]], [-p[1, 0], p[0, 0]]])
    ys_s = ys @ s  # Y_k S
    # ∂²S/∂ε_j∂ε_k = Y_j Y_k S for j ≤ k
    prod = np.einsum("jab,kbc->jkac", ys, ys_s)
    t = lam[0] * prod[..., 0, 1].real + lam[1] * prod[..., 0, 1].imag + lam[2] * prod[..., 0, 0].imag
    h = np.triu(t) + np.triu(t, 1).T + np.diag(w)
    q, _ = np.linalg.qr(jac.T, mode="complete")
    z = q[:, 3:]
    if z.shape[1] == 0:  # n = 3: the closed polygons near ε are isolated, trivially a strict minimum
        return 1.0
    ev = np.linalg.eigvalsh(z.T @ h @ z)
    return float(ev[0] / max(abs(ev[-1]), 1e-300))


#: a correction whose stationarity (:func:`_stationarity`) is above this is no KKT point: the
#: solver's own threshold (the check here computes the stationarity independently)
STATIONARY_TOL = descent.STATIONARY_TOL


def _stationarity(d, delta, w, eps) -> float:
    """``‖W ε + Jᵀ λ‖∞ / ‖W ε‖∞`` with λ by least squares: at a KKT point (a candidate for the
    smallest correction) rounding-small (1e−15 on ordinary curves, 1e−9 at hyperbolic radius 4–5),
    about 1 at a closed polygon that is none (multiple shooting's); 0 at ε = 0."""
    g = w * eps
    scale = float(np.max(np.abs(g)))
    if scale == 0.0:
        return 0.0
    jac, _ = _jacobian(_frames(d, delta + eps))
    lam = np.linalg.lstsq(jac.T, -g, rcond=None)[0]
    return float(np.max(np.abs(g + jac.T @ lam))) / scale


def _misreported(blend, not_strict: bool) -> bool:
    """Whether ``Blend.minimal`` contradicts this module's check: a non-minimum not reported False, or a
    strict minimum reported False (None, not checked, is no contradiction for a strict minimum)."""
    return (blend.minimal is not False) if not_strict else (blend.minimal is False)


def _not_strict_minimum(d, delta, w, eps, tol: float, low=None) -> tuple[bool, bool]:
    """``(not a strict local minimum, not even stationary)``: not stationary (:data:`STATIONARY_TOL`),
    or the reduced Hessian's smallest eigenvalue ≤ ``tol`` of its largest. With ``low`` (a
    ``Blend.correction_low``) the check runs in 60-digit arithmetic (:func:`_precise_check`)."""
    if low is not None:
        stationarity, smallest = _precise_check(d, delta, w, eps, low)
        moving = stationarity > STATIONARY_TOL
        return moving or smallest <= tol, moving
    moving = _stationarity(d, delta, w, eps) > STATIONARY_TOL
    return moving or _reduced_hessian_min(d, delta, w, eps) <= tol, moving


#: digits of the independent check of corrections that need more than float64
PRECISE_DIGITS = 60


def _precise_check(d, delta, w, eps, low) -> tuple[float, float]:
    """``(stationarity, smallest / largest eigenvalue of the reduced Hessian)`` of ``ε = eps + low``,
    the walk by plain sequential 2×2 products in :data:`PRECISE_DIGITS`-digit mpmath arithmetic.

    The minima of curves of large hyperbolic size lie where float64 products lose ~12 digits
    (``max_k |P_k|² ~ 1e12``), so :func:`_stationarity` and :func:`_reduced_hessian_min` cannot
    judge them. The problem's data are taken as the solver takes them — ``cos, sin(δ_k/2)`` and
    ``cosh, sinh(d_k/2)`` rounded once to float64 — since a change of one rounding in δ moves the
    closure there by ~1e−16 ``max |P|²``; everything else (the rotations by ε, the products, ``Y_k``,
    the second derivatives ``Y_j Y_k S``) is computed here at 60 digits, independently of
    ``core.extended``. The multipliers are the least-squares ones at 60 digits too; only the reduced
    Hessian's eigenvalues are float64."""
    from tiler.animate.extras import require

    mpmath = require("mpmath", "the 60-digit check of minima beyond float64 (--large)", "bench")
    with mpmath.workdps(PRECISE_DIGITS):
        n = d.size
        cd, sd = np.cos(0.5 * delta), np.sin(0.5 * delta)
        ch, sh = np.cosh(0.5 * d), np.sinh(0.5 * d)
        p = [[mpmath.mpc(1), mpmath.mpc(0)], [mpmath.mpc(0), mpmath.mpc(1)]]
        frames = []
        for k in range(n):
            frames.append(p)
            r = mpmath.mpc(cd[k], sd[k]) * mpmath.expj((mpmath.mpf(eps[k]) + mpmath.mpf(low[k])) / 2)
            m = [[r * ch[k], r * sh[k]], [mpmath.conj(r) * sh[k], mpmath.conj(r) * ch[k]]]
            p = [[p[0][0] * m[0][0] + p[0][1] * m[1][0], p[0][0] * m[0][1] + p[0][1] * m[1][1]],
                 [p[1][0] * m[0][0] + p[1][1] * m[1][0], p[1][0] * m[0][1] + p[1][1] * m[1][1]]]
        s = p
        half = mpmath.mpc(0, 0.5)
        ys, yss = [], []
        for q in frames:
            det = q[0][0] * q[1][1] - q[0][1] * q[1][0]
            # Y = Q X Q⁻¹ with X = diag(i/2, −i/2)
            y00 = half * (q[0][0] * q[1][1] + q[0][1] * q[1][0]) / det
            y01 = -2 * half * q[0][0] * q[0][1] / det
            y10 = 2 * half * q[1][0] * q[1][1] / det
            ys.append((y00, y01, y10, -y00))
            yss.append((y00 * s[0][0] + y01 * s[1][0], y00 * s[0][1] + y01 * s[1][1],
                        y10 * s[0][0] - y00 * s[1][0], y10 * s[0][1] - y00 * s[1][1]))
        jac_mp = [(v[1].real, v[1].imag, v[0].imag) for v in yss]
        e = np.asarray(eps, dtype=np.float64) + np.asarray(low, dtype=np.float64)
        g_mp = [mpmath.mpf(w[k]) * (mpmath.mpf(eps[k]) + mpmath.mpf(low[k])) for k in range(n)]
        # λ by least squares at 60 digits (normal equations, 3 x 3): Jᵀ λ cancels W ε there from
        # terms up to 1e13 times larger and the three rows of J are nearly dependent (condition
        # ~1e13), so float64's J, λ or least squares (whose cut-off drops the smallest direction)
        # misjudge it
        normal = mpmath.matrix(3, 3)
        rhs = mpmath.matrix(3, 1)
        for k in range(n):
            for c in range(3):
                rhs[c] -= jac_mp[k][c] * g_mp[k]
                for c2 in range(3):
                    normal[c, c2] += jac_mp[k][c] * jac_mp[k][c2]
        lam = list(mpmath.lu_solve(normal, rhs))
        # an orthonormal basis of J's rows at 60 digits (Gram–Schmidt, twice): a float64 QR of the
        # nearly dependent rows would tilt the tangent space by ~1e−3 along the third
        basis = []
        for c in range(3):
            v = [row[c] for row in jac_mp]
            for _ in range(2):
                for q in basis:
                    dot = mpmath.fsum(a * b for a, b in zip(v, q))
                    v = [a - dot * b for a, b in zip(v, q)]
            size = mpmath.sqrt(mpmath.fsum(a * a for a in v))
            basis.append([a / size for a in v])
        rows = np.array([[float(a) for a in q] for q in basis])
        r = [g_mp[k] + sum(jac_mp[k][c] * lam[c] for c in range(3)) for k in range(n)]
        stationarity = float(max(abs(x) for x in r)) / float(np.max(np.abs(w * e)))
        h = np.diag(np.asarray(w, dtype=np.float64))
        l0, l1, l2 = lam
        for j in range(n):
            y = ys[j]
            for k in range(j, n):
                v = yss[k]
                m00 = y[0] * v[0] + y[1] * v[2]
                m01 = y[0] * v[1] + y[1] * v[3]
                t = float(l0 * m01.real + l1 * m01.imag + l2 * m00.imag)
                h[j, k] += t
                if k != j:
                    h[k, j] += t
    z = np.linalg.qr(rows.T, mode="complete")[0][:, 3:]
    ev = np.linalg.eigvalsh(z.T @ h @ z)
    return stationarity, float(ev[0] / max(abs(ev[-1]), 1e-300))


# --- the measurement ------------------------------------------------------------------------------


def _sweep(blender, ts):
    from core import BlendError

    out = {}
    for t in ts:
        try:
            out[float(t)] = blender.at(float(t))
        except BlendError:
            out[float(t)] = None
    return out


def _jump(blender, a: float, b: float, va, vb) -> float | None:
    """Bisect [a, b] to DT: the t of a jump > JUMP that does not shrink, else None."""
    from core import BlendError

    while b - a > DT:
        m = 0.5 * (a + b)
        try:
            vm = blender.at(m).vertices
        except BlendError:
            return None
        if np.max(np.abs(vm - va)) >= np.max(np.abs(vb - vm)):
            b, vb = m, vm
        else:
            a, va = m, vm
    return 0.5 * (a + b) if np.max(np.abs(vb - va)) > JUMP else None


def measure(
    *,
    seed: int = 0,
    pairs: int = 40,
    methods: tuple[str, ...] = ("angle", "curvature"),
    quick: bool = False,
    n_max: int = 2000,
    grid: int = 21,
    second_order_n: int = 200,
    large: bool = False,
) -> dict[str, Any]:
    """Run the benchmark; see the module docstring for what is counted.

    Parameters
    ----------
    seed : int
        Seed of the pair generator (the pairs are reproducible per seed).
    pairs : int
        Number of random pairs (each blended with every method).
    methods : tuple of str
        Blending methods to run.
    quick : bool
        A smoke-test run: 4 pairs, n ≤ 60, 9 values of t (seconds).
    n_max : int
        Largest vertex count drawn.
    grid : int
        Number of t values of the sweep (0 … 1).
    second_order_n : int
        Largest n at which the dense second-order check and the independent SQP are run.
    large : bool
        Also run :func:`measure_large` (minutes).

    Returns
    -------
    dict
        ``per_method[method]`` with the counts and shares, ``cases`` with the pairs that
        showed something, and ``seconds``.
    """
    import core
    from core import polygon

    if quick:
        pairs, n_max, grid, second_order_n = min(pairs, 4), min(n_max, 60), 9, min(second_order_n, 60)
    rng = np.random.default_rng(seed)
    drawn = [_pair(rng, n_max) for _ in range(pairs)]
    ts = np.linspace(0.0, 1.0, grid)
    start = time.perf_counter()
    per_method: dict[str, dict[str, Any]] = {}
    cases: list[dict[str, Any]] = []
    for method in methods:
        stats = {"pairs": 0, "with_unlisted_jump": 0, "with_folds": 0, "blends": 0, "errors": 0,
                 "false_errors": 0, "wrong_turning": 0, "checked_second_order": 0, "not_strict_minimum": 0,
                 "not_stationary": 0, "minimal_misreported": 0, "compared": 0, "worse_than_other": 0}
        for label, z0, z1 in drawn:
            blender = core.Blender(z0, z1, method=method)
            folds = blender.folds
            stats["pairs"] += 1
            stats["with_folds"] += bool(folds)
            res = _sweep(blender, ts)
            small = z0.size <= second_order_n
            unlisted = []
            for a, b in zip(ts[:-1], ts[1:]):
                ra, rb = res[float(a)], res[float(b)]
                if ra is None or rb is None:
                    continue
                if np.max(np.abs(rb.vertices - ra.vertices)) <= JUMP:
                    continue
                tj = _jump(blender, float(a), float(b), ra.vertices, rb.vertices)
                if tj is not None and not any(abs(tj - f) <= 2 * DT for f in folds):
                    unlisted.append(tj)
            stats["with_unlisted_jump"] += bool(unlisted)
            ends = (polygon.turning_number(z0), polygon.turning_number(z1))
            for t, r in res.items():
                stats["blends"] += 1
                if not 0.0 < t < 1.0:
                    stats["errors"] += r is None
                    continue
                d, delta, w = _problem(blender._pair.z0, blender._pair.z1, method, t)
                if r is not None:
                    m = _turning(d, delta + r.correction)
                    if m is not None and m not in ends:
                        stats["wrong_turning"] += 1
                        cases.append({"pair": label, "method": method, "t": t, "what": f"turning number {m}, ends {ends}"})
                if r is None or small:
                    closed, e_ref = _closes_as_ends(d, delta, w, ends)
                    if r is None:
                        stats["errors"] += 1
                        if closed:
                            stats["false_errors"] += 1
                            cases.append({"pair": label, "method": method, "t": t, "what": "false BlendError"})
                        continue
                    stats["checked_second_order"] += 1
                    saddle, moving = _not_strict_minimum(d, delta, w, r.correction, 1e-9, r.correction_low)
                    stats["minimal_misreported"] += _misreported(r, saddle)
                    if saddle:
                        stats["not_strict_minimum"] += 1
                        stats["not_stationary"] += moving
                        what = "not stationary (no KKT point)" if moving else "not a strict local minimum"
                        cases.append({"pair": label, "method": method, "t": t, "what": what})
                    others = [float(np.sum(w * e_ref**2))] if closed else []
                    other_end = 1.0 if r.branch == 0.0 else 0.0
                    ok, e_other, _, _ = blender._path.along(other_end, t)
                    if ok:
                        others.append(float(np.sum(w * e_other**2)))
                    if others:
                        stats["compared"] += 1
                        if r.objective > 1.001 * min(others) + 1e-12:
                            stats["worse_than_other"] += 1
                            cases.append({"pair": label, "method": method, "t": t,
                                          "what": f"objective {r.objective:.4g} > best other {min(others):.4g}"})
            if unlisted or folds:
                cases.append({"pair": label, "method": method, "folds": list(folds), "unlisted_jumps": unlisted})
        p = max(stats["pairs"], 1)
        stats["share_unlisted_jump"] = stats["with_unlisted_jump"] / p
        stats["share_folds"] = stats["with_folds"] / p
        stats["share_false_errors"] = stats["false_errors"] / max(stats["blends"], 1)
        stats["share_wrong_turning"] = stats["wrong_turning"] / max(stats["blends"], 1)
        stats["share_not_strict_minimum"] = stats["not_strict_minimum"] / max(stats["checked_second_order"], 1)
        stats["share_worse"] = stats["worse_than_other"] / max(stats["compared"], 1)
        per_method[method] = stats
    out = {"seed": seed, "pairs": pairs, "grid": grid, "n_max": n_max, "per_method": per_method,
           "cases": cases, "seconds": time.perf_counter() - start}
    if large:
        out.update(measure_large(methods=methods))
    return out


#: built-in shapes blended at large hyperbolic size (``--large``): each into the next
LARGE_PAIRS = (("circle", "star"), ("ellipse", "heart"), ("star", "heart"), ("heart", "circle"))
#: hyperbolic radii about 0 they are fitted into
LARGE_RADII = (0.5, 1.0, 2.0, 3.0, 4.0, 5.0)


def measure_large(*, radii: tuple[float, ...] = LARGE_RADII, n: int = 256, grid: int = 21,
                  methods: tuple[str, ...] = ("angle", "curvature")) -> dict[str, Any]:
    """Curves of large hyperbolic size: :data:`LARGE_PAIRS` at each radius, n vertices, ``grid`` values of t.

    A **failure** is a ``BlendError``; it is *false* where an independent solver closes the polygon
    with an end's turning number (the issue's target: none): the SQP from ε = 0 of this module
    (``false_by_sqp``) or multiple shooting from four start vertices (:func:`_shoots_as_ends`,
    ``false_by_shooting``; the solver's last resort shoots from one);
    ``closed_as_another_curve`` counts the failures that multiple shooting closes only as a curve
    winding another number of times (another curve, not an in-between). Every
    closed blend strictly between the ends is checked densely (:func:`_not_strict_minimum`):
    ``not_strict_minimum`` counts those that are not stationary (``not_stationary``, the closed
    polygons of multiple shooting) or whose reduced Hessian has a negative eigenvalue
    (last-resort results, ``Blend.branch`` NaN, where no branch of minima reaches t), out of
    ``checked``; ``wrong_turning`` those whose turning number neither end has (:func:`_turning`);
    ``minimal_misreported`` those where ``Blend.minimal`` contradicts that check (target: none);
    ``beyond_float64`` those whose minimum the double-double descent found
    (``Blend.correction_low``, checked at 60 digits); ``slowest`` the longest blend in seconds.
    """
    import core
    from core import polygon, shapes

    start = time.perf_counter()
    rows = []
    for radius in radii:
        for method in methods:
            fails = false = false_sqp = false_shooting = other = checked = saddles = moving = wrong = misreported = 0
            beyond, slowest = 0, 0.0
            for a, b in LARGE_PAIRS:
                z0, z1 = shapes.get(a, n, radius=radius), shapes.get(b, n, radius=radius)
                ends = (polygon.turning_number(z0), polygon.turning_number(z1))
                blender = core.Blender(z0, z1, method=method)
                for t in np.linspace(0.0, 1.0, grid):
                    d, delta, w = _problem(blender._pair.z0, blender._pair.z1, method, float(t))
                    began = time.perf_counter()
                    try:
                        res = blender.at(float(t))
                    except core.BlendError:
                        slowest = max(slowest, time.perf_counter() - began)
                        fails += 1
                        by_sqp = _closes_as_ends(d, delta, w, ends)[0]
                        by_shooting, m = _shoots_as_ends(blender._pair.z0, blender._pair.z1, method, float(t), ends)
                        false_sqp += by_sqp
                        false_shooting += by_shooting
                        false += by_sqp or by_shooting
                        other += m is not None and not by_shooting
                        continue
                    slowest = max(slowest, time.perf_counter() - began)
                    if 0.0 < t < 1.0:
                        checked += 1
                        beyond += res.correction_low is not None
                        # a minimum beyond float64 is checked on the solver's problem to the last bit:
                        # where max |P|^2 ~ 1e16, one ulp of delta (this module's interpolation rounds
                        # 16 of heart -> circle's 256 angles at t = 0.55 differently) moves closure by 2
                        exact = (d, delta, w) if res.correction_low is None else _solved_problem(blender, float(t))
                        saddle, not_kkt = _not_strict_minimum(*exact, res.correction, -1e-9, res.correction_low)
                        misreported += _misreported(res, saddle)
                        saddles += saddle
                        moving += not_kkt
                        m = _turning(d, delta + res.correction)
                        wrong += m is not None and m not in ends
            rows.append({"radius": radius, "method": method, "blends": len(LARGE_PAIRS) * grid, "failures": fails,
                         "false_failures": int(false), "false_by_sqp": int(false_sqp),
                         "false_by_shooting": int(false_shooting), "closed_as_another_curve": int(other),
                         "checked": checked, "not_strict_minimum": int(saddles), "not_stationary": int(moving),
                         "wrong_turning": int(wrong), "minimal_misreported": int(misreported),
                         "beyond_float64": int(beyond), "slowest": slowest})
    return {"large": rows, "seconds_large": time.perf_counter() - start}


def format_table(result: dict[str, Any]) -> str:
    """The result of :func:`measure` as a plain-text table (one line per method, then the cases)."""
    lines = [
        f"held-out robustness: {result['pairs']} random pairs (seed {result['seed']}, n 3-{result['n_max']}), "
        f"{result['grid']} values of t, {result['seconds']:.0f} s",
        f"{'method':<10} {'unlisted jumps':>15} {'with folds':>11} {'false errors':>13} "
        f"{'wrong turning':>14} {'not strict min':>15} {'> 1.001x other':>15}",
    ]
    for method, s in result["per_method"].items():
        lines.append(
            f"{method:<10} {100 * s['share_unlisted_jump']:>14.1f}% {100 * s['share_folds']:>10.1f}% "
            f"{100 * s['share_false_errors']:>12.2f}% {100 * s['share_wrong_turning']:>13.2f}% "
            f"{100 * s['share_not_strict_minimum']:>14.2f}% {100 * s['share_worse']:>14.2f}%"
        )
        lines.append(
            f"{'':<10} ({s['with_unlisted_jump']}/{s['pairs']} pairs, {s['with_folds']}/{s['pairs']} pairs, "
            f"{s['false_errors']}/{s['blends']} blends ({s['errors']} errors), {s['wrong_turning']}/{s['blends']}, "
            f"{s['not_strict_minimum']}/{s['checked_second_order']}, {s['worse_than_other']}/{s['compared']}); "
            f"Blend.minimal misreported {s.get('minimal_misreported', 0)}/{s['checked_second_order']}"
        )
    for c in result["cases"][:40]:
        lines.append("  " + ", ".join(f"{k} {v}" for k, v in c.items()))
    if "large" in result:
        lines.append(f"large curves ({', '.join(a + '->' + b for a, b in LARGE_PAIRS)}; n = 256, 21 t), "
                     f"{result['seconds_large']:.0f} s")
        lines.append(f"{'radius':>6} {'method':<10} {'failures':>9} {'false (SQP from 0, shooting)':>29} "
                     f"{'other curve':>12} {'not strict min':>15} {'of them not KKT':>16} {'wrong turning':>14} "
                     f"{'minimal misreported':>20} {'beyond float64':>15} {'slowest':>8}")
        for r in result["large"]:
            false = f"{r['false_failures']} ({r['false_by_sqp']}, {r['false_by_shooting']})"
            lines.append(f"{r['radius']:>6} {r['method']:<10} {r['failures']:>4}/{r['blends']:<4} {false:>29} "
                         f"{r['closed_as_another_curve']:>12} {r['not_strict_minimum']:>8}/{r['checked']:<6} "
                         f"{r['not_stationary']:>16} "
                         f"{r['wrong_turning']:>14} {r.get('minimal_misreported', 0):>20} "
                         f"{r.get('beyond_float64', 0):>15} {r.get('slowest', 0.0):>7.0f}s")
    return "\n".join(lines)


#: The name every benchmark module's table function has (:mod:`tiler.cli.commands.bench`).
report = format_table

"""From a saddle of the closing problem down to a strict local minimum beside it.

The last resorts of :meth:`core.closure.Path.solve` (the SQP from ε = 0, the branches followed
past their folds without the saddle test, and :mod:`core.growth`) return a KKT point of the blend
at t, which may be a saddle: the Lagrangian's Hessian on the tangent space of the three closure
conditions (the *reduced Hessian*) has a negative eigenvalue, and closed polygons with a smaller
correction lie right beside it. On curves of large hyperbolic size that is often so because the
branch of minima from an end does not turn back at a fold but splits (a symmetry-breaking
bifurcation): on circle → star at radius 5 (n = 256, Alg. 1) the branch from 0 loses its
minimality at t ≈ 0.003 without turning back and goes on as saddles with one negative
eigenvalue, while a pair of minima, mirror images, splits off beside it (docs/solver.md §8).

:func:`descend` goes down to such a minimum: it builds the reduced Hessian densely (only for
``n <= core.closure._DENSE_MAX_N``), steps along the eigenvector of its smallest eigenvalue by
:data:`DESCENT_STEP` (radians, largest component; halved until the step lowers the objective) to
both sides, pulls each step back onto the
closed polygons (``core.closure.pull_back``), and lowers the objective by a feasible descent: the
component of ``ε`` tangent to the closed polygons (in the metric of the weights W) is the
descent direction, each step along it pulled back onto the closed polygons and kept if the
objective fell (Armijo), until the tangent component is at rounding level or no step can be
pulled back. The solver's own corrector (``core.closure._newton``) then polishes the point and
must confirm a strict minimum by its inertia test. The lower of the two sides is kept (the side
of the eigenvector's largest component first, on a tie). The result depends on the KKT point
alone, so a cold blend and a :class:`~core.blend.Blender` agree.

:func:`descend_extended` is the last step for what is still no strict minimum (multiple
shooting's closed polygons, saddles :func:`descend` cannot leave): a trust-region descent whose
walk runs in double-double arithmetic (:mod:`core.extended`), for the minima of curves of large
hyperbolic size, which lie where the float64 walk has lost most of its digits.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from core import closure, extended, polygon

__all__ = ["descend", "descend_extended", "is_strict_minimum", "reduced_hessian", "DESCENT_STEP", "DESCENT_STEPS",
           "EXTENDED_MARGIN", "EXTENDED_STEPS", "MIDDLE_HESSIAN_CMAX", "PULL_BACK_INNER", "SADDLE_TOL",
           "STATIONARY_TOL"]

#: the first step from the saddle along its direction of negative curvature (radians, largest ε_k)
DESCENT_STEP = 3e-3
#: at most this many feasible-descent steps on each side
DESCENT_STEPS = 400
#: a reduced Hessian whose smallest eigenvalue is above −this × its largest is not a saddle's
SADDLE_TOL = 1e-9
#: a closed polygon whose ``‖W ε + Jᵀ λ‖∞`` (λ by least squares) is above this share of ``‖W ε‖∞``
#: is no KKT point: rounding-small at the solver's KKT points (1e−15 on ordinary curves, 1e−9 at
#: hyperbolic radius 4–5), about 1 at multiple shooting's closed polygons
STATIONARY_TOL = 1e-4
#: at most this many trust-region steps of :func:`descend_extended` (about 20 ms a step at n = 256;
#: on ``tiler bench core --robust --large`` the slowest, heart → circle at t = 0.35 and circle →
#: star at t = 0.45, both at radius 5, reach their minima in 1003 and 1083)
EXTENDED_STEPS = 2500
#: :func:`descend_extended` claims a strict minimum only with a stationarity this share of
#: :data:`STATIONARY_TOL` (a margin from when its multipliers were float64's, whose stationarity and
#: an independent 60-digit check's differed by a factor of 2 where ``max |P|² ~ 1e15``; at the
#: minima it reaches now, the 60-digit check reads 1e−13–2e−10)
EXTENDED_MARGIN = 0.1


def reduced_hessian(d, delta, w, eps) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The reduced Hessian at the closed polygon ``δ + ε``: ``(eigenvalues, eigenvectors in ε)``.

    ``∂S/∂ε_k = Y_k S`` with ``Y_k = P_k X P_k⁻¹`` (``P_k`` the walk's prefix products,
    ``X = diag(i/2, −i/2)``), so ``∂²S/∂ε_j∂ε_k = Y_j Y_k S`` for ``j ≤ k``; the multipliers λ
    are those of ``W ε + Jᵀ λ = 0`` (least squares) and the Hessian ``W + Σ_i λ_i ∂²F_i`` is taken
    on the null space of J (built by :func:`_reduced`; its eigenvectors carried back into ε by the
    same reflections). Eigenvectors are columns, eigenvalues ascending. O(n³) for the
    eigenvalues: meant for ``n <= core.closure._DENSE_MAX_N``.
    """
    reduced, _, reflections = _reduced(d, delta, w, eps)
    values, u = np.linalg.eigh(reduced)
    vectors = np.zeros((d.size, u.shape[1]))
    vectors[3:] = u
    for i, v, scale in reversed(reflections):  # Z u = H_0 H_1 H_2 (0, u)
        vectors[i:] -= np.outer(v, scale * (v @ vectors[i:]))
    return values, vectors


def _walk_derivatives(d, delta, eps):
    """``(Y_k (n, 2, 2), Y_k S, J (3, n))`` of the closed polygon ``δ + ε`` (see :func:`reduced_hessian`)."""
    pa, pb = polygon.prefix_products(np.ascontiguousarray(delta + eps), np.ascontiguousarray(d))
    a, b = pa[:-1], pb[:-1]
    y = np.empty((d.size, 2, 2), dtype=np.complex128)
    y[:, 0, 0] = 0.5j * (np.abs(a) ** 2 + np.abs(b) ** 2)
    y[:, 0, 1] = -1j * a * b
    y[:, 1, 0] = np.conj(y[:, 0, 1])
    y[:, 1, 1] = -y[:, 0, 0]
    s = np.array([[pa[-1], pb[-1]], [np.conj(pb[-1]), np.conj(pa[-1])]])
    ys = y @ s
    return y, ys, polygon.closure_residual(ys).T


def is_strict_minimum(d, delta, w, eps) -> bool:
    """Whether the closed polygon ``δ + ε`` is a strict local minimum of its closing problem, by
    the second-order check: stationary (``‖W ε + Jᵀ λ‖∞ <=`` :data:`STATIONARY_TOL` ``‖W ε‖∞``,
    λ by least squares) and the reduced Hessian ``H_r`` of :func:`reduced_hessian` positive
    definite up to rounding: ``H_r + SADDLE_TOL ‖H_r‖_F I`` has a Cholesky factor (no eigenvalue
    below ``−``:data:`SADDLE_TOL` ``‖H_r‖_F``). ``H_r`` is built in O(n²) (:func:`_reduced`) and
    factored once: about 4 ms at n = 256 and 20 ms at n = 512 (7 and 33 ms with the eigenvalues of
    :func:`reduced_hessian`; 50 and 900 ms with a complete QR and all (n, n) products). With
    n = 3 the closed polygons near ε are isolated, and a stationary ε is a strict minimum."""
    reduced, stationarity, _ = _reduced(d, delta, w, eps)
    if not stationarity <= STATIONARY_TOL:
        return False
    if reduced.shape[0] == 0:
        return True
    shift = SADDLE_TOL * float(np.linalg.norm(reduced))
    try:
        np.linalg.cholesky(reduced + shift * np.eye(reduced.shape[0]))
    except np.linalg.LinAlgError:
        return False
    return True


def _reduced(d, delta, w, eps) -> tuple[NDArray[np.float64], float, list]:
    """``(H_r, stationarity, reflections)``: the reduced Hessian on an orthonormal basis of the null
    space of J, ``‖W ε + Jᵀ λ‖∞ / ‖W ε‖∞`` (0 at ε = 0), and the Householder reflections
    ``(i, v, 2 / vᵀv)`` whose product's last n − 3 columns are that basis.

    The multipliers' combination of the second derivatives is one complex product of n × 4 by
    4 × n: ``Σ_c λ_c F_c(M) = Re tr(C M)`` for ``F = (Re M01, Im M01, Im M00)``, ``C10 = λ0 − iλ1``,
    ``C00 = −iλ2``, so ``Σ_c λ_c F_c(Y_j Y_k S) = Re Σ_ab (Y_j)_ab (Y_k S C)_ba`` (j ≤ k). The null
    space comes from three Householder reflections ``H_i`` that take Jᵀ to upper triangular form:
    ``H_r`` is the trailing block of ``H_2 H_1 H_0 h H_0 H_1 H_2``, rank-one updates of O(n²).
    """
    y, ys, jac = _walk_derivatives(d, delta, eps)
    n = d.size
    g = w * eps
    lam = np.linalg.lstsq(jac.T, -g, rcond=None)[0]
    scale = float(np.max(np.abs(g)))
    stationarity = float(np.max(np.abs(g + jac.T @ lam))) / scale if scale > 0.0 else 0.0
    c = np.zeros((2, 2), dtype=np.complex128)
    c[1, 0], c[0, 0] = lam[0] - 1j * lam[1], -1j * lam[2]
    second = (y.reshape(n, 4) @ np.swapaxes(ys @ c, 1, 2).reshape(n, 4).T).real
    h = np.triu(second) + np.triu(second, 1).T + np.diag(w)
    basis = jac.T.copy()
    reflections = []
    for i in range(min(3, n)):
        v = basis[i:, i].copy()
        v[0] += math.copysign(float(np.linalg.norm(v)), float(v[0]) if v[0] != 0.0 else 1.0)
        vv = float(v @ v)
        if vv == 0.0:
            continue
        scale = 2.0 / vv
        basis[i:, i:] -= np.outer(v, scale * (v @ basis[i:, i:]))
        h[i:, :] -= np.outer(v, scale * (v @ h[i:, :]))
        h[:, i:] -= np.outer(scale * (h[:, i:] @ v), v)
        reflections.append((i, v, scale))
    return h[3:, 3:], stationarity, reflections


def _objective(w, e) -> float:
    return 0.5 * float(np.sum(w * e * e))


def _closed_tol(n: int, cmax: float) -> float:
    """Ten times the corrector's rounding allowance for the closure residual."""
    return 10.0 * closure.closed_tol(n, cmax)


def _feasible_descent(d, delta, w, e, evaluate) -> NDArray[np.float64]:
    """Lower ``½ Σ w ε²`` over the closed polygons from the closed ``e`` (module docstring)."""
    _, jac, _ = evaluate(e)
    obj = _objective(w, e)
    alpha = 1e-3
    for _ in range(DESCENT_STEPS):
        try:
            mu = np.linalg.solve((jac / w) @ jac.T, jac @ e)
        except np.linalg.LinAlgError:
            break
        g = e - (jac.T @ mu) / w
        if np.max(np.abs(w * g)) <= 1e-12 * (1.0 + np.max(np.abs(w * e))):
            break
        alpha = min(1.0, 2.0 * alpha)
        while alpha > 1e-12:
            e_try = closure.pull_back(d, delta, w, e - alpha * g)
            f_try, jac_try, c_try = evaluate(e_try)
            o_try = _objective(w, e_try)
            if np.max(np.abs(f_try)) <= _closed_tol(e.size, c_try) and o_try < obj - 1e-4 * alpha * float(np.sum(w * g * g)):
                break
            alpha *= 0.5
        if alpha <= 1e-12:
            break
        e, jac, obj = e_try, jac_try, o_try
    return e


def descend(d, delta, w, eps) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float, int]:
    """A strict minimum below the KKT point ``ε`` of the problem ``(d, δ, w)``, if it is a saddle.

    Returns ``(ok, ε, λ, residual, iterations)``: ``ok`` where ``ε`` was a saddle and a strict
    minimum with a smaller objective was reached from it (module docstring); otherwise ``ok`` is
    False and the rest is unspecified.
    """
    n = d.size
    fail = (False, eps, np.zeros(3), math.inf, 0)
    if n > closure._DENSE_MAX_N or n < 4:
        return fail
    values, vectors = reduced_hessian(d, delta, w, eps)
    if not values[0] < -SADDLE_TOL * max(abs(values[-1]), 1e-300):
        return fail
    v = vectors[:, 0]
    v = v * (DESCENT_STEP / np.max(np.abs(v)))
    if v[np.argmax(np.abs(v))] < 0.0:
        v = -v
    evaluate, row = closure.scaled_closure(d, delta)
    start = _objective(w, eps)
    best = None
    iterations = 0
    for side in (v, -v):
        # the largest step (halved from DESCENT_STEP) whose pull-back is closed and lower
        scale = 1.0
        while scale >= 1e-4:
            e = closure.pull_back(d, delta, w, eps + scale * side)
            f, _, cmax = evaluate(e)
            if np.max(np.abs(f)) <= _closed_tol(n, cmax) and _objective(w, e) < start:
                break
            scale *= 0.5
        if scale < 1e-4:
            continue
        e = _feasible_descent(d, delta, w, e, evaluate)
        _, jac, _ = evaluate(e)
        lam = row * np.linalg.lstsq(jac.T, -w * e, rcond=None)[0]  # the multipliers of the unscaled rows
        status, its, rf = closure._newton(d, delta, w, e, lam, 20, False, True, math.inf, closure._LOOSE, math.inf)
        iterations += int(its)
        if status == closure._OK and _objective(w, e) < (start if best is None else _objective(w, best[0])):
            best = (e, lam, float(rf))
    if best is None:
        return False, eps, np.zeros(3), math.inf, iterations
    return True, best[0], best[1], best[2], iterations


def _extended_closed_tol(n: int, cmax: float) -> float:
    """The closure allowance of the double-double walk: its rounding (2^−104 ≈ 5e−32 per operation)
    times ``√n max_k |P_k|²``, as :func:`core.closure.closed_tol` is float64's."""
    return 1e-30 * (1.0 + math.sqrt(n) * cmax)


#: :func:`descend_extended` stops at a strict minimum whose stationarity has not halved in this many
#: steps: far out it levels off at its rounding (2.7e−9 on heart → circle at radius 5, t = 0.7,
#: ``max |P|² = 6.5e16``, from step 60 on), above the 1e−9 at which the descent stops otherwise
_FLOOR_STEPS = 20
#: beyond this ``max_k |P_k|²`` the descent's Hessian comes from the problem started at the middle
#: vertex (:func:`_lagrangian_hessian`)
MIDDLE_HESSIAN_CMAX = 1e15
#: Newton steps onto the strongest closure condition inside each trial of :func:`_extended_pull_back`
PULL_BACK_INNER = 4


def _solve_upper(r: NDArray[np.float64], b: NDArray[np.float64], transposed: bool = False) -> NDArray[np.float64]:
    """``r⁻¹ b`` (or ``r⁻ᵀ b``) for an upper triangular 3 × 3 ``r``, by substitution: each entry of
    ``r`` (here accurate to its rounding, with a diagonal such as 1.9, 7e−15, 6e−16) is used as it
    is, where a factorisation with pivoting would mix the rows."""
    x = np.zeros(3)
    if transposed:
        for i in range(3):
            x[i] = (b[i] - r[:i, i] @ x[:i]) / r[i, i]
    else:
        for i in (2, 1, 0):
            x[i] = (b[i] - r[i, i + 1:] @ x[i + 1:]) / r[i, i]
    return x


def _onto_strongest(walk: extended.Walk, hi, lo, c, rw2):
    """``ε = hi + lo`` moved by :data:`PULL_BACK_INNER` least-norm Newton steps (metric W) onto the
    hypersurface ``c · F(ε) = 0`` of one combination ``c`` of the closure conditions (the strongest,
    in :func:`_extended_pull_back`). Returns ``(hi, lo, evaluation)``."""
    ev = walk.evaluate(hi, lo)
    for _ in range(PULL_BACK_INNER):
        f, g = float(c @ ev.residual), c @ ev.jacobian
        gg = float(g @ (rw2 * g))
        if not (math.isfinite(f) and math.isfinite(gg) and gg > 0.0):
            break
        hi, lo = extended.add_into(hi, lo, -(rw2 * g) * (f / gg))
        ev = walk.evaluate(hi, lo)
    return hi, lo, ev


def _extended_pull_back(walk: extended.Walk, w, hi, lo, steps: int = closure.PULL_BACK_STEPS * 2):
    """:func:`core.closure.pull_back` on the double-double walk: Gauss–Newton steps of least norm
    (metric W), each halved until the residual falls, added to ``ε = hi + lo`` in double-double.
    Returns ``(closed, hi, lo, ev)`` with ``ev`` the :class:`core.extended.Evaluation` at the end.

    Far out the three closure gradients are nearly parallel (scaled singular values 1.9, 7e−15,
    6e−16 on heart → circle at radius 5, ``max |P|² = 6.5e16``), which takes two things:

    - the least-norm step comes from J's row space orthogonalised in double-double
      (:func:`core.extended.row_space`): float64's J has no digit left in the two weak directions;
    - a step that removes the weak residuals is some 1e−5 long, and over that length the strong
      condition, whose gradient is 1e15 times larger, is far from linear: the full step left a
      residual of 4 where the tangent step had left 7e6, and every Gauss–Newton step after it was
      halved to nothing (60 of them, from tangent steps of 1e−6 to 1e−2). So each trial is
      first brought back onto the hypersurface of the strongest combination of the conditions
      (:func:`_onto_strongest`), along which the weak residuals are then nearly linear: the same
      pull-backs close in 8–12 steps.
    """
    rw = 1.0 / np.sqrt(w)
    rw2 = rw * rw
    ev = walk.evaluate(hi, lo)
    r = float(np.max(np.abs(ev.residual)))
    for _ in range(steps):
        if r <= _extended_closed_tol(hi.size, ev.cmax):
            return True, hi, lo, ev
        if not (math.isfinite(r) and np.all(np.isfinite(ev.jacobian))):
            break
        q, rr, sc = extended.row_space(ev, rw)
        if not np.all(np.isfinite(rr)) or np.any(np.diag(rr) == 0.0):
            break
        step = -rw * (q @ _solve_upper(rr, ev.residual * sc, transposed=True))
        strongest = sc * np.linalg.svd(rr.T)[0][:, 0]  # diag(sc) J diag(rw) = rᵀ qᵀ, q orthonormal
        a = 1.0
        while a > 1e-6:
            h2, l2, ev2 = _onto_strongest(walk, *extended.add_into(hi, lo, a * step), strongest, rw2)
            r2 = float(np.max(np.abs(ev2.residual)))
            if math.isfinite(r2) and r2 < (1.0 - 1e-4 * a) * r:
                break
            a *= 0.5
        if a <= 1e-6:
            break
        hi, lo, ev, r = h2, l2, ev2, r2
    return r <= _extended_closed_tol(hi.size, ev.cmax), hi, lo, ev


def _extended_multipliers(ev: extended.Evaluation, w, hi, lo):
    """The multipliers λ of the closed polygon ``ε = hi + lo`` by least squares, to double-double.

    Returns ``(lam, lam_lo, r, z)``: ``λ = lam + lam_lo``, ``r = W ε + Jᵀ λ`` the gradient of the
    Lagrangian (:func:`core.extended.lagrangian_gradient`) and ``z`` (n, n − 3) an orthonormal basis
    of the tangent space of the closure conditions. Both come from J's row space orthogonalised in
    double-double (:func:`core.extended.row_space`), λ refined twice against ``r`` computed in
    double-double:

    - where the walk goes far out, ``Jᵀ λ`` cancels ``W ε`` from terms up to 1e13 times larger,
      and λ or J rounded to float64 misread ``|r|`` by about 1e−16 of those terms. At the strict
      minimum of circle → star at radius 5 (Alg. 1, t = 0.15; ``max |P|² = 2.8e14``) float64's
      least squares reads a stationarity of 0.28 where it is 2.6e−10 (1.6e−10 at 60 digits);
    - further out, float64's J has no digit left in two of its three row directions, so a tangent
      basis from it is wrong by O(1) there and the descent's model with it: at the minimum of
      heart → circle at radius 5 (t = 0.7, ``max |P|² = 6.5e16``) its λ read a stationarity of
      9e−4 (2e−8 at 60 digits), and its steps went up where the model said down."""
    lam, lam_lo, q = _multipliers(ev, w, hi, lo)
    z = np.linalg.qr(q, mode="complete")[0][:, 3:]
    return lam, lam_lo, extended.lagrangian_gradient(ev, lam, lam_lo, w, hi, lo), z


def _multipliers(ev: extended.Evaluation, w, hi, lo):
    """``(lam, lam_lo, q)``: the multipliers of :func:`_extended_multipliers` and the orthonormal
    basis ``q`` (n, 3) of J's row space they come from (without the tangent basis and the
    Lagrangian's gradient, which :func:`_lagrangian_hessian` does not need)."""
    q, rr, sc = extended.row_space(ev)
    lam, lam_lo = sc * _solve_upper(rr, -(q.T @ (w * (hi + lo)))), np.zeros(3)
    for _ in range(2):
        r = extended.lagrangian_gradient(ev, lam, lam_lo, w, hi, lo)
        lam, lam_lo = extended.add_into(lam, lam_lo, sc * _solve_upper(rr, -(q.T @ r)))
    return lam, lam_lo, q


def _lagrangian_hessian(walk: extended.Walk, shifted: dict, d, delta, w, hi, lo, lam, lam_lo) -> NDArray[np.float64]:
    """The Hessian of the Lagrangian at ``ε = hi + lo`` (the last walk of ``walk``) with multipliers
    ``λ = lam + lam_lo``; beyond ``max_k |P_k|² =`` :data:`MIDDLE_HESSIAN_CMAX`, from the cyclic shift
    of the problem that starts at the polygon's middle vertex m (:meth:`core.extended.Walk.middle`),
    with that problem's own least-squares multipliers, and carried back to vertex 0's order.

    The second derivatives ``Y_j Y_k S`` cancel terms of order ``|P|⁴`` to their size, which
    double-double (1e−32) resolves only up to ``max |P|² ~ 1e15``: at 1.1e18 (circle → star at
    radius 5, Alg. 1, t = 0.45) its reduced Hessian's smallest eigenvalue read −240 against a
    largest of 1958, where the 60-digit check reads a ratio of +4.1e−4. The shifted problem has
    the same closed polygons near ε and a walk that goes half as far (its farthest vertex at
    ``cosh d`` = 1.6e9 from the middle, against ``max |P|²`` = 1.1e18 from vertex 0),
    and at a closed polygon the Lagrangian's Hessian on the tangent space, with least-squares
    multipliers, is that of the objective on the closed polygons whichever form the conditions
    take; from the middle it reads +0.80 and 1958 (ratio 4.08e−4). ``shifted`` keeps the last
    shifted walk (``{m: walk}``) between calls."""
    if walk.cmax <= MIDDLE_HESSIAN_CMAX:
        return walk.hessian(w, lam, lam_lo)
    m = walk.middle()[0]
    if m == 0:
        return walk.hessian(w, lam, lam_lo)
    if m not in shifted:
        shifted.clear()
        shifted[m] = extended.Walk(np.roll(d, -m), np.roll(delta, -m))
    walk_m = shifted[m]
    h, lo_m, w_m = np.roll(hi, -m), np.roll(lo, -m), np.roll(w, -m)
    ev = walk_m.evaluate(h, lo_m)
    lam_m, lam_m_lo, _ = _multipliers(ev, w_m, h, lo_m)  # (no tangent basis: a complete QR, 1 ms at n = 256)
    return np.roll(walk_m.hessian(w_m, lam_m, lam_m_lo), m, axis=(0, 1))


def descend_extended(d, delta, w, eps, steps: int = EXTENDED_STEPS):
    """A strict local minimum reached from the closed polygon ``δ + ε`` by a trust-region descent
    on the closed polygons, walked in double-double precision (:mod:`core.extended`).

    For the closed polygons of the last resorts on curves of large hyperbolic size that are no
    strict minimum (multiple shooting's, which are no KKT points, and saddles the descent of
    :func:`descend` cannot leave): their minima lie where the float64 walk has lost most of its
    digits (``max_k |P_k|² ~ 1e12``, docs/solver.md §8). Each step minimises the quadratic model
    of the objective on the tangent space of the closure conditions (the reduced Hessian of the
    Lagrangian; tangent basis, multipliers and reduced gradient from J's row space orthogonalised
    in double-double, :func:`_extended_multipliers`; the Hessian from the middle vertex far out,
    :func:`_lagrangian_hessian`) within a trust region in ε (Moré–Sorensen by the eigenvalues of
    the reduced Hessian), is pulled back onto the closed polygons in double-double
    (:func:`_extended_pull_back`), and is kept where the objective fell, ``S`` kept its sign and the
    polygon its turning number; the region doubles after a good step and shrinks by 4 after a
    refused one. Only the walk and what is read off it (residual, J and its row space, the
    Lagrangian's gradient and Hessian) are in double-double; the other factorisations are float64.

    Returns ``(ok, hi, lo, λ, residual, steps)``: ``ok`` where the end is a strict local minimum by
    the second-order check of :func:`is_strict_minimum` evaluated on the double-double walk, with a
    margin (stationarity at most :data:`EXTENDED_MARGIN` × :data:`STATIONARY_TOL`, reduced Hessian
    positive definite beyond :data:`SADDLE_TOL`); ``ε = hi + lo`` (float64 pair), λ the multipliers by least squares,
    the residual ``max |F|`` of the double-double walk.

    The BLAS runs on one thread inside (threadpoolctl): the descent's ~1000 small factorizations
    ran 40 times slower (245 s instead of 6 s at n = 256) with OpenBLAS's threads spinning beside
    one other busy process on two cores.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _descend_extended(d, delta, w, eps, steps)


def _descend_extended(d, delta, w, eps, steps: int = EXTENDED_STEPS):
    """The descent of :func:`descend_extended`."""
    n = d.size
    hi = np.array(eps, dtype=np.float64)
    lo = np.zeros(n)
    if n < 4 or n > closure._DENSE_MAX_N:
        return False, hi, lo, np.zeros(3), math.inf, 0
    walk = extended.Walk(d, delta)
    closed, hi, lo, ev = _extended_pull_back(walk, w, hi, lo)
    if not closed:
        return False, hi, lo, np.zeros(3), math.inf, 0
    sign = math.copysign(1.0, ev.s1.real)
    turning = walk.turning(hi, lo)
    radius = 0.05
    stationarity, positive, lam = math.inf, False, np.zeros(3)
    best, since = math.inf, 0
    shifted: dict = {}
    for step in range(steps):
        lam, lam_lo, r, z = _extended_multipliers(ev, w, hi, lo)
        top = float(np.max(np.abs(w * (hi + lo))))
        stationarity = float(np.max(np.abs(r))) / top if top > 0.0 else 0.0
        walk.walk(hi, lo)  # the last walk may have been a refused trial's
        hr = z.T @ _lagrangian_hessian(walk, shifted, d, delta, w, hi, lo, lam, lam_lo) @ z
        sig, vec = np.linalg.eigh(0.5 * (hr + hr.T))
        positive = bool(sig[0] > SADDLE_TOL * max(abs(sig[-1]), 1e-300))
        if (stationarity <= 1e-9 and positive) or radius < 1e-18:
            break
        if stationarity < 0.5 * best:
            best, since = stationarity, 0
        else:
            since += 1
        if since >= _FLOOR_STEPS and positive and stationarity <= EXTENDED_MARGIN * STATIONARY_TOL:
            break  # a strict minimum, at the rounding floor of its stationarity
        # the reduced gradient from the Lagrangian's (zᵀ W ε = zᵀ r in exact arithmetic, but only
        # r carries it beyond float64's J)
        gz = z.T @ r
        q = vec.T @ gz

        def model_step(mu: float) -> NDArray[np.float64]:
            return -(vec @ (q / (sig + mu)))

        mu = max(0.0, -sig[0] * (1.0 + 1e-4)) + 1e-300
        p = model_step(mu)
        if np.linalg.norm(p) > radius:
            low, high = mu, mu + 1.0
            while np.linalg.norm(model_step(high)) > radius:
                high = 2.0 * high + 1.0
            for _ in range(60):
                mid = 0.5 * (low + high)
                low, high = (mid, high) if np.linalg.norm(model_step(mid)) > radius else (low, mid)
            p = model_step(high)
        predicted = float(gz @ p + 0.5 * p @ hr @ p)
        ok, h2, l2, ev2 = _extended_pull_back(walk, w, *extended.add_into(hi, lo, z @ p))
        change = 0.5 * float(np.sum(w * ((h2 - hi) + (l2 - lo)) * ((h2 + hi) + (l2 + lo)))) if ok else math.inf
        # a refused step's pull-back may land on closed polygons of another component (S = +I, or a
        # curve winding 3 times where it wound once: 8 of 11 descents on circle -> star at radius 5)
        if ok and change < 0.0 and math.copysign(1.0, ev2.s1.real) == sign and walk.turning(h2, l2) == turning:
            rho = change / predicted if predicted < 0.0 else 0.0
            if rho > 0.75 and np.linalg.norm(p) > 0.9 * radius:
                radius *= 2.0
            elif rho < 0.25:
                radius *= 0.5
            hi, lo, ev = h2, l2, ev2
        else:
            radius *= 0.25
    ok = stationarity <= EXTENDED_MARGIN * STATIONARY_TOL and positive
    return ok, hi, lo, lam, float(np.max(np.abs(ev.residual))), step + 1

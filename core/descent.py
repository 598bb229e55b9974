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
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from core import closure, polygon

__all__ = ["descend", "is_strict_minimum", "reduced_hessian", "DESCENT_STEP", "DESCENT_STEPS", "SADDLE_TOL",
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

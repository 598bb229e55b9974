"""The reference closing solver (``solver="slsqp"``): eqs. 21–22 handed to scipy's SLSQP.

Same objective ``Σ 4 ε_k² / (d_{k−1} + d_k)²`` (analytic gradient) and the same three closure
equations ``Re s2 = Im s2 = Im s1 = 0`` as the fast solver, but the closure matrix is formed
here with plain 2×2 matrix products from :mod:`core.disc` and its Jacobian is left to SLSQP's
finite differences — no derivative code is shared with :mod:`core.closure`, so the tests can
compare the two. Slow (seconds at n = 100, minutes at n = 350), like the paper's fmincon.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from core import disc
from core.closure import ANGLE, ClosureResult, end_turnings, other_curve

__all__ = ["solve"]


def _interpolate(d0, d1, x0, x1, method: int, t: float):
    d = (1.0 - t) * np.asarray(d0) + t * np.asarray(d1)
    dsum = np.roll(d, 1) + d
    x = (1.0 - t) * np.asarray(x0) + t * np.asarray(x1)
    delta = x if method == ANGLE else 0.5 * x * dsum
    return d, delta, 4.0 / dsum**2


def _closure(d: NDArray[np.float64], theta: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``S = R(θ_0) L(d_0) … R(θ_{n−1}) L(d_{n−1})`` by sequential 2×2 products."""
    m = disc.compose(disc.rotation_matrix(theta), disc.translation_matrix(d))
    s = np.eye(2, dtype=np.complex128)
    for mk in m:
        s = s @ mk
    return s


def solve(d0, d1, x0, x1, method: int, t: float, maxiter: int = 500, tol: float = 1e-10) -> ClosureResult:
    """Close the blend at ``t`` with ``scipy.optimize.minimize(method="SLSQP")``.

    Parameters are those of :func:`core.closure.solve`. ``converged`` is true when SLSQP stops
    with the closure equations satisfied to ``tol``.
    """
    d, delta, w = _interpolate(d0, d1, x0, x1, method, float(t))

    def objective(e):
        return float(np.sum(w * e * e)), 2.0 * w * e

    def constraints(e):
        s = _closure(d, delta + e)
        return np.array([s[0, 1].real, s[0, 1].imag, s[0, 0].imag])

    res = minimize(
        objective,
        np.zeros(d.size),
        jac=True,
        method="SLSQP",
        constraints=[{"type": "eq", "fun": constraints}],
        options={"ftol": 1e-13, "maxiter": maxiter},
    )
    eps = np.asarray(res.x, dtype=np.float64)
    resid = float(np.max(np.abs(constraints(eps))))
    # At the optimum SLSQP often stops with "positive directional derivative in line search" (8)
    # or "rank-deficient equality constraint subproblem" (7, its finite-difference Jacobian being
    # noise there); those count when the closure holds. The iteration limit (9) does not.
    converged = bool(np.all(np.isfinite(eps)) and resid <= tol and res.status in (0, 7, 8))
    # a closed polygon winding another number of times than either end is another curve
    wrong = other_curve(end_turnings(d0, d1, x0, x1, method), d, delta + eps) if converged else None
    if wrong is not None:
        converged = False
    return ClosureResult(eps, np.full(3, np.nan), d, delta, converged, int(res.nit), resid, turning=wrong)

"""Around a fold: from where a branch of minima ends, along the saddles beyond it, to the next branch of minima.

A branch of the closing problem (:class:`core.closure.Path`) ends at a fold: a turning point in
τ, where the family of KKT points ``(ε(τ), λ(τ))`` turns back and goes on as saddles (the reduced
Hessian has one negative eigenvalue). Continuation in τ cannot pass it, but the family itself goes
on, and on jagged inputs blended by curvature (Algorithm 2) it often turns forward again at a
second fold, where it becomes a strict minimum once more: an S in the (τ, ε) plane. That second
branch of minima can cover the gap between the two ends' folds where an SQP from ε = 0 finds
nothing (docs/solver.md §7).

:func:`around` follows the family past the fold by **pseudo-arclength continuation**: the unknowns
are ``x = (ε, λ, τ)``, each step predicts along the unit tangent ``a`` of the family and corrects
by Newton on ``G(ε, λ; τ) = 0`` (the KKT conditions) together with ``aᵀ (x − x_pred) = 0``, whose
Jacobian stays regular at a turning point. Each Newton step is solved by bordering with two
solves of the KKT matrix K (which is singular only at the fold itself):
``y₁ = −K⁻¹ G`` and ``y₂ = −K⁻¹ ∂G/∂τ``, then ``Δτ`` from the arclength row and
``Δ(ε, λ) = y₁ + Δτ y₂`` (:func:`_arc_parts` gives both). The tangent at a point is ``(y₂, 1)``
normalised, oriented along the previous one. The metric measures ε in radians, λ relative to its
size at the start and τ as it is.

The march stops at the first point past a second turning point whose KKT matrix has the inertia
of a strict minimum (the sign test of :func:`core.closure._kkt_solve`); the solver then confirms it
with its own corrector and follows it by ordinary continuation in τ. The saddles on the way are
never returned: only the branch of minima found beyond them serves a t.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from core.closure import (
    _COMPLEX_ROWS,
    _EVALUATED_ROWS,
    _TANGENT_ROWS,
    _evaluated,
    _kkt_solve,
    _residuals,
    _tangent_at,
)
from core.compiling import Notice

__all__ = ["around", "NOTICE"]

#: The first march around a fold in a fresh install compiles :func:`_arc_parts` (about 8 s of CPU
#: on the 2-core build machine, after the solver's): said once on stderr.
NOTICE = Notice("the fold continuation", "5-15 s", lambda: _arc_parts)

#: at most this many arclength steps around one fold
STEPS = 300

#: a Newton correction of an arclength step may move any ε_k at most this far (radians): the
#: corrector must stay on the family it started on
MOVE = 0.1

#: largest and smallest arclength step (in the metric of the module docstring)
DS_MAX = 0.5
DS_MIN = 1e-9

#: closure residual and stationarity (radians) to which the points of the march are solved
TOL = 1e-9


@njit(cache=True, fastmath={"contract"})
def _arc_parts(d0, d1, x0, x1, method, tau, eps, lam, y1e, y1l, y2e, y2l):
    """At ``(ε, λ)`` of τ: the Newton step ``y₁ = −K⁻¹ (G, F)`` at fixed τ and ``y₂ = −K⁻¹ ∂(G, F)/∂τ``.

    Writes ``y1e, y1l, y2e, y2l``; returns ``(ok, closure residual, stationarity, curv)`` with the
    residuals of :func:`core.closure._residuals` and ``curv`` the inertia sign of
    :func:`core.closure._kkt_solve` (positive at a strict local minimum).
    """
    n = d0.size
    base = _EVALUATED_ROWS + _TANGENT_ROWS
    work = np.empty((base + 8) * n)
    cwork = np.empty(_COMPLEX_ROWS * n + 2, dtype=np.complex128)
    d, w, J, U, F, _, _, s1, s2 = _evaluated(d0, d1, x0, x1, method, tau, eps, work, cwork)
    sigma = min(1.0, np.sum(d))
    rf, rg = _residuals(F, J, w, eps, lam, sigma)
    G = work[base * n:(base + 1) * n]
    for k in range(n):
        G[k] = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
    R = work[(base + 1) * n:(base + 5) * n].reshape((n, 4))
    eta = work[(base + 5) * n:(base + 8) * n].reshape((n, 3))
    ok, curv = _kkt_solve(U, w, J, s1, s2, lam, G, F, R, eta, y1e, y1l)
    if not ok:
        return False, rf, rg, 0.0
    ok = _tangent_at(d0, d1, x0, x1, method, tau, eps, lam, w, J, U, F, s1, s2, y2e, y2l,
                     work[_EVALUATED_ROWS * n:base * n], cwork)
    return ok and np.isfinite(rf) and np.isfinite(rg), rf, rg, curv


def _unit(ve: NDArray[np.float64], vl: NDArray[np.float64], vt: float, scale: float) -> NDArray[np.float64]:
    """``(ve, vl, vt)`` as one vector of unit length in the metric (λ divided by ``scale``)."""
    v = np.concatenate([ve, vl, [vt]])
    norm = math.sqrt(float(ve @ ve) + float(vl @ vl) / scale**2 + vt * vt)
    return v / norm


def around(args: tuple, start: tuple[float, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                     NDArray[np.float64]], sign: float, steps: int = STEPS
           ) -> tuple[tuple[float, NDArray[np.float64], NDArray[np.float64]] | None, int]:
    """From the last node of a branch that ends at a fold, around it to the next strict minimum.

    Parameters
    ----------
    args : tuple
        The pair's ``(d0, d1, x0, x1, method)`` (:attr:`core.closure.Path.args`).
    start : (τ, ε, λ, ε', λ')
        The branch's last node and its tangent ``dε/dτ, dλ/dτ``.
    sign : float
        +1 if the branch was marching toward larger τ, −1 toward smaller.
    steps : int
        Most arclength steps.

    Returns
    -------
    point : (τ, ε, λ) or None
        The first point of the family past its next turning point with a strict minimum's inertia
        (to be confirmed and followed by the caller), or None where the family leaves ``[0, 1]``,
        the march stalls, or ``steps`` run out.
    work : int
        KKT solves spent (two per Newton step).
    """
    NOTICE()
    tau, e, l, ve, vl = start
    n = e.size
    scale = max(1.0, float(np.max(np.abs(l))))
    metric = np.concatenate([np.ones(n), np.full(3, 1.0 / scale**2), [1.0]])
    a = _unit(ve * sign, vl * sign, sign, scale)  # forward, past the branch's end
    x = np.concatenate([e, l, [tau]])
    y1e, y1l, y2e, y2l = np.empty(n), np.empty(3), np.empty(n), np.empty(3)
    ds = 1e-3  # (grown by half after every easy step)
    turns = 0  # turning points passed (changes of the sign of dτ/ds against ``sign``)
    forward = True
    work = 0
    for _ in range(steps):
        pred = x + ds * a
        y = pred.copy()
        ok = False
        moved = 0.0
        for _it in range(8):
            good, rf, rg, curv = _arc_parts(*args, float(y[-1]), y[:n], y[n:n + 3], y1e, y1l, y2e, y2l)
            work += 2
            if not good:
                break
            if rf <= TOL and rg <= TOL:
                ok = True
                break
            # bordering: Δ(ε, λ) = y₁ + Δτ y₂, Δτ from aᵀ M (x − pred + Δx) = 0
            da = metric * a
            resid = float(da @ (y - pred))
            num = resid + float(da[:n] @ y1e) + float(da[n:n + 3] @ y1l)
            den = float(da[:n] @ y2e) + float(da[n:n + 3] @ y2l) + da[-1]
            if den == 0.0 or not math.isfinite(den):
                break
            dt = -num / den
            step_e = y1e + dt * y2e
            moved += float(np.max(np.abs(step_e)))
            if not math.isfinite(moved) or moved > MOVE:
                break
            y[:n] += step_e
            y[n:n + 3] += y1l + dt * y2l
            y[-1] += dt
        if not ok or not 0.0 <= y[-1] <= 1.0:
            if ok:  # the family leaves the blend's interval: nothing beyond serves a t
                return None, work
            ds *= 0.5
            if ds < DS_MIN:
                return None, work
            continue
        # the tangent at y: (y₂, 1), oriented along the last one
        a_new = _unit(y2e, y2l, 1.0, scale)
        if float((metric * a) @ a_new) < 0.0:
            a_new = -a_new
        x, a = y, a_new
        now_forward = a[-1] * sign > 0.0
        if now_forward != forward:
            turns += 1
            forward = now_forward
        if turns >= 2 and forward and curv > 0.0:
            return (float(x[-1]), x[:n].copy(), x[n:n + 3].copy()), work
        if _it <= 3:
            ds = min(ds * 1.5, DS_MAX)
    return None, work

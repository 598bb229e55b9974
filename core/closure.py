"""The fast closing solver (``solver="sqp"``): eqs. 21–22 solved by Newton's method on the KKT system.

Problem at blend time ``t``: with lengths ``d`` and exterior angles ``δ`` interpolated
(Alg. 1: angles, Alg. 2: curvatures turned back into angles, eq. 6), find ``ε`` that minimizes
``Σ_k w_k ε_k²``, ``w_k = 4 / (d_{k−1} + d_k)²``, subject to ``F(ε) = (Re s2, Im s2, Im s1) = 0``,
where ``S = M_0 … M_{n−1}``, ``M_k = R(δ_k + ε_k) L(d_k)`` (MATH.md: the three non-degenerate
closure equations).

Derivatives, all O(n) from one prefix scan ``P_k = M_0 … M_{k−1}``:

- ``∂S/∂ε_k = Y_k S`` with ``Y_k = P_k X P_k⁻¹``, ``X = diag(i/2, −i/2)``. Written as a pair,
  ``Y_k = (i c_k / 2, −i a_k b_k)`` for ``P_k = (a_k, b_k)``, ``c_k = |a_k|² + |b_k|²``.
- ``∂²S/∂ε_j∂ε_k = Y_j Y_k S`` for ``j ≤ k`` (smaller index on the left; ``Y_k² = −I/4``).
  With ``Y_k = Σ_α u_kα E_α`` in a basis of su(1,1), the Lagrangian Hessian is
  ``H = W + T``, ``T_jk = u_jᵀ C u_k`` (``j ≤ k``), ``u_kᵀ C u_j`` (``j > k``),
  ``C_αβ = Σ_i λ_i F_i(E_α E_β S)``: semiseparable, so ``H x = r`` is one forward recursion
  in a 3-vector of running sums plus a 3×3 solve.

Newton's method on the KKT system with this exact Hessian converges quadratically. H itself
can be indefinite (only its restriction to ``J Δε = 0`` need be positive), which makes
``H⁻¹`` and the 3×3 multiplier system ill-conditioned; adding ``ρ JᵀJ`` (and ``−ρ JᵀF`` on the
right) gives the same step from a positive definite matrix, and since ``J[:, k] = G u_k`` that
only changes C.

Globalization is a homotopy in ``t`` (path following): ``ε = 0`` solves ``t = 0`` and ``t = 1``
exactly, and the solution is followed from the nearer end to ``t`` with adaptive steps, a
secant predictor and a Newton corrector that must contract (each correction at most
``_CONTRACT`` of the previous, none above ``_JUMP`` radians), so that it cannot wander to
another KKT point. That fixes *the* solution of a blend (the branch from the nearer end), and a
warm start from any solved point of the same branch reaches the same one. Measured on
core.examples' star → heart pair: SQP straight from ε = 0 at t = 0.5 (Alg. 1, n = 353) ends in a
KKT point with objective 1.8e4, the followed branch at 8.06 (and the branches from t = 0 and from
t = 1 agree there to 1e−16); SLSQP from ε = 0 at n = 40, t = 0.8 stops at 49.1
where the branch gives 0.374. Everything runs inside numba-compiled code, one call per blend.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from core.polygon import prefix_into, prefix_products

__all__ = ["ClosureResult", "solve", "ANGLE", "CURVATURE"]

ANGLE = 0
CURVATURE = 1

# status codes returned by the compiled kernels
_OK = 0
_FAILED = 1


@njit(cache=True)
def _problem(d0, d1, x0, x1, method, tau, d, delta, w):
    """Fill lengths ``d``, angles ``δ`` and weights ``w`` of the problem at homotopy time ``tau``."""
    n = d0.size
    for k in range(n):
        d[k] = (1.0 - tau) * d0[k] + tau * d1[k]
    for k in range(n):
        dsum = d[k - 1] + d[k]  # d[-1] is the closing edge
        x = (1.0 - tau) * x0[k] + tau * x1[k]
        if method == 0:
            delta[k] = x
        else:
            delta[k] = 0.5 * x * dsum
        w[k] = 4.0 / (dsum * dsum)


@njit(cache=True)
def _evaluate(ch, sh, delta, eps, theta, pa, pb, J, U, F):
    """Closure residual ``F``, its Jacobian ``J`` (3, n) and the su(1,1) coordinates ``U`` (n, 3) of ``Y_k``.

    ``ch, sh = cosh(d/2), sinh(d/2)``; ``theta, pa, pb`` are work arrays. Returns
    ``(s1, s2, cmax)``: the entries of S and ``max_k |P_k|²`` (the scale of rounding in S).
    """
    n = delta.size
    for k in range(n):
        theta[k] = delta[k] + eps[k]
    prefix_into(theta, ch, sh, pa, pb)
    s1 = pa[n]
    s2 = pb[n]
    F[0] = s2.real
    F[1] = s2.imag
    F[2] = s1.imag
    cs1 = np.conj(s1)
    cs2 = np.conj(s2)
    cmax = 1.0
    for k in range(n):
        a = pa[k]
        b = pb[k]
        c = a.real * a.real + a.imag * a.imag + b.real * b.real + b.imag * b.imag
        if c > cmax:
            cmax = c
        y1 = 0.5j * c
        y2 = -1j * a * b
        ds1 = y1 * s1 + y2 * cs2
        ds2 = y1 * s2 + y2 * cs1
        J[0, k] = ds2.real
        J[1, k] = ds2.imag
        J[2, k] = ds1.imag
        U[k, 0] = 0.5 * c
        U[k, 1] = y2.real
        U[k, 2] = y2.imag
    return s1, s2, cmax


@njit(cache=True)
def _mul(a1, b1, a2, b2):
    return a1 * a2 + b1 * np.conj(b2), a1 * b2 + b1 * np.conj(a2)


@njit(cache=True)
def _curvature_matrix(s1, s2, lam):
    """``C_αβ = Σ_i λ_i F_i(E_α E_β S)`` for the su(1,1) basis ``E = (i, 0), (0, 1), (0, i)`` (pairs)."""
    ea = np.array([1j, 0.0 + 0j, 0.0 + 0j])
    eb = np.array([0.0 + 0j, 1.0 + 0j, 1j])
    C = np.empty((3, 3))
    for al in range(3):
        for be in range(3):
            pa, pb = _mul(ea[al], eb[al], ea[be], eb[be])
            qa, qb = _mul(pa, pb, s1, s2)
            C[al, be] = lam[0] * qb.real + lam[1] * qb.imag + lam[2] * qa.imag
    return C


@njit(cache=True)
def _closure_gram(s1, s2):
    """``GᵀG`` for the 3×3 map ``G`` with ``J[:, k] = G u_k`` (``G[:, α] = F(E_α S)``)."""
    ea = np.array([1j, 0.0 + 0j, 0.0 + 0j])
    eb = np.array([0.0 + 0j, 1.0 + 0j, 1j])
    G = np.empty((3, 3))
    for al in range(3):
        qa, qb = _mul(ea[al], eb[al], s1, s2)
        G[0, al] = qb.real
        G[1, al] = qb.imag
        G[2, al] = qa.imag
    return G.T @ G


@njit(cache=True)
def _solve_small(A, B):
    """Solve ``A X = B`` for a 3×3 ``A`` by Gaussian elimination with partial pivoting.

    Returns ``(X, ok)``; ``ok`` is False for a (numerically) singular ``A``.
    """
    A = A.copy()
    X = B.copy()
    m = X.shape[1]
    scale = np.max(np.abs(A))
    if not scale > 0.0 or not np.isfinite(scale):
        return X, False
    for col in range(3):
        p = col
        for r in range(col + 1, 3):
            if abs(A[r, col]) > abs(A[p, col]):
                p = r
        if abs(A[p, col]) <= 1e-300 + 1e-15 * scale * 1e-2:
            return X, False
        if p != col:
            for c in range(3):
                A[col, c], A[p, c] = A[p, c], A[col, c]
            for c in range(m):
                X[col, c], X[p, c] = X[p, c], X[col, c]
        for r in range(col + 1, 3):
            f = A[r, col] / A[col, col]
            for c in range(col, 3):
                A[r, c] -= f * A[col, c]
            for c in range(m):
                X[r, c] -= f * X[col, c]
    for col in range(2, -1, -1):
        for c in range(m):
            s = X[col, c]
            for r in range(col + 1, 3):
                s -= A[col, r] * X[r, c]
            X[col, c] = s / A[col, col]
    return X, True


@njit(cache=True)
def _hessian_solve(U, w, C, R):
    """Solve ``(W + T) X = R`` (R of shape (n, 4)) for the semiseparable Lagrangian Hessian in O(n).

    Row j reads ``w_j x_j + u_jᵀ C Σ − 2 u_jᵀ C_a A_j = r_j`` with ``A_j = Σ_{k<j} u_k x_k``,
    ``Σ = A_n`` and ``C_a`` the antisymmetric part of C; carrying ``A_j`` as an affine function of
    the unknown ``Σ`` (``A_j = a_j + B_j Σ``) turns that into one forward recursion and a final
    3×3 system ``(I − B_n) Σ = a_n``. Returns ``(X, ok)``.
    """
    n = R.shape[0]
    Ca2 = C - C.T  # 2 C_a
    a = np.zeros((3, 4))
    B = np.zeros((3, 3))
    xi = np.empty((n, 4))
    eta = np.empty((n, 3))
    v = np.empty(3)
    q = np.empty(3)
    for j in range(n):
        u0 = U[j, 0]
        u1 = U[j, 1]
        u2 = U[j, 2]
        iw = 1.0 / w[j]
        for al in range(3):
            v[al] = C[0, al] * u0 + C[1, al] * u1 + C[2, al] * u2  # (Cᵀ u)_α
            q[al] = Ca2[0, al] * u0 + Ca2[1, al] * u1 + Ca2[2, al] * u2  # (2 C_aᵀ u)_α
        for c in range(4):
            xi[j, c] = (R[j, c] + q[0] * a[0, c] + q[1] * a[1, c] + q[2] * a[2, c]) * iw
        for be in range(3):
            eta[j, be] = (B[0, be] * q[0] + B[1, be] * q[1] + B[2, be] * q[2] - v[be]) * iw
        for c in range(4):
            x = xi[j, c]
            a[0, c] += u0 * x
            a[1, c] += u1 * x
            a[2, c] += u2 * x
        for be in range(3):
            e = eta[j, be]
            B[0, be] += u0 * e
            B[1, be] += u1 * e
            B[2, be] += u2 * e
    IB = -B
    for al in range(3):
        IB[al, al] += 1.0
    sig, ok = _solve_small(IB, a)
    X = np.empty((n, 4))
    for j in range(n):
        e0 = eta[j, 0]
        e1 = eta[j, 1]
        e2 = eta[j, 2]
        for c in range(4):
            X[j, c] = xi[j, c] + e0 * sig[0, c] + e1 * sig[1, c] + e2 * sig[2, c]
    return X, ok


@njit(cache=True)
def _residuals(F, J, w, eps, lam):
    """``(max |F|, max |g_k / w_k|)`` with ``g = W ε + Jᵀ λ`` the Lagrangian gradient (in radians)."""
    rf = max(abs(F[0]), abs(F[1]), abs(F[2]))
    rg = 0.0
    for k in range(eps.size):
        g = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
        r = abs(g / w[k])
        if r > rg:
            rg = r
    return rf, rg


@njit(cache=True)
def _step(U, w, J, F, s1, s2, eps, lam, R, eps_out, lam_out):
    """One Newton step on the KKT system with the exact Lagrangian Hessian ``W + T``.

    Writes ``eps_out, lam_out`` from ``(eps, lam)``; returns
    ``(ok, max |Δε|)``. At ``λ = 0`` (the first step from an end) ``T = 0`` and this is,
    in exact arithmetic, the least-norm Gauss–Newton step of MATH.md.
    """
    n = eps.size
    C = _curvature_matrix(s1, s2, lam)
    # Augmented Lagrangian: H + ρ JᵀJ in place of H, −ρ JᵀF added to the right-hand side, gives
    # the same step (J Δε = −F) but a positive definite, well-conditioned matrix where H itself
    # is indefinite. JᵀJ has the same structure, J[:, k] = G u_k, so it only changes C.
    rho = 2.0 * np.max(np.abs(C)) + _RHO0
    C = C + rho * _closure_gram(s1, s2)
    for k in range(n):
        jf = J[0, k] * F[0] + J[1, k] * F[1] + J[2, k] * F[2]
        # the Lagrangian gradient, not W ε: the step is then solved for directly, without the
        # cancellation of two O(ε) terms that limits the λ⁺ form's accuracy on large polygons
        g = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
        R[k, 0] = g + rho * jf
        R[k, 1] = J[0, k]
        R[k, 2] = J[1, k]
        R[k, 3] = J[2, k]
    Z, ok = _hessian_solve(U, w, C, R)
    if not ok:
        return False, np.inf
    # H Δε + Jᵀ Δλ = −g − ρ JᵀF,  J Δε = −F  ⇒  (J H⁻¹ Jᵀ) Δλ = F − J H⁻¹ (g + ρ JᵀF)
    K = np.empty((3, 3))
    rhs = np.empty((3, 1))
    for i in range(3):
        s = F[i]
        for k in range(n):
            s -= J[i, k] * Z[k, 0]
        rhs[i, 0] = s
        for jj in range(3):
            s = 0.0
            for k in range(n):
                s += J[i, k] * Z[k, 1 + jj]
            K[i, jj] = s
    lp, ok = _solve_small(K, rhs)
    if not ok:
        return False, np.inf
    step = 0.0
    for k in range(n):
        de = -Z[k, 0] - Z[k, 1] * lp[0, 0] - Z[k, 2] * lp[1, 0] - Z[k, 3] * lp[2, 0]
        eps_out[k] = eps[k] + de
        if abs(de) > step:
            step = abs(de)
    lam_out[0] = lam[0] + lp[0, 0]
    lam_out[1] = lam[1] + lp[1, 0]
    lam_out[2] = lam[2] + lp[2, 0]
    return np.isfinite(step), step


@njit(cache=True)
def _newton(d, delta, w, eps, lam, maxit, loose):
    """Newton's method (exact Lagrangian Hessian) on the KKT system from ``(eps, lam)``, in place.

    A corrector for path following: it must contract (each correction above a micro-radian at
    most ``_CONTRACT`` of the previous) and move at most ``_JUMP`` radians in all, so that it
    converges to the solution the start point lies near rather than wander to another one.
    Returns ``(status, iterations, residual)``. With ``loose`` the tolerance is relaxed
    (intermediate continuation points need not be exact).
    """
    n = d.size
    J = np.empty((3, n))
    U = np.empty((n, 3))
    F = np.empty(3)
    R = np.empty((n, 4))
    e_new = np.empty(n)
    l_new = np.empty(3)
    ch = np.cosh(0.5 * d)
    sh = np.sinh(0.5 * d)
    theta = np.empty(n)
    pa = np.empty(n + 1, dtype=np.complex128)
    pb = np.empty(n + 1, dtype=np.complex128)
    s1, s2, cmax = _evaluate(ch, sh, delta, eps, theta, pa, pb, J, U, F)
    rf, rg = _residuals(F, J, w, eps, lam)
    step = np.inf
    moved = 0.0
    it = 0
    while True:
        # rounding in S grows with |P_k|² along the walk; ask no more than that allows
        tol_f = 1e-14 + 2e-15 * np.sqrt(n) * cmax
        tol_g = max(1e-12 * (1.0 + np.max(np.abs(eps))), tol_f)
        if loose:
            tol_f = max(tol_f, _LOOSE)
            tol_g = max(tol_g, _LOOSE)
        if rf <= tol_f and rg <= tol_g and (loose or step <= 1e-11 or (rf <= 1e-15 and rg <= 1e-15)):
            return _OK, it, rf
        # closed, and the last correction was already tiny: what is left is rounding noise
        at_floor = rf <= tol_f and step <= 1e-9
        if it >= maxit:
            return (_OK if at_floor else _FAILED), it, rf
        ok, new_step = _step(U, w, J, F, s1, s2, eps, lam, R, e_new, l_new)
        it += 1
        moved += new_step
        # contraction is only asked of macroscopic corrections: steps of a micro-radian cannot
        # reach another KKT point, and on large polygons (|P_k|² ~ 1e5) the first two are often
        # of one size, one fixing closure, the next stationarity
        if not ok or moved > _JUMP or (it > 1 and new_step > _CONTRACT * step and new_step > 1e-6):
            return (_OK if at_floor else _FAILED), it - 1, rf
        step = new_step
        eps[:] = e_new
        lam[:] = l_new
        s1, s2, cmax = _evaluate(ch, sh, delta, eps, theta, pa, pb, J, U, F)
        rf, rg = _residuals(F, J, w, eps, lam)
        if not (np.isfinite(rf) and np.isfinite(rg)):
            return _FAILED, it, rf


#: closure residual from which the first continuation step is expected to converge
_REACH = 1.0

#: the largest Newton correction (radians, any ε_k) a path-following corrector may take
_JUMP = 0.5

#: each Newton correction of the corrector must be at most this fraction of the previous one
_CONTRACT = 0.8

#: residual to which intermediate continuation points are solved
_LOOSE = 1e-5

#: floor of the augmentation weight ρ (the rest, 2 max |C|, covers the negative curvature of T)
_RHO0 = 1.0


@njit(cache=True)
def _solve(d0, d1, x0, x1, method, t, eps, lam, tau0, maxit):
    """Close the polygon at time ``t`` by following the solution from ``tau0`` (where ``(eps, lam)``
    solves the problem) to ``t``: adaptive steps in τ, a secant predictor and a contracting Newton
    corrector. From an end (``ε = 0`` solves ``t = 0`` and ``t = 1`` exactly) this defines the
    solution branch; starting from any point of that branch reaches the same solution.
    Returns ``(status, iterations, closure_residual)``; ``eps`` and ``lam`` hold the solution.
    """
    n = d0.size
    d = np.empty(n)
    delta = np.empty(n)
    w = np.empty(n)
    tau = tau0
    e_cur = eps.copy()
    l_cur = lam.copy()
    e_prev = eps.copy()
    l_prev = lam.copy()
    h_prev = 0.0
    # first step: Newton reaches about a closure residual of _REACH, and the residual of the
    # start point grows about linearly with the distance in τ
    _problem(d0, d1, x0, x1, method, t, d, delta, w)
    theta = delta + eps
    pa, pb = prefix_products(theta, d)
    rf = max(abs(pb[n].real), abs(pb[n].imag), abs(pa[n].imag))
    h = (t - tau0) * min(1.0, _REACH / max(rf, 1e-300))
    total = 0
    while True:
        tau_new = tau + h
        last = (h >= 0 and tau_new >= t) or (h < 0 and tau_new <= t)
        if last:
            tau_new = t
            h = t - tau
        r = h / h_prev if h_prev != 0.0 else 0.0
        for k in range(n):
            eps[k] = e_cur[k] + r * (e_cur[k] - e_prev[k])
        for i in range(3):
            lam[i] = l_cur[i] + r * (l_cur[i] - l_prev[i])
        _problem(d0, d1, x0, x1, method, tau_new, d, delta, w)
        status, iters, rf = _newton(d, delta, w, eps, lam, maxit, not last)
        total += iters
        if status == _OK:
            if last:
                return status, total, rf
            e_prev[:] = e_cur
            l_prev[:] = l_cur
            e_cur[:] = eps
            l_cur[:] = lam
            h_prev = h
            tau = tau_new
            if iters <= 3:
                h *= 1.5
            elif iters >= 6:
                h *= 0.7
        else:
            h *= 0.5
            if abs(h) < 1e-6 or total > 300:
                return _FAILED, total, rf


@dataclass(frozen=True)
class ClosureResult:
    """Outcome of one closing solve.

    Attributes
    ----------
    correction : ndarray of float
        ``ε_k``, added to the interpolated exterior angles.
    multipliers : ndarray of float, shape (3,)
        Lagrange multipliers of ``(Re s2, Im s2, Im s1) = 0``.
    lengths, angles : ndarray of float
        The interpolated ``d_k`` and ``δ_k`` (before correction).
    converged : bool
    iterations : int
        Newton iterations, all homotopy steps included.
    residual : float
        ``max |F|`` at the returned correction.
    """

    correction: NDArray[np.float64]
    multipliers: NDArray[np.float64]
    lengths: NDArray[np.float64]
    angles: NDArray[np.float64]
    converged: bool
    iterations: int
    residual: float


def interpolate(d0, d1, x0, x1, method: int, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Interpolated lengths, exterior angles and objective weights at ``t`` (eqs. 6, 14–16)."""
    n = d0.size
    d = np.empty(n)
    delta = np.empty(n)
    w = np.empty(n)
    _problem(d0, d1, x0, x1, method, float(t), d, delta, w)
    return d, delta, w


def solve(
    d0: NDArray[np.float64],
    d1: NDArray[np.float64],
    x0: NDArray[np.float64],
    x1: NDArray[np.float64],
    method: int,
    t: float,
    warm: tuple[NDArray[np.float64], NDArray[np.float64], float] | None = None,
    maxit: int = 10,
) -> ClosureResult:
    """Solve eqs. 21–22 at time ``t``.

    Parameters
    ----------
    d0, d1 : ndarray of float
        Side lengths of source and target.
    x0, x1 : ndarray of float
        Exterior angles (``method == ANGLE``) or curvatures (``CURVATURE``) of source and target.
    method : int
        :data:`ANGLE` (Alg. 1) or :data:`CURVATURE` (Alg. 2).
    t : float
        Blend time in [0, 1].
    warm : (eps, lam, tau) or None
        A solution at another time ``tau`` of the same branch to continue from; ``None``
        continues from the nearer end, ``t = 0`` or ``t = 1`` (``ε = 0`` there).
    maxit : int
        Newton iterations allowed per continuation step.
    """
    n = d0.size
    if warm is None:
        # the branch from the nearer end; if it folds back before reaching t (large polygons),
        # the one from the farther end
        starts = (0.0, 1.0) if t <= 0.5 else (1.0, 0.0)
        total = 0
        for tau0 in starts:
            eps = np.zeros(n)
            lam = np.zeros(3)
            status, iters, rf = _solve(d0, d1, x0, x1, int(method), float(t), eps, lam, tau0, int(maxit))
            total += iters
            if status == _OK:
                break
        iters = total
    else:
        eps = np.array(warm[0], dtype=np.float64, copy=True)
        lam = np.array(warm[1], dtype=np.float64, copy=True)
        status, iters, rf = _solve(d0, d1, x0, x1, int(method), float(t), eps, lam, float(warm[2]), int(maxit))
    d, delta, _ = interpolate(d0, d1, x0, x1, method, t)
    return ClosureResult(eps, lam, d, delta, status == _OK, int(iters), float(rf))

"""The fast closing solver (``solver="sqp"``): eqs. 21–22 solved by Newton's method on the KKT system.

Problem at blend time ``t``: with lengths ``d`` and exterior angles ``δ`` interpolated
(Alg. 1: angles, Alg. 2: curvatures turned back into angles, eq. 6), find ``ε`` that minimizes
``Σ_k w_k ε_k²``, ``w_k = 4 / (d_{k−1} + d_k)²``, subject to ``F(ε) = (Re s2, Im s2, Im s1) = 0``,
where ``S = M_0 … M_{n−1}``, ``M_k = R(δ_k + ε_k) L(d_k)`` (docs/solver.md §2: the three
non-degenerate closure equations).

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
exactly, and the solution is followed from the nearer end to ``t`` (:class:`Path`) through
waypoints at fixed nodes ``end ± j Δ`` — Δ from the pair alone, so that the computation for a
given ``t`` never depends on what was solved before — with adaptive sub-steps, a secant
predictor and a Newton corrector that must contract (each correction above a micro-radian at
most ``_CONTRACT`` of the previous, ``_JUMP`` radians in all), so that it does not wander to
another KKT point. Where the branch from the nearer end folds back before ``t`` (very large
polygons), the one from the farther end is tried. Measured on core.examples' star → heart pair:
SQP straight from ε = 0 at t = 0.5 (Alg. 1, n = 353) ends in a KKT point with objective 1.8e4,
the followed branch at 8.06 (the branches from t = 0 and t = 1 agree there to 1e−16); SLSQP
from ε = 0 at n = 40, t = 0.8 stops at 49.1 where the branch gives 0.374. The numerical work
runs in numba-compiled kernels, a few calls per blend.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from core.polygon import prefix_into, prefix_products

__all__ = ["ClosureResult", "Path", "solve", "interpolate", "ANGLE", "CURVATURE"]

ANGLE = 0
CURVATURE = 1

# status codes returned by the compiled kernels
_OK = 0
_FAILED = 1
_SADDLE = 2  # converged, but not to a local minimum (the reduced Hessian has a negative eigenvalue)

#: refuse converged points whose KKT inertia says saddle (see :func:`_step`)
_CHECK_SADDLE = True

#: ... where ``max_k |P_k|²`` is below this (larger curves: the sign is not reliable)
_SADDLE_CMAX = 1e4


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
def _basis(al):
    """The su(1,1) basis ``E_0 = (i, 0), E_1 = (0, 1), E_2 = (0, i)`` as pairs."""
    if al == 0:
        return 1j, 0.0 + 0j
    if al == 1:
        return 0.0 + 0j, 1.0 + 0j
    return 0.0 + 0j, 1j


@njit(cache=True)
def _curvature_matrix(s1, s2, lam):
    """``C_αβ = Σ_i λ_i F_i(E_α E_β S)`` for the su(1,1) basis of :func:`_basis`."""
    C = np.empty((3, 3))
    for al in range(3):
        a1, b1 = _basis(al)
        for be in range(3):
            a2, b2 = _basis(be)
            pa, pb = _mul(a1, b1, a2, b2)
            qa, qb = _mul(pa, pb, s1, s2)
            C[al, be] = lam[0] * qb.real + lam[1] * qb.imag + lam[2] * qa.imag
    return C


@njit(cache=True)
def _closure_gram(s1, s2):
    """``GᵀG`` for the 3×3 map ``G`` with ``J[:, k] = G u_k`` (``G[:, α] = F(E_α S)``)."""
    G = np.empty((3, 3))
    for al in range(3):
        a1, b1 = _basis(al)
        qa, qb = _mul(a1, b1, s1, s2)
        G[0, al] = qb.real
        G[1, al] = qb.imag
        G[2, al] = qa.imag
    M = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            M[i, j] = G[0, i] * G[0, j] + G[1, i] * G[1, j] + G[2, i] * G[2, j]
    return M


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

    Returns ``(X, ok)``; see :func:`_hessian_solve_into`.
    """
    X = R.copy()
    ok, _ = _hessian_solve_into(U, w, C, X, np.empty((R.shape[0], 3)))
    return X, ok


@njit(cache=True)
def _hessian_solve_det(U, w, C, R):
    """As :func:`_hessian_solve`, also returning ``det(I − B_n)``: ``det(W + T) = Π w_j · det(I − B_n)``."""
    X = R.copy()
    ok, det = _hessian_solve_into(U, w, C, X, np.empty((R.shape[0], 3)))
    return X, ok, det


@njit(cache=True)
def _hessian_solve_into(U, w, C, R, eta):
    """Solve ``(W + T) X = R`` in place (R of shape (n, 4) becomes X; ``eta`` (n, 3) is work).

    Row j reads ``w_j x_j + u_jᵀ C Σ − 2 u_jᵀ C_a A_j = r_j`` with ``A_j = Σ_{k<j} u_k x_k``,
    ``Σ = A_n`` and ``C_a`` the antisymmetric part of C; carrying ``A_j`` as an affine function of
    the unknown ``Σ`` (``A_j = a_j + B_j Σ``, ``x_j = ξ_j + η_jᵀ Σ``) turns that into one forward
    recursion and a final 3×3 system ``(I − B_n) Σ = a_n``. Returns ``(ok, det(I − B_n))``
    (ok False: singular). The recursion is a block LU factorisation whose triangular factor has
    the diagonal ``w``, so ``det(W + T) = Π w_j · det(I − B_n)``: its sign is that of
    ``det(I − B_n)``.
    """
    n = R.shape[0]
    Ca2 = C - C.T  # 2 C_a
    xi = R  # ξ_j overwrites r_j, which is read just before
    # the running sums a (3×4) and B (3×3) as scalars, so that they stay in registers
    a00, a01, a02, a03 = 0.0, 0.0, 0.0, 0.0
    a10, a11, a12, a13 = 0.0, 0.0, 0.0, 0.0
    a20, a21, a22, a23 = 0.0, 0.0, 0.0, 0.0
    b00, b01, b02 = 0.0, 0.0, 0.0
    b10, b11, b12 = 0.0, 0.0, 0.0
    b20, b21, b22 = 0.0, 0.0, 0.0
    c00 = C[0, 0]
    k00 = Ca2[0, 0]
    c01 = C[0, 1]
    k01 = Ca2[0, 1]
    c02 = C[0, 2]
    k02 = Ca2[0, 2]
    c10 = C[1, 0]
    k10 = Ca2[1, 0]
    c11 = C[1, 1]
    k11 = Ca2[1, 1]
    c12 = C[1, 2]
    k12 = Ca2[1, 2]
    c20 = C[2, 0]
    k20 = Ca2[2, 0]
    c21 = C[2, 1]
    k21 = Ca2[2, 1]
    c22 = C[2, 2]
    k22 = Ca2[2, 2]
    for j in range(n):
        u0 = U[j, 0]
        u1 = U[j, 1]
        u2 = U[j, 2]
        iw = 1.0 / w[j]
        v0 = c00 * u0 + c10 * u1 + c20 * u2  # (Cᵀ u)_α
        q0 = k00 * u0 + k10 * u1 + k20 * u2  # (2 C_aᵀ u)_α
        v1 = c01 * u0 + c11 * u1 + c21 * u2  # (Cᵀ u)_α
        q1 = k01 * u0 + k11 * u1 + k21 * u2  # (2 C_aᵀ u)_α
        v2 = c02 * u0 + c12 * u1 + c22 * u2  # (Cᵀ u)_α
        q2 = k02 * u0 + k12 * u1 + k22 * u2  # (2 C_aᵀ u)_α
        x0 = (R[j, 0] + q0 * a00 + q1 * a10 + q2 * a20) * iw
        xi[j, 0] = x0
        x1 = (R[j, 1] + q0 * a01 + q1 * a11 + q2 * a21) * iw
        xi[j, 1] = x1
        x2 = (R[j, 2] + q0 * a02 + q1 * a12 + q2 * a22) * iw
        xi[j, 2] = x2
        x3 = (R[j, 3] + q0 * a03 + q1 * a13 + q2 * a23) * iw
        xi[j, 3] = x3
        e0 = (b00 * q0 + b10 * q1 + b20 * q2 - v0) * iw
        eta[j, 0] = e0
        e1 = (b01 * q0 + b11 * q1 + b21 * q2 - v1) * iw
        eta[j, 1] = e1
        e2 = (b02 * q0 + b12 * q1 + b22 * q2 - v2) * iw
        eta[j, 2] = e2
        a00 += u0 * x0
        a01 += u0 * x1
        a02 += u0 * x2
        a03 += u0 * x3
        a10 += u1 * x0
        a11 += u1 * x1
        a12 += u1 * x2
        a13 += u1 * x3
        a20 += u2 * x0
        a21 += u2 * x1
        a22 += u2 * x2
        a23 += u2 * x3
        b00 += u0 * e0
        b01 += u0 * e1
        b02 += u0 * e2
        b10 += u1 * e0
        b11 += u1 * e1
        b12 += u1 * e2
        b20 += u2 * e0
        b21 += u2 * e1
        b22 += u2 * e2
    a = np.empty((3, 4))
    B = np.empty((3, 3))
    a[0, 0] = a00
    a[0, 1] = a01
    a[0, 2] = a02
    a[0, 3] = a03
    B[0, 0] = b00
    B[0, 1] = b01
    B[0, 2] = b02
    a[1, 0] = a10
    a[1, 1] = a11
    a[1, 2] = a12
    a[1, 3] = a13
    B[1, 0] = b10
    B[1, 1] = b11
    B[1, 2] = b12
    a[2, 0] = a20
    a[2, 1] = a21
    a[2, 2] = a22
    a[2, 3] = a23
    B[2, 0] = b20
    B[2, 1] = b21
    B[2, 2] = b22
    IB = -B
    for al in range(3):
        IB[al, al] += 1.0
    det = (IB[0, 0] * (IB[1, 1] * IB[2, 2] - IB[1, 2] * IB[2, 1])
           - IB[0, 1] * (IB[1, 0] * IB[2, 2] - IB[1, 2] * IB[2, 0])
           + IB[0, 2] * (IB[1, 0] * IB[2, 1] - IB[1, 1] * IB[2, 0]))
    sig, ok = _solve_small(IB, a)
    for j in range(n):
        e0 = eta[j, 0]
        e1 = eta[j, 1]
        e2 = eta[j, 2]
        for c in range(4):
            R[j, c] = xi[j, c] + e0 * sig[0, c] + e1 * sig[1, c] + e2 * sig[2, c]
    return ok, det


@njit(cache=True)
def _residuals(F, J, w, eps, lam, sigma):
    """``(closure residual, max |g_k / w_k|)`` with ``g = W ε + Jᵀ λ`` the Lagrangian gradient (in radians).

    The closure residual is ``max(|Re s2| / σ, |Im s2| / σ, |Im s1|)``: ``|s2| ≈ sinh(gap / 2)``
    measures the gap between ``z_n`` and ``z_0`` as a length, so it is taken relative to the
    polygon's size ``σ = min(1, perimeter)`` (a polygon of perimeter 1e−9 with a gap of 1e−14 is
    not closed); ``Im s1`` is an angle and needs no scale.
    """
    rf = max(abs(F[0]) / sigma, abs(F[1]) / sigma, abs(F[2]))
    rg = 0.0
    for k in range(eps.size):
        g = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
        r = abs(g / w[k])
        if r > rg:
            rg = r
    return rf, rg


@njit(cache=True)
def _step(U, w, J, F, s1, s2, eps, lam, R, eta, eps_out, lam_out):
    """One Newton step on the KKT system with the exact Lagrangian Hessian ``W + T``.

    Writes ``eps_out, lam_out`` from ``(eps, lam)``; returns ``(ok, max |Δε|, curv)``.
    ``curv = det(H_ρ) · det(J H_ρ⁻¹ Jᵀ)`` (up to the positive ``Π w_j``) has the sign of
    ``−det`` of the KKT matrix, which is congruent for every ρ to the one with the plain
    Hessian: it is positive when the Hessian restricted to ``J Δε = 0`` has an even number of
    negative eigenvalues (none, at a strict local minimum) and negative at a saddle with one, as
    on the far side of a fold (docs/solver.md §7). At ``λ = 0`` (the first step from an end) ``T = 0`` and this is,
    in exact arithmetic, the least-norm Gauss–Newton step (docs/solver.md §4).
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
    ok, det_h = _hessian_solve_into(U, w, C, R, eta)
    Z = R
    if not ok:
        return False, np.inf, 0.0
    # H Δε + Jᵀ Δλ = −g − ρ JᵀF,  J Δε = −F  ⇒  (J H⁻¹ Jᵀ) Δλ = F − J H⁻¹ (g + ρ JᵀF)
    K = np.zeros((3, 3))
    rhs = np.empty((3, 1))
    rhs[0, 0] = F[0]
    rhs[1, 0] = F[1]
    rhs[2, 0] = F[2]
    for k in range(n):  # one pass: J Z (3×4)
        for i in range(3):
            jik = J[i, k]
            rhs[i, 0] -= jik * Z[k, 0]
            K[i, 0] += jik * Z[k, 1]
            K[i, 1] += jik * Z[k, 2]
            K[i, 2] += jik * Z[k, 3]
    det_k = (K[0, 0] * (K[1, 1] * K[2, 2] - K[1, 2] * K[2, 1])
             - K[0, 1] * (K[1, 0] * K[2, 2] - K[1, 2] * K[2, 0])
             + K[0, 2] * (K[1, 0] * K[2, 1] - K[1, 1] * K[2, 0]))
    lp, ok = _solve_small(K, rhs)
    if not ok:
        return False, np.inf, 0.0
    step = 0.0
    for k in range(n):
        de = -Z[k, 0] - Z[k, 1] * lp[0, 0] - Z[k, 2] * lp[1, 0] - Z[k, 3] * lp[2, 0]
        eps_out[k] = eps[k] + de
        if abs(de) > step:
            step = abs(de)
    lam_out[0] = lam[0] + lp[0, 0]
    lam_out[1] = lam[1] + lp[1, 0]
    lam_out[2] = lam[2] + lp[2, 0]
    return np.isfinite(step), step, det_h * det_k


@njit(cache=True)
def _newton(d, delta, w, eps, lam, maxit, loose, check=True):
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
    eta = np.empty((n, 3))
    e_new = np.empty(n)
    l_new = np.empty(3)
    ch = np.cosh(0.5 * d)
    sh = np.sinh(0.5 * d)
    theta = np.empty(n)
    pa = np.empty(n + 1, dtype=np.complex128)
    pb = np.empty(n + 1, dtype=np.complex128)
    sigma = min(1.0, np.sum(d))
    s1, s2, cmax = _evaluate(ch, sh, delta, eps, theta, pa, pb, J, U, F)
    rf, rg = _residuals(F, J, w, eps, lam, sigma)
    step = np.inf
    moved = 0.0
    curv = 1.0  # no step taken yet: judged a minimum (ε = 0 at an end, or a known solution)
    it = 0
    while True:
        # rounding in S grows with |P_k|² along the walk; ask no more than that allows
        # (capped: a diverged iterate has an astronomical c and must not pass as rounding)
        tol_f = min(1e-14 + 2e-15 * np.sqrt(n) * cmax, _TOL_CAP)
        tol_g = max(1e-12 * (1.0 + np.max(np.abs(eps))), tol_f)
        if loose:
            tol_f = max(tol_f, _LOOSE)
            tol_g = max(tol_g, _LOOSE)
        if rf <= tol_f and rg <= tol_g:
            return (_SADDLE if (_CHECK_SADDLE and curv <= 0.0) else _OK), it, rf
        # closed, and the last correction was already tiny: what is left is rounding noise
        at_floor = rf <= tol_f and step <= 1e-9
        if it >= maxit:
            return (_OK if at_floor and not (_CHECK_SADDLE and curv <= 0.0) else _FAILED), it, rf
        ok, new_step, c = _step(U, w, J, F, s1, s2, eps, lam, R, eta, e_new, l_new)
        # the sign is trusted where the walk is well conditioned; on curves of large hyperbolic
        # size (max |P_k|² ≳ 1e4, radius ≳ 4) rounding decides it and it would end good branches
        curv = c if (check and cmax < _SADDLE_CMAX) else 1.0
        it += 1
        moved += new_step
        # contraction is only asked of macroscopic corrections: steps of a micro-radian cannot
        # reach another KKT point, and on large polygons (|P_k|² ~ 1e5) the first two are often
        # of one size, one fixing closure, the next stationarity
        if not ok or moved > _JUMP or (it > 1 and new_step > _CONTRACT * step and new_step > 1e-6):
            return (_OK if at_floor and not (_CHECK_SADDLE and curv <= 0.0) else _FAILED), it - 1, rf
        step = new_step
        eps[:] = e_new
        lam[:] = l_new
        s1, s2, cmax = _evaluate(ch, sh, delta, eps, theta, pa, pb, J, U, F)
        rf, rg = _residuals(F, J, w, eps, lam, sigma)
        if not (np.isfinite(rf) and np.isfinite(rg)):
            return _FAILED, it, rf


#: the largest closure residual ever accepted as rounding, however large ``max_k |P_k|²`` is
_TOL_CAP = 1e-8

#: closure residual from which the first continuation step is expected to converge
_REACH = 2.0

#: the largest Newton correction (radians, any ε_k) a path-following corrector may take
_JUMP = 0.5

#: each Newton correction of the corrector must be at most this fraction of the previous one
_CONTRACT = 0.8

#: residual to which intermediate continuation points are solved
_LOOSE = 1e-2

#: floor of the augmentation weight ρ (the rest, 2 max |C|, covers the negative curvature of T)
_RHO0 = 1.0


@njit(cache=True)
def _solve(d0, d1, x0, x1, method, t, eps, lam, tau0, maxit, tight, e_before, l_before, h_before, check=True):
    """Close the polygon at time ``t`` by following the solution from ``tau0`` (where ``(eps, lam)``
    solves the problem) to ``t``: adaptive steps in τ, a secant predictor and a contracting Newton
    corrector. From an end (``ε = 0`` solves ``t = 0`` and ``t = 1`` exactly) this defines the
    solution branch; starting from any point of that branch reaches the same solution.
    ``(e_before, l_before)``, the solution at ``tau0 − h_before``, seeds the secant predictor
    (``h_before = 0``: none). Returns ``(status, iterations, closure_residual)``; ``eps`` and
    ``lam`` hold the solution, to full accuracy with ``tight``, else only to the intermediate
    tolerance ``_LOOSE``.
    """
    n = d0.size
    d = np.empty(n)
    delta = np.empty(n)
    w = np.empty(n)
    tau = tau0
    e_cur = eps.copy()
    l_cur = lam.copy()
    e_prev = e_before.copy()
    l_prev = l_before.copy()
    h_prev = h_before
    # first step: Newton reaches about a closure residual of _REACH, and the residual of the
    # predicted point grows about linearly with the distance in τ
    _problem(d0, d1, x0, x1, method, t, d, delta, w)
    r = (t - tau0) / h_prev if h_prev != 0.0 else 0.0
    theta = delta + e_cur + r * (e_cur - e_prev)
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
        status, iters, rf = _newton(d, delta, w, eps, lam, maxit, not (last and tight), check)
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
    branch : float
        The end (0.0 or 1.0) whose solution branch the correction lies on; NaN if not known.
    """

    correction: NDArray[np.float64]
    multipliers: NDArray[np.float64]
    lengths: NDArray[np.float64]
    angles: NDArray[np.float64]
    converged: bool
    iterations: int
    residual: float
    branch: float = float("nan")


def interpolate(d0, d1, x0, x1, method: int, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Interpolated lengths, exterior angles and objective weights at ``t`` (eqs. 6, 14–16)."""
    n = d0.size
    d = np.empty(n)
    delta = np.empty(n)
    w = np.empty(n)
    _problem(d0, d1, x0, x1, method, float(t), d, delta, w)
    return d, delta, w


@njit(cache=True)
def _uncorrected_residual(d0, d1, x0, x1, method, tau):
    """``max |F|`` of the interpolated polygon at ``tau`` before any correction."""
    n = d0.size
    d = np.empty(n)
    delta = np.empty(n)
    w = np.empty(n)
    _problem(d0, d1, x0, x1, method, tau, d, delta, w)
    pa, pb = prefix_products(delta, d)
    return max(abs(pb[n].real), abs(pb[n].imag), abs(pa[n].imag))


class Path:
    """The solution branches of one source/target pair, followed through fixed nodes in t.

    A branch starts at an end (``t = 0`` or ``1``, where ``ε = 0`` is the exact solution) and
    is followed to ``t`` through the nodes ``end ± j Δ`` and then from the last node before
    ``t`` to ``t``. The node spacing Δ depends on the pair only (on how far from closed the
    uncorrected polygon at t = 1/2 is), so a node's solution does not depend on which ``t`` asked
    for it: a cold solve and a :class:`Path` that has already solved other times (the
    :class:`~core.blend.Blender`) do the very same computation for ``t`` — no path dependence,
    even where the closing problem has several solutions. Solved nodes are kept.
    """

    #: at most this many nodes per branch
    MAX_NODES = 64

    #: one node per this much closure residual of the uncorrected polygon at t = 1/2 (measured:
    #: 2 gives the fewest iterations on the star → heart pair; 1 and 3 cost 5–20 % more)
    NODE_REACH = 2.0

    def __init__(self, d0, d1, x0, x1, method: int, maxit: int = 10, check_saddle: bool = True) -> None:
        self.args = (
            np.ascontiguousarray(d0, dtype=np.float64),
            np.ascontiguousarray(d1, dtype=np.float64),
            np.ascontiguousarray(x0, dtype=np.float64),
            np.ascontiguousarray(x1, dtype=np.float64),
            int(method),
        )
        self.maxit = int(maxit)
        #: refuse saddles (docs/solver.md §7); False only for the last-resort path of :meth:`solve`
        self.check_saddle = bool(check_saddle)
        self._free: Path | None = None
        n = self.args[0].size
        rf = _uncorrected_residual(*self.args, 0.5)
        k = int(min(self.MAX_NODES, max(1.0, np.ceil(rf / self.NODE_REACH)))) if np.isfinite(rf) else self.MAX_NODES
        self.spacing = 0.5 / k
        zero = (np.zeros(n), np.zeros(3))
        #: Newton iterations spent so far (nodes and legs)
        self.work = 0
        # nodes[end][j]: the solution at end ± j Δ, or None where the branch could not get there
        self.nodes: dict[float, dict[int, tuple[NDArray[np.float64], NDArray[np.float64]] | None]] = {
            0.0: {0: zero},
            1.0: {0: zero},
        }

    def _tau(self, end: float, j: int) -> float:
        return end + (j * self.spacing if end == 0.0 else -j * self.spacing)

    def _node(self, end: float, j: int):
        """The solution at node j of the branch from ``end`` (computed from the last known node)."""
        known = self.nodes[end]
        if j in known:
            return known[j]
        start = max(i for i in known if i < j)
        if known[start] is None:
            return None
        for i in range(start + 1, j + 1):
            e, l = known[i - 1][0].copy(), known[i - 1][1].copy()
            eb, lb, hb = self._before(end, i - 1)
            # nodes are only waypoints: solved to the intermediate tolerance
            status, iters, _ = _solve(*self.args, self._tau(end, i), e, l, self._tau(end, i - 1), self.maxit, False, eb, lb, hb,
                                      self.check_saddle)
            self.work += int(iters)
            known[i] = (e, l) if status == _OK else None
            if known[i] is None:
                return None
        return known[j]

    def _before(self, end: float, j: int):
        """The secant seed for a step from node j: node j − 1 and the signed spacing (or none)."""
        known = self.nodes[end]
        if j >= 1 and known.get(j - 1) is not None:
            e, l = known[j - 1]
            return e, l, (self.spacing if end == 0.0 else -self.spacing)
        e, l = known[j]
        return e, l, 0.0

    def along(self, end: float, t: float) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float]:
        """Follow the branch from ``end`` to ``t``: ``(ok, eps, lam, closure residual)``."""
        n = self.args[0].size
        # the last node strictly before t (t = 1/2 with one node per half is a direct step)
        j = max(0, int(np.ceil(abs(t - end) / self.spacing - 1e-12)) - 1)
        node = self._node(end, j)
        if node is None:
            return False, np.zeros(n), np.zeros(3), float("nan")
        eps, lam = node[0].copy(), node[1].copy()
        eb, lb, hb = self._before(end, j)
        status, iters, rf = _solve(*self.args, float(t), eps, lam, self._tau(end, j), self.maxit, True, eb, lb, hb,
                                   self.check_saddle)
        self.work += int(iters)
        return status == _OK, eps, lam, float(rf)

    def solve(self, t: float) -> ClosureResult:
        """Close the blend at ``t``: the branch from the nearer end, else from the farther one,
        else (neither reaches t) an SQP started at ε = 0 (:func:`_from_zero`), else the
        branches followed past their folds without the saddle test (``branch`` NaN for both)."""
        d, delta, _ = interpolate(*self.args, t)
        work = self.work
        for end in ((0.0, 1.0) if t <= 0.5 else (1.0, 0.0)):
            ok, eps, lam, rf = self.along(end, t)
            if ok:
                return ClosureResult(eps, lam, d, delta, True, self.work - work, rf, end)
        ok, eps, lam, rf, iters = _from_zero(*self.args, float(t), self.maxit)
        self.work += iters
        if not ok and self.check_saddle:
            # last resort: the branches followed without the saddle test (past their folds)
            if self._free is None:
                self._free = Path(*self.args, maxit=self.maxit, check_saddle=False)
            before = self._free.work
            res = self._free.solve(t)
            self.work += self._free.work - before
            if res.converged:
                return ClosureResult(res.correction, res.multipliers, d, delta, True, self.work - work, res.residual)
        return ClosureResult(eps, lam, d, delta, ok, self.work - work, rf)

    def folds(self, tol: float = 1e-6) -> tuple[float, ...]:
        """The times at which :meth:`solve` switches from one end's branch to the other's.

        Where both branches reach t = 1/2: none if they meet there (``max |Δε| <= tol``: one
        branch joins the ends), else ``(0.5,)``. Where one branch stops short of 1/2 (it folds
        back), the last t it reaches, found by bisection; solve uses the other branch beyond it.
        """
        reach = {}
        sols = {}
        for end in (0.0, 1.0):
            ok, eps, _, _ = self.along(end, 0.5)
            sols[end] = eps if ok else None
            if not ok:
                lo, hi = 0.0, 0.5  # distance from the end: reached, not reached
                for _ in range(30):
                    mid = 0.5 * (lo + hi)
                    if self.along(end, end + mid if end == 0.0 else end - mid)[0]:
                        lo = mid
                    else:
                        hi = mid
                reach[end] = end + lo if end == 0.0 else end - lo
        if not reach:
            gap = float(np.max(np.abs(sols[0.0] - sols[1.0])))
            return () if gap <= tol else (0.5,)
        return tuple(sorted(reach.values()))


def _from_zero(d0, d1, x0, x1, method: int, t: float, maxit: int = 10, iterations: int = 60):
    """An SQP started at ε = 0, globalised by backtracking: the fallback where no branch reaches ``t``.

    Least-norm Gauss–Newton steps ``ε⁺ = −W⁻¹ Jᵀ μ``, ``(J W⁻¹ Jᵀ) μ = F − J ε`` (the rows of
    ``Re s2, Im s2`` divided by the size σ), halved until the closure residual decreases, then a
    Newton polish on the KKT system with the exact Hessian (which may end in a saddle: no
    second-order test here, this is the last resort). Returns
    ``(ok, eps, lam, residual, iterations)``; the residual is never NaN (``inf`` if nothing finite
    was reached).
    """
    d = np.empty(d0.size)
    delta = np.empty(d0.size)
    w = np.empty(d0.size)
    _problem(d0, d1, x0, x1, method, t, d, delta, w)
    n = d.size
    ch, sh = np.cosh(0.5 * d), np.sinh(0.5 * d)
    J, U, F = np.empty((3, n)), np.empty((n, 3)), np.empty(3)
    theta, pa, pb = np.empty(n), np.empty(n + 1, dtype=np.complex128), np.empty(n + 1, dtype=np.complex128)
    sigma = min(1.0, float(np.sum(d)))
    row = np.array([1.0 / sigma, 1.0 / sigma, 1.0])

    def evaluate(e):
        _, _, cmax = _evaluate(ch, sh, delta, e, theta, pa, pb, J, U, F)
        return F * row, J * row[:, None], cmax

    eps = np.zeros(n)
    lam = np.zeros(3)
    f, jac, cmax = evaluate(eps)
    r = float(np.max(np.abs(f)))
    winv = 1.0 / w
    it = 0
    while it < iterations and np.isfinite(r):
        tol = min(1e-14 + 2e-15 * np.sqrt(n) * cmax, _TOL_CAP)
        k = (jac * winv) @ jac.T
        try:
            mu = np.linalg.solve(k, f - jac @ eps)
        except np.linalg.LinAlgError:
            break
        step = -winv * (jac.T @ mu) - eps
        lam = mu * row
        it += 1
        if r <= tol and float(np.max(np.abs(step))) <= 1e-12 * (1.0 + float(np.max(np.abs(eps)))):
            break
        a = 1.0
        while True:
            e_try = eps + a * step
            f_try, jac_try, cmax_try = evaluate(e_try)
            r_try = float(np.max(np.abs(f_try)))
            if (np.isfinite(r_try) and r_try <= max((1.0 - 1e-4 * a) * r, tol)) or a < 1e-6:
                break
            a *= 0.5
        if not np.isfinite(r_try) or a < 1e-6:
            break
        eps, f, jac, cmax, r = e_try, f_try, jac_try, cmax_try, r_try
    e2, l2 = eps.copy(), lam.copy()
    status, iters, rf = _newton(d, delta, w, e2, l2, max(maxit, 20), False)
    # a closed saddle is still returned here (the last resort; Blend.branch is NaN): where no
    # branch of minima reaches t, a closed polygon beats a BlendError
    if status == _OK or status == _SADDLE:
        return True, e2, l2, float(rf), it + int(iters)
    tol = min(1e-14 + 2e-15 * np.sqrt(n) * cmax, _TOL_CAP)
    residual = r if np.isfinite(r) else float("inf")
    return bool(np.isfinite(r) and r <= tol), eps, lam, residual, it + int(iters)


def solve(
    d0: NDArray[np.float64],
    d1: NDArray[np.float64],
    x0: NDArray[np.float64],
    x1: NDArray[np.float64],
    method: int,
    t: float,
    maxit: int = 10,
) -> ClosureResult:
    """Solve eqs. 21–22 at time ``t``, cold (see :class:`Path`).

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
    maxit : int
        Newton iterations allowed per continuation step.
    """
    return Path(d0, d1, x0, x1, method, maxit).solve(float(t))

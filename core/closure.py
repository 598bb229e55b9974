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

Globalization is a homotopy in ``t``: ``ε = 0`` solves ``t = 0`` and ``t = 1`` exactly, and
each end starts a solution branch followed by predictor–corrector continuation (:class:`Path`,
:class:`_Branch`): the tangent of the branch from the differentiated KKT system
(:func:`_tangent`, in closed form at the ends, :func:`_end_tangent`), steps limited by the
predicted change of the total turning ``Σ_k |Δε_k|``, and a Newton corrector that must stay on
the branch (contract, and move at most a fraction of the predicted change, :func:`_leg`). A
branch ends at a fold, where it can no longer advance by :attr:`Path.H_MIN` to a strict local
minimum. The nodes depend on the pair only, never on the t asked for, so a cold solve and a warm
one do the same computation. Measured on core.examples' star → heart pair:
SQP straight from ε = 0 at t = 0.5 (Alg. 1, n = 353) ends in a KKT point with objective 1.8e4,
the followed branch at 8.06 (the branches from t = 0 and t = 1 agree there to 1e−16); SLSQP
from ε = 0 at n = 40, t = 0.8 stops at 49.1 where the branch gives 0.374. The numerical work
runs in numba-compiled kernels, a few calls per blend.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from core import compiling, extended, polygon
from core.polygon import half_cosh_sinh_into, prefix_into, prefix_work

__all__ = ["ClosureResult", "Path", "solve", "interpolate", "ANGLE", "CURVATURE"]

# First-run compile time (issue 10): numba compiles a kernel once per distinct argument types, and
# every kernel's module re-optimises the kernels it calls. So every call passes all arguments, with
# the same types (an omitted default or a literal True/False is one more signature, a full compile of
# everything below it), and small helpers with one caller are inlined (``inline="always"``).
# The kernels may contract a * b + c into one fused multiply-add (``fastmath={"contract"}``, a fresh
# set per decorator: numba rejects a shared one): one rounding instead of two, and the KKT
# recursion's running sums take 0.6x the time. No other fast-math licence (NaN, inf and signed
# zeros keep their IEEE meaning). Compiled without it: the sincos of core.trig, whose argument
# reduction needs exact products, and core.polygon's invariants, which it made measurably rounder
# for curves at |z| = 1 - 1e-9 (docs/solver.md §4). Contracting only the innermost kernels was
# 1.2x slower than contracting them all.

ANGLE = 0
CURVATURE = 1

# status codes returned by the compiled kernels
_OK = 0
_FAILED = 1
_SADDLE = 2  # converged, but not to a local minimum (the reduced Hessian has a negative eigenvalue)
_FAR = 3  # not tried: the start point's closure residual exceeds the corrector's reach

#: refuse converged points whose KKT inertia says saddle (see :func:`_step`)
_CHECK_SADDLE = True

#: ... where ``max_k |P_k|²`` is below this or the KKT matrix is factored densely (larger curves
#: through the recursion: the sign is not reliable)
_SADDLE_CMAX = 1e4

#: the KKT system is solved densely (:func:`_kkt_solve_dense`) where ``max_k |P_k|²`` exceeds this
#: and n is at most :data:`_DENSE_MAX_N`: the O(n) recursion loses accuracy there
_DENSE_CMAX = 2e3
_DENSE_MAX_N = 512


@njit(cache=True, fastmath={"contract"})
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


@njit(cache=True, fastmath={"contract"})
def _evaluate(ch, sh, delta, eps, theta, pa, pb, ma, mb, J, U, F):
    """Closure residual ``F``, its Jacobian ``J`` (3, n) and the su(1,1) coordinates ``U`` (n, 3) of ``Y_k``.

    ``ch, sh = cosh(d/2), sinh(d/2)``; ``theta, pa, pb, ma, mb`` are work arrays. Returns
    ``(s1, s2, cmax)``: the entries of S and ``max_k |P_k|²`` (the scale of rounding in S).
    """
    n = delta.size
    for k in range(n):
        theta[k] = delta[k] + eps[k]
    prefix_into(theta, ch, sh, pa, pb, ma, mb)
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


@njit(cache=True, inline="always")
def _mul(a1, b1, a2, b2):
    return a1 * a2 + b1 * np.conj(b2), a1 * b2 + b1 * np.conj(a2)


@njit(cache=True, inline="always")
def _basis(al):
    """The su(1,1) basis ``E_0 = (i, 0), E_1 = (0, 1), E_2 = (0, i)`` as pairs."""
    if al == 0:
        return 1j, 0.0 + 0j
    if al == 1:
        return 0.0 + 0j, 1.0 + 0j
    return 0.0 + 0j, 1j


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
def _abs_max(A):
    """``max |A_ij|`` of a 3×3 matrix, NaN if an entry is NaN (as ``np.max(np.abs(A))``, whose
    2-D reduction compiles for seconds)."""
    m = 0.0
    for i in range(3):
        for j in range(3):
            a = abs(A[i, j])
            if a != a:
                return a
            if a > m:
                m = a
    return m


@njit(cache=True, fastmath={"contract"})
def _solve_small(A, B):
    """Solve ``A X = B`` for a 3×3 ``A`` by Gaussian elimination with partial pivoting.

    Returns ``(X, ok)``; ``ok`` is False for a (numerically) singular ``A``.
    """
    A = A.copy()
    X = B.copy()
    m = X.shape[1]
    scale = _abs_max(A)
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


@njit(cache=True, fastmath={"contract"})
def _hessian_solve(U, w, C, R):
    """Solve ``(W + T) X = R`` (R of shape (n, 4)) for the semiseparable Lagrangian Hessian in O(n).

    Returns ``(X, ok)``; see :func:`_hessian_solve_into`.
    """
    X = R.copy()
    ok, _ = _hessian_solve_into(U, w, C, X, np.empty((R.shape[0], 3)))
    return X, ok


@njit(cache=True, fastmath={"contract"})
def _hessian_solve_det(U, w, C, R):
    """As :func:`_hessian_solve`, also returning ``det(I − B_n)``: ``det(W + T) = Π w_j · det(I − B_n)``."""
    X = R.copy()
    ok, det = _hessian_solve_into(U, w, C, X, np.empty((R.shape[0], 3)))
    return X, ok, det


@njit(cache=True, fastmath={"contract"})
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


@njit(cache=True, inline="always")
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


@njit(cache=True, fastmath={"contract"})
def _kkt_solve_dense(U, w, J, C, G, F, rho, de, dl):
    """:func:`_kkt_solve`'s system assembled as a dense (n + 3)² matrix and solved by LU with
    partial pivoting and one step of iterative refinement; same outputs.

    On curves of large hyperbolic size the recursion of :func:`_hessian_solve_into` cancels
    terms of size ``|P_k|⁴``: at ``max_k |P_k|² = 1.2e5`` (circle → star of radius 4) its solution
    was off by 27 times its own size on a system whose condition number is only 9e6, and Newton
    stalled; elimination with pivoting keeps the error at the condition number's level. Row j of
    the Hessian is ``w_j δ_jk + u_jᵀ C u_k − [k < j] u_jᵀ (C − Cᵀ) u_k`` (the recursion's rows
    written out; ``C`` already augmented by ``ρ``). ``curv`` is ``−sign det`` of the KKT matrix
    (:func:`_kkt_solve`). O(n³): used below :data:`_DENSE_MAX_N` only.
    """
    n = w.size
    m = n + 3
    K = np.zeros((m, m))
    uc = np.empty((n, 3))  # u_jᵀ C
    ua = np.empty((n, 3))  # u_jᵀ (C − Cᵀ)
    for j in range(n):
        for b in range(3):
            sc = 0.0
            sa = 0.0
            for a in range(3):
                sc += U[j, a] * C[a, b]
                sa += U[j, a] * (C[a, b] - C[b, a])
            uc[j, b] = sc
            ua[j, b] = sa
    for j in range(n):
        for k in range(n):
            h = uc[j, 0] * U[k, 0] + uc[j, 1] * U[k, 1] + uc[j, 2] * U[k, 2]
            if k < j:
                h -= ua[j, 0] * U[k, 0] + ua[j, 1] * U[k, 1] + ua[j, 2] * U[k, 2]
            K[j, k] = h
        K[j, j] += w[j]
        for i in range(3):
            K[j, n + i] = J[i, j]
            K[n + i, j] = J[i, j]
    x = np.empty(m)
    for j in range(n):
        x[j] = -(G[j] + rho * (J[0, j] * F[0] + J[1, j] * F[1] + J[2, j] * F[2]))
    for i in range(3):
        x[n + i] = -F[i]
    rhs = x.copy()
    LU = K.copy()
    piv = np.empty(m, dtype=np.int64)
    prow = np.empty(m)
    sign = 1.0
    scale = 0.0
    for r in range(m):
        for c in range(m):
            if abs(LU[r, c]) > scale:
                scale = abs(LU[r, c])
    if not (scale > 0.0 and np.isfinite(scale)):
        return False, 0.0
    for col in range(m):
        p = col
        big = abs(LU[col, col])
        for r in range(col + 1, m):
            if abs(LU[r, col]) > big:
                big = abs(LU[r, col])
                p = r
        if big <= 1e-300 + 1e-17 * scale:
            return False, 0.0
        piv[col] = p
        if p != col:
            sign = -sign
            for c in range(m):
                LU[col, c], LU[p, c] = LU[p, c], LU[col, c]
        if LU[col, col] < 0.0:
            sign = -sign
        inv = 1.0 / LU[col, col]
        for c in range(col + 1, m):  # the pivot row apart: the update loop below then vectorizes
            prow[c] = LU[col, c]
        for r in range(col + 1, m):
            f = LU[r, col] * inv
            LU[r, col] = f
            if f != 0.0:
                for c in range(col + 1, m):
                    LU[r, c] -= f * prow[c]
    sol = np.zeros(m)
    for sweep in range(2):  # the solve, then one refinement on its residual
        y = x.copy()
        for col in range(m):
            p = piv[col]
            if p != col:
                y[col], y[p] = y[p], y[col]
        for r in range(m):
            acc = y[r]
            for c in range(r):
                acc -= LU[r, c] * y[c]
            y[r] = acc
        for r in range(m - 1, -1, -1):
            acc = y[r]
            for c in range(r + 1, m):
                acc -= LU[r, c] * y[c]
            y[r] = acc / LU[r, r]
        if sweep == 0:
            for r in range(m):
                sol[r] = y[r]
            for r in range(m):  # x := rhs − K sol
                acc = rhs[r]
                for c in range(m):
                    acc -= K[r, c] * sol[c]
                x[r] = acc
        else:
            for r in range(m):
                sol[r] += y[r]
    for k in range(n):
        de[k] = sol[k]
    for i in range(3):
        dl[i] = sol[n + i]
    return True, -sign


@njit(cache=True, fastmath={"contract"})
def _kkt_solve(U, w, J, s1, s2, lam, G, F, R, eta, de, dl):
    """Solve the KKT system ``[[H, Jᵀ], [J, 0]] (Δε, Δλ) = −(G, F)`` with the exact Lagrangian Hessian H.

    ``G`` (n) and ``F`` (3) are any right-hand side: the Lagrangian gradient and the closure
    residual for a Newton step, their derivatives in τ for the tangent of a branch
    (:func:`_tangent`). Writes ``de, dl``; returns ``(ok, curv)`` with
    ``curv = det(H_ρ) · det(J H_ρ⁻¹ Jᵀ)`` (up to the positive ``Π w_j``), which has the sign of
    ``−det`` of the KKT matrix, congruent for every ρ to the one with the plain Hessian: it is
    positive when the Hessian restricted to ``J Δε = 0`` has an even number of negative
    eigenvalues (none, at a strict local minimum) and negative at a saddle with one, as on the
    far side of a fold (docs/solver.md §7).
    """
    n = w.size
    C = _curvature_matrix(s1, s2, lam)
    # Augmented Lagrangian: H + ρ JᵀJ in place of H, −ρ JᵀF added to the right-hand side, gives
    # the same solution (J Δε = −F) but a positive definite, well-conditioned matrix where H
    # itself is indefinite. JᵀJ has the same structure, J[:, k] = G u_k, so it only changes C.
    rho = 2.0 * _abs_max(C) + _RHO0
    C = C + rho * _closure_gram(s1, s2)
    if n <= _DENSE_MAX_N:
        cmax = 0.0
        for k in range(n):
            if U[k, 0] > cmax:
                cmax = U[k, 0]
        if 2.0 * cmax > _DENSE_CMAX:  # U[k, 0] is half of |P_k|² (_evaluate)
            return _kkt_solve_dense(U, w, J, C, G, F, rho, de, dl)
    for k in range(n):
        jf = J[0, k] * F[0] + J[1, k] * F[1] + J[2, k] * F[2]
        R[k, 0] = G[k] + rho * jf
        R[k, 1] = J[0, k]
        R[k, 2] = J[1, k]
        R[k, 3] = J[2, k]
    ok, det_h = _hessian_solve_into(U, w, C, R, eta)
    Z = R
    if not ok:
        return False, 0.0
    # H Δε + Jᵀ Δλ = −G − ρ JᵀF,  J Δε = −F  ⇒  (J H⁻¹ Jᵀ) Δλ = F − J H⁻¹ (G + ρ JᵀF)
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
        return False, 0.0
    for k in range(n):
        de[k] = -Z[k, 0] - Z[k, 1] * lp[0, 0] - Z[k, 2] * lp[1, 0] - Z[k, 3] * lp[2, 0]
    dl[0] = lp[0, 0]
    dl[1] = lp[1, 0]
    dl[2] = lp[2, 0]
    return True, det_h * det_k


@njit(cache=True, inline="always")
def _step(U, w, J, F, s1, s2, eps, lam, R, eta, G, eps_out, lam_out):
    """One Newton step on the KKT system with the exact Lagrangian Hessian ``W + T``.

    Writes ``eps_out, lam_out`` from ``(eps, lam)`` (``G``, size n, is work); returns
    ``(ok, max |Δε|, Σ |Δε|, curv)`` with ``curv`` as in :func:`_kkt_solve`. At ``λ = 0`` (the first step
    from an end) ``T = 0`` and this is, in exact arithmetic, the least-norm Gauss–Newton step
    (docs/solver.md §4).
    """
    n = eps.size
    for k in range(n):
        # the Lagrangian gradient, not W ε: the step is then solved for directly, without the
        # cancellation of two O(ε) terms that limits the λ⁺ form's accuracy on large polygons
        G[k] = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
    dl = np.empty(3)
    ok, curv = _kkt_solve(U, w, J, s1, s2, lam, G, F, R, eta, eps_out, dl)
    if not ok:
        return False, np.inf, np.inf, 0.0
    step = 0.0
    total = 0.0
    for k in range(n):
        de = eps_out[k]
        eps_out[k] = eps[k] + de
        total += abs(de)
        if abs(de) > step:
            step = abs(de)
    for i in range(3):
        lam_out[i] = lam[i] + dl[i]
    return np.isfinite(total), step, total, curv


#: residual to which intermediate continuation points are solved
_LOOSE = 1e-2

#: residual to which the nodes of a branch are solved (only their tangents' start points: the
#: blend at t is always solved to full accuracy by a leg from a node)
_NODE_TOL = 1e-7


@njit(cache=True, fastmath={"contract"})
def _newton(d, delta, w, eps, lam, maxit, loose, check=True, jump=np.inf, floor=_LOOSE, reach=np.inf):
    """Newton's method (exact Lagrangian Hessian) on the KKT system from ``(eps, lam)``, in place.

    A corrector for path following: it must contract (each correction above a micro-radian at
    most ``_CONTRACT`` of the previous) and move at most ``_JUMP`` radians in any ``ε_k`` and
    ``jump`` in ``Σ_k |Δε_k|`` in all (the total turning it changes), so that it
    converges to the solution the start point lies near rather than wander to another one.
    Returns ``(status, iterations, residual)``. With ``loose`` the tolerance is relaxed to
    ``floor`` (intermediate continuation points need not be exact). A start point whose closure
    residual ``max(|Re s2|, |Im s2|, |Im s1|)`` exceeds ``reach`` is refused untried (``_FAR``).
    """
    n = d.size
    return _corrector(d, delta, w, eps, lam, maxit, loose, check, jump, floor, reach, np.empty((3, n)),
                      np.empty((n, 3)), np.empty(3), np.empty(2, dtype=np.complex128), np.empty(_CORRECTOR_ROWS * n),
                      np.empty(_COMPLEX_ROWS * n + 2, dtype=np.complex128))


#: rows of n floats (and of n complex, plus 2) of scratch that each kernel carves its work
#: arrays from (:func:`scratch`)
_CORRECTOR_ROWS = 12
_EVALUATED_ROWS = 12
_TANGENT_ROWS = _EVALUATED_ROWS + 8
_LEG_ROWS = 10 + max(_CORRECTOR_ROWS, _TANGENT_ROWS)
_END_TANGENT_ROWS = _EVALUATED_ROWS + 1
_SCRATCH_ROWS = max(_LEG_ROWS, _END_TANGENT_ROWS)
_COMPLEX_ROWS = 4


@njit(cache=True, inline="always")
def _rows(work, first, count, n):
    """Rows ``first … first + count − 1`` of ``n`` entries of the flat scratch ``work``, a view."""
    return work[first * n:(first + count) * n]


@njit(cache=True, fastmath={"contract"})
def _corrector(d, delta, w, eps, lam, maxit, loose, check, jump, floor, reach, J, U, F, S, work, cwork):
    """:func:`_newton` with its last evaluation left in ``J, U, F`` and ``S = (s1, s2)``, at the
    returned ``eps`` (for the tangent there, :func:`_tangent_at`); its work arrays are carved from
    ``work`` (:data:`_CORRECTOR_ROWS` rows of n) and ``cwork`` (complex, ``4 n + 2``)."""
    n = d.size
    R = _rows(work, 0, 4, n).reshape((n, 4))
    eta = _rows(work, 4, 3, n).reshape((n, 3))
    G = _rows(work, 7, 1, n)
    e_new = _rows(work, 8, 1, n)
    l_new = np.empty(3)
    ch = _rows(work, 9, 1, n)
    sh = _rows(work, 10, 1, n)
    half_cosh_sinh_into(d, ch, sh)
    theta = _rows(work, 11, 1, n)
    pa, pb, ma, mb = prefix_work(cwork, n)
    sigma = min(1.0, np.sum(d))
    s1, s2, cmax = _evaluate(ch, sh, delta, eps, theta, pa, pb, ma, mb, J, U, F)
    S[0] = s1
    S[1] = s2
    rf, rg = _residuals(F, J, w, eps, lam, sigma)
    far = max(abs(F[0]), abs(F[1]), abs(F[2]))
    if far > reach:
        return _FAR, 0, far
    step = np.inf
    moved = 0.0
    moved1 = 0.0
    curv = 1.0  # no step taken yet: judged a minimum (ε = 0 at an end, or a known solution)
    it = 0
    while True:
        # rounding in S grows with |P_k|² along the walk; ask no more than that allows
        # (capped: a diverged iterate has an astronomical c and must not pass as rounding)
        tol_f = min(1e-14 + 2e-15 * np.sqrt(n) * cmax, _TOL_CAP)
        tol_g = max(1e-12 * (1.0 + np.max(np.abs(eps))), tol_f)
        if loose:
            tol_f = max(tol_f, floor)
            tol_g = max(tol_g, floor)
        if rf <= tol_f and rg <= tol_g:
            return (_SADDLE if (_CHECK_SADDLE and curv <= 0.0) else _OK), it, rf
        # closed, and the last correction was already tiny: what is left is rounding noise
        at_floor = rf <= tol_f and step <= 1e-9
        if it >= maxit:
            return (_OK if at_floor and not (_CHECK_SADDLE and curv <= 0.0) else _FAILED), it, rf
        ok, new_step, new_total, c = _step(U, w, J, F, s1, s2, eps, lam, R, eta, G, e_new, l_new)
        # the sign is trusted where the walk is well conditioned or the KKT matrix was factored
        # densely (_kkt_solve_dense, its pivots); from the recursion on curves of large
        # hyperbolic size (max |P_k|² ≳ 1e4, radius ≳ 4) rounding decides it and it would end
        # good branches
        curv = c if (check and (cmax < _SADDLE_CMAX or n <= _DENSE_MAX_N)) else 1.0
        it += 1
        moved += new_step
        moved1 += new_total
        # contraction is only asked of macroscopic corrections: steps of a micro-radian cannot
        # reach another KKT point, and on large polygons (|P_k|² ~ 1e5) the first two are often
        # of one size, one fixing closure, the next stationarity
        if not ok or moved > _JUMP or moved1 > jump or (it > 1 and new_step > _CONTRACT * step and new_step > 1e-6):
            return (_OK if at_floor and not (_CHECK_SADDLE and curv <= 0.0) else _FAILED), it - 1, rf
        step = new_step
        for k in range(n):  # element loops: a slice assignment compiles numba's error-message formatting
            eps[k] = e_new[k]
        for i in range(3):
            lam[i] = l_new[i]
        s1, s2, cmax = _evaluate(ch, sh, delta, eps, theta, pa, pb, ma, mb, J, U, F)
        S[0] = s1
        S[1] = s2
        rf, rg = _residuals(F, J, w, eps, lam, sigma)
        if not (np.isfinite(rf) and np.isfinite(rg)):
            return _FAILED, it, rf


#: the largest closure residual ever accepted as rounding, however large ``max_k |P_k|²`` is
_TOL_CAP = 1e-8

#: the largest Newton correction (radians, any ε_k) a path-following corrector may take
_JUMP = 0.5

#: each Newton correction of the corrector must be at most this fraction of the previous one
_CONTRACT = 0.8

#: floor of the augmentation weight ρ (the rest, 2 max |C|, covers the negative curvature of T)
_RHO0 = 1.0


#: τ step of the forward difference that gives ``∂G/∂τ`` for the tangent (G is smooth in τ:
#: truncation and rounding both ~1e−7 relative, far below what a predictor needs)
_DTAU = 1e-7


@njit(cache=True, inline="always")
def _evaluated(d0, d1, x0, x1, method, tau, eps, work, cwork):
    """The problem at τ (:func:`_problem`) evaluated at ``eps`` (:func:`_evaluate`), in arrays carved
    from ``work`` (:data:`_EVALUATED_ROWS` rows of n) and ``cwork``: ``(d, w, J, U, F, pa, pb, s1, s2)``."""
    n = d0.size
    d = _rows(work, 0, 1, n)
    delta = _rows(work, 1, 1, n)
    w = _rows(work, 2, 1, n)
    _problem(d0, d1, x0, x1, method, tau, d, delta, w)
    J = _rows(work, 3, 3, n).reshape((3, n))
    U = _rows(work, 6, 3, n).reshape((n, 3))
    F = np.empty(3)
    ch = _rows(work, 9, 1, n)
    sh = _rows(work, 10, 1, n)
    half_cosh_sinh_into(d, ch, sh)
    theta = _rows(work, 11, 1, n)
    pa, pb, ma, mb = prefix_work(cwork, n)
    s1, s2, _ = _evaluate(ch, sh, delta, eps, theta, pa, pb, ma, mb, J, U, F)
    return d, w, J, U, F, pa, pb, s1, s2


@njit(cache=True, fastmath={"contract"})
def _tangent(d0, d1, x0, x1, method, tau, eps, lam, ve, vl):
    """The tangent ``(dε/dτ, dλ/dτ)`` of the solution branch through a KKT point ``(ε, λ)`` of τ.

    Differentiating ``G(ε(τ), λ(τ); τ) = 0`` gives ``K (ε', λ') = −∂G/∂τ`` with K the KKT
    matrix; ``∂G/∂τ`` at the fixed point is a forward difference (one more O(n) evaluation
    besides the one that K needs; the point's own residual is subtracted, so a point solved only
    loosely still gives the tangent of the branch through it) and K is solved as for a Newton
    step (:func:`_kkt_solve`). Writes ``ve, vl``; returns whether the system was regular and the
    tangent finite (at a turning point K is singular: the branch ends there).
    """
    n = d0.size
    work = np.empty((_EVALUATED_ROWS + _TANGENT_ROWS) * n)
    cwork = np.empty(_COMPLEX_ROWS * n + 2, dtype=np.complex128)
    _, w, J, U, F, _, _, s1, s2 = _evaluated(d0, d1, x0, x1, method, tau, eps, work, cwork)
    return _tangent_at(d0, d1, x0, x1, method, tau, eps, lam, w, J, U, F, s1, s2, ve, vl,
                       work[_EVALUATED_ROWS * n:], cwork)


@njit(cache=True, fastmath={"contract"})
def _tangent_at(d0, d1, x0, x1, method, tau, eps, lam, w, J, U, F, s1, s2, ve, vl, work, cwork):
    """:func:`_tangent` from the problem's evaluation at ``(τ, ε)`` (weights ``w``, ``J, U, F``,
    ``s1, s2``), as a corrector leaves it (:func:`_corrector`): one evaluation fewer. Work arrays
    from ``work`` (:data:`_TANGENT_ROWS` rows of n) and ``cwork``."""
    n = d0.size
    _, wp, Jp, _, Fp, _, _, _, _ = _evaluated(d0, d1, x0, x1, method, tau + _DTAU, eps, work, cwork)
    inv = 1.0 / _DTAU
    Gp = _rows(work, _EVALUATED_ROWS, 1, n)  # ∂G/∂τ, with G = W ε + Jᵀ λ at the fixed (ε, λ)
    for k in range(n):
        gp = wp[k] * eps[k] + Jp[0, k] * lam[0] + Jp[1, k] * lam[1] + Jp[2, k] * lam[2]
        g = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
        Gp[k] = (gp - g) * inv
    for i in range(3):
        Fp[i] = (Fp[i] - F[i]) * inv
    R = _rows(work, _EVALUATED_ROWS + 1, 4, n).reshape((n, 4))
    eta = _rows(work, _EVALUATED_ROWS + 5, 3, n).reshape((n, 3))
    ok, _ = _kkt_solve(U, w, J, s1, s2, lam, Gp, Fp, R, eta, ve, vl)
    if not ok:
        return False
    for k in range(n):
        if not np.isfinite(ve[k]):
            return False
    return np.isfinite(vl[0]) and np.isfinite(vl[1]) and np.isfinite(vl[2])


@njit(cache=True, fastmath={"contract"})
def _end_tangent(d0, d1, x0, x1, method, tau, ve, vl, work, cwork):
    """:func:`_tangent` at an end, where ``ε = 0, λ = 0`` solve the problem: in closed form.

    There ``G = W ε + Jᵀ λ`` vanishes for every τ, so ``∂G/∂τ = 0``, and T = 0: the tangent is
    the least-norm ``ε' = −W⁻¹ Jᵀ μ``, ``(J W⁻¹ Jᵀ) μ = ∂F/∂τ``, ``λ' = μ``. ``∂F/∂τ`` is exact:
    ``Σ_k J_k δ'_k + Σ_k J^d_k d'_k`` with ``∂S/∂d_k = P_{k+1} X_d P_{k+1}⁻¹ S``,
    ``X_d = [[0, 1], [1, 0]] / 2`` (``L'(d) = L(d) X_d``), which as a pair is
    ``(i Im(b ā), (a² − b²) / 2)`` for ``P_{k+1} = (a, b)``. ``work`` (:data:`_END_TANGENT_ROWS`
    rows of n) and ``cwork`` are scratch.
    """
    n = d0.size
    zero = _rows(work, _EVALUATED_ROWS, 1, n)
    for k in range(n):
        zero[k] = 0.0
    d, w, J, _, _, pa, pb, s1, s2 = _evaluated(d0, d1, x0, x1, method, tau, zero, work, cwork)
    cs1 = np.conj(s1)
    cs2 = np.conj(s2)
    f0, f1, f2 = 0.0, 0.0, 0.0  # ∂F/∂τ and J W⁻¹ Jᵀ as scalars, so that they stay in registers
    k00, k01, k02, k11, k12, k22 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    for k in range(n):
        dd = d1[k] - d0[k]
        if method == 0:
            ddel = x1[k] - x0[k]
        else:
            x = (1.0 - tau) * x0[k] + tau * x1[k]
            ddel = 0.5 * (x1[k] - x0[k]) * (d[k - 1] + d[k]) + 0.5 * x * (d1[k - 1] - d0[k - 1] + dd)
        a = pa[k + 1]
        b = pb[k + 1]
        y1 = 1j * (b * np.conj(a)).imag
        y2 = 0.5 * (a * a - b * b)
        ds1 = y1 * s1 + y2 * cs2
        ds2 = y1 * s2 + y2 * cs1
        j0 = J[0, k]
        j1 = J[1, k]
        j2 = J[2, k]
        f0 += j0 * ddel + ds2.real * dd
        f1 += j1 * ddel + ds2.imag * dd
        f2 += j2 * ddel + ds1.imag * dd
        iw = 1.0 / w[k]
        k00 += j0 * j0 * iw
        k01 += j0 * j1 * iw
        k02 += j0 * j2 * iw
        k11 += j1 * j1 * iw
        k12 += j1 * j2 * iw
        k22 += j2 * j2 * iw
    ft = np.empty((3, 1))
    ft[0, 0] = f0
    ft[1, 0] = f1
    ft[2, 0] = f2
    K = np.empty((3, 3))
    K[0, 0] = k00
    K[0, 1] = k01
    K[1, 0] = k01
    K[0, 2] = k02
    K[2, 0] = k02
    K[1, 1] = k11
    K[1, 2] = k12
    K[2, 1] = k12
    K[2, 2] = k22
    mu, ok = _solve_small(K, ft)
    if not ok:
        return False
    for k in range(n):
        ve[k] = -(J[0, k] * mu[0, 0] + J[1, k] * mu[1, 0] + J[2, k] * mu[2, 0]) / w[k]
    for i in range(3):
        vl[i] = mu[i, 0]
    for k in range(n):
        if not np.isfinite(ve[k]):
            return False
    return True


@njit(cache=True, fastmath={"contract"})
def _leg(d0, d1, x0, x1, method, tau0, e0, l0, ve, vl, ae, al, t, eps, lam, maxit, check, beta, node, ve_out, vl_out,
         work, cwork):
    """From the branch point ``(ε, λ)`` = ``(e0, l0)`` of ``tau0`` with tangent ``(ve, vl)`` to t.

    Predictor ``(e0, l0) + h (ve, vl) + h²/2 (ae, al)`` with ``h = t − tau0`` (``(ae, al)``: the
    branch's second derivative estimated from the previous node, zero at the first), then the
    Newton corrector of :func:`_newton` solved to full accuracy, which must stay on the branch:
    contract, and move in all at most ``beta`` times the predicted change
    ``Σ_k |pred_k − e0_k|`` (plus :data:`_MOVE_FLOOR`), in the ℓ1 norm: the total turning
    changed, which is what moves the vertices and does not depend on n. A corrector that moves
    farther has found another KKT point (a cap on the landing point alone, with a longer way
    allowed, let the march cross a fold onto a minimum 0.07 away: held-out seed 2,
    jagged → jagged n = 1020, Alg. 2, t ≈ 0.0741). Where the second-order prediction fails, the
    tangent's alone is tried (near a fold the tangent changes by orders of magnitude between
    nodes and the difference quotient is no estimate of ε''), then the node itself. Writes
    ``eps, lam``; returns
    ``(status, iterations, closure residual, tangent)``; ``_FAR`` with the first-order prediction's
    ``max |F|`` when every prediction was beyond the corrector's reach. For a ``node`` that
    converged, the branch's tangent there is written into ``ve_out, vl_out`` (:func:`_tangent_at`,
    from the corrector's last evaluation) and ``tangent`` says whether it is regular; otherwise
    ``tangent`` is False and they are untouched. ``work`` (:data:`_LEG_ROWS` rows of n) and
    ``cwork`` (complex, ``4 n + 2``) are scratch (:func:`scratch`).
    """
    n = d0.size
    h = t - tau0
    curved = False
    for k in range(n):
        if ae[k] != 0.0:
            curved = True
            break
    d = _rows(work, 0, 1, n)
    delta = _rows(work, 1, 1, n)
    w = _rows(work, 2, 1, n)
    _problem(d0, d1, x0, x1, method, t, d, delta, w)
    pred = _rows(work, 3, 1, n)
    J = _rows(work, 4, 3, n).reshape((3, n))
    U = _rows(work, 7, 3, n).reshape((n, 3))
    F = np.empty(3)
    S = np.empty(2, dtype=np.complex128)
    rest = work[10 * n:]  # the corrector's, then the tangent's
    iters = 0
    rf = np.inf
    jump = _MOVE_FLOOR
    change = 0.0
    for attempt in range(2):
        if attempt == 0 and not curved:
            continue
        hh = 0.5 * h * h if attempt == 0 else 0.0
        change = 0.0
        for k in range(n):
            dk = h * ve[k] + hh * ae[k]
            pred[k] = e0[k] + dk
            eps[k] = pred[k]
            change += abs(dk)
        for i in range(3):
            lam[i] = l0[i] + h * vl[i] + hh * al[i]
        jump = max(beta * change, _MOVE_FLOOR)
        status, more, rf = _corrector(d, delta, w, eps, lam, maxit, node, check, jump, _NODE_TOL, _REACH, J, U, F, S,
                                      rest, cwork)
        iters += more
        if status == _OK:
            return status, iters, rf, node and _tangent_at(d0, d1, x0, x1, method, t, eps, lam, w, J, U, F, S[0], S[1],
                                                           ve_out, vl_out, rest, cwork)
    if status == _FAR:
        # a failed corrector costs as much as one that converges: the march shortens the step
        # without trying it (and without the node's own start point below)
        return _FAR, iters, rf, False
    if change <= _MOVE_FLOOR:
        return _FAILED, iters, rf, False
    # where ε(τ) bends hard (the tangent overshoots: star → heart at t = 1/4), the classical
    # predictor, the node itself, may still converge; the point it reaches must then lie as near
    # the tangent's prediction as the corrector from there may move (another KKT point reached
    # from the node, 0.4 from a held-out pair's branch at n = 1463, is refused)
    for k in range(n):
        eps[k] = e0[k]
    for i in range(3):
        lam[i] = l0[i]
    status, more, rf = _corrector(d, delta, w, eps, lam, maxit, node, check, (1.0 + beta) * change, _NODE_TOL, math.inf,
                                  J, U, F, S, rest, cwork)
    if status == _OK:
        off = 0.0
        for k in range(n):
            off += abs(eps[k] - pred[k])
        if off > jump:
            status = _FAILED
    if status != _OK:
        return status, iters + more, rf, False
    return status, iters + more, rf, node and _tangent_at(d0, d1, x0, x1, method, t, eps, lam, w, J, U, F, S[0], S[1],
                                                          ve_out, vl_out, rest, cwork)


#: largest closure residual ``max(|Re s2|, |Im s2|, |Im s1|)`` of a tangent prediction that a
#: corrector is tried from (measured on star → heart: correctors from predictions at 0.8–1.0
#: fail, from 0.2–0.45 converge in 4–5 iterations; ellipse → blob's legs start at ≤ 0.15)
_REACH = 0.75

#: a corrector may always move this far (Σ_k |Δε_k|, radians of total turning): the O(h²)
#: error of the tangent predictor where ε(τ) bends while its tangent is small (measured: other
#: KKT points the corrector must not reach lie 1–6 away in this norm)
_MOVE_FLOOR = 0.3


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
    turning : int or None
        Where the last resorts closed only a curve winding as neither end does (refused), its turning number.
    minimal : bool or None
        True where the corrector's inertia test confirmed a strict local minimum (a followed branch, the descent); else None.
    low : ndarray of float or None
        The double-double low part of a correction from ``core.descent.descend_extended`` (:mod:`core.extended`)."""

    correction: NDArray[np.float64]
    multipliers: NDArray[np.float64]
    lengths: NDArray[np.float64]
    angles: NDArray[np.float64]
    converged: bool
    iterations: int
    residual: float
    branch: float = float("nan")
    turning: int | None = None
    minimal: bool | None = None
    low: NDArray[np.float64] | None = None


def interpolate(d0, d1, x0, x1, method: int, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Interpolated lengths, exterior angles and objective weights at ``t`` (eqs. 6, 14–16)."""
    n = d0.size
    d = np.empty(n)
    delta = np.empty(n)
    w = np.empty(n)
    _problem(d0, d1, x0, x1, method, float(t), d, delta, w)
    return d, delta, w


#: largest n whose scratch is kept between solves (about 300 n bytes: 30 MB here)
_KEEP_SCRATCH_N = 100_000

_scratch_kept = threading.local()


def scratch(n: int) -> tuple[NDArray[np.float64], NDArray[np.complex128]]:
    """Work memory for the kernels of one n: ``(work, cwork)``, :data:`_SCRATCH_ROWS` rows of n floats and ``4 n + 2`` complex numbers.

    Kept per thread (up to n = :data:`_KEEP_SCRATCH_N`) and shared by every :class:`Path` made in that thread: the kernels
    use it only while they run and leave nothing in it between calls, and they hold the GIL (no ``nogil``), so no two of
    them ever run on one scratch at once. Memory allocated afresh in every kernel call cost more than the arithmetic at
    large n: glibc hands the freed megabytes back to the system and the next call faults them in again (a cold blend at
    n = 10,000: 2,522 page faults, 10 ms of system time in 33 ms)."""
    need_work = _SCRATCH_ROWS * n
    need_complex = _COMPLEX_ROWS * n + 2
    kept = getattr(_scratch_kept, "arrays", None)
    if kept is not None and kept[0].size >= need_work:
        return kept[0][:need_work], kept[1][:need_complex]
    arrays = (np.empty(need_work), np.empty(need_complex, dtype=np.complex128))
    if n <= _KEEP_SCRATCH_N:
        _scratch_kept.arrays = arrays
    return arrays


@njit(cache=True, fastmath={"contract"})
def _l1_norm(x):
    """``Σ_k |x_k|`` (compiled: numpy's two calls cost ten times this on a few hundred entries)."""
    total = 0.0
    for k in range(x.size):
        total += abs(x[k])
    return total


def end_turnings(d0, d1, x0, x1, method: int) -> tuple[int | None, int | None]:
    """Turning numbers of the source and the target, from their invariants (:func:`core.polygon.turning_from`)."""
    return (polygon.turning_from(d0, interpolate(d0, d1, x0, x1, method, 0.0)[1]),
            polygon.turning_from(d1, interpolate(d0, d1, x0, x1, method, 1.0)[1]))


def other_curve(ends: tuple[int | None, int | None], lengths, angles) -> int | None:
    """The turning number of the closed polygon ``(lengths, angles)`` where neither end has it, else None.

    A followed branch keeps its end's turning number (it is continuous along a family of closed
    polygons), but the last resorts of :meth:`Path.solve` (branches seeded by an SQP from ε = 0,
    the SQP itself, the branches followed past their folds without a guard) and SLSQP can land on
    a closed polygon that winds another number of times: on the held-out benchmark's seed 0
    (jagged → jagged, n = 1370, and star → jagged, n = 1564, Alg. 2) 28 of 1680 blends were such
    curves, winding −1, 0, 3 or 5 times between ends that wind once, and at hyperbolic radius 4–5
    several built-in pairs gave curves winding twice. Unknown (None) where a walk cannot be
    placed in the disc. (For a polygon closed only to double-double, :func:`another_turning`
    of :meth:`core.extended.Walk.turning`.)
    """
    if ends[0] is None or ends[1] is None:
        return None
    return another_turning(ends, polygon.turning_from(lengths, angles))


class _Branch:
    """One solution branch (from an end, or seeded in a gap), followed by continuation in τ.

    Nodes ``(τ_i, ε_i, λ_i)`` are tight KKT points, each with its tangent ``v_i``, a second
    derivative estimated from the previous node's tangent (zero at the first) and a trial step
    ``h_i``: the largest step whose predicted change of total turning ``h_i Σ_k |v_i,k|`` is at
    most :attr:`Path.CHANGE`, at most twice the last accepted step (once only after a rejected
    trial or a corrector of more than 4 iterations), and not past the far end. A march step from
    the last node tries ``h_i``, shortening it (by the prediction's residual where that is beyond
    reach, :attr:`Path.AIM`, else by half) until the corrector converges on the branch
    (:func:`_leg`) to a strict local minimum (the inertia check of :func:`_newton`); where the
    step falls below :attr:`Path.H_MIN` the branch ends (``stop``): a turning point (no solution beyond, the
    tangent blows up) or a saddle-node crossing (the reduced Hessian loses positivity). The
    march never looks at the t being asked for, so the nodes depend on the pair alone.
    """

    def __init__(self, path: "Path", end: float, seed=None, toward: float | None = None) -> None:
        """The branch from ``end`` (ε = 0 there), or from ``seed = (ε, λ)`` at τ = ``end`` toward ``toward``."""
        self.path = path
        self.end = end
        #: stands in for the tangent's out arrays on legs that are not to a node
        self._no_tangent = np.empty(0)
        self.far = (1.0 - end) if toward is None else toward
        self.sign = 1.0 if self.far > end else -1.0
        n = path.args[0].size
        ve, vl = np.empty(n), np.empty(3)
        if seed is None:
            e, l = np.zeros(n), np.zeros(3)
            ok = _end_tangent(*path.args, end, ve, vl, *path.scratch)
        else:
            e, l = seed
            ok = _tangent(*path.args, end, e, l, ve, vl)
        #: (τ, ε, λ, tangent ε', tangent λ', closure residual)
        self.nodes = [(end, e, l, ve, vl, 0.0)]
        #: second derivatives (ε'', λ'') at each node, from its tangent and the previous node's
        self.accel = [(np.zeros(n), np.zeros(3))]
        self.steps = [self._trial(ve, math.inf)]
        #: the τ at which the branch ends (its last node), the far end once reached, or None
        self.stop: float | None = None if ok else end
        #: Newton iterations spent marching (legs to asked-for times not counted: they depend on
        #: what was asked, and the march must not)
        self.work = 0
        #: whether the branch stopped at a cap on its nodes or work rather than at a fold
        self.capped = False

    def _trial(self, ve, limit: float) -> float:
        v1 = _l1_norm(ve)
        h = Path.CHANGE / v1 if v1 > 0.0 else math.inf
        return min(h, limit, abs(self.far - self.end), 1.0)

    def _march(self) -> None:
        """Add one node after the last (or set ``stop``)."""
        path = self.path
        tau, e0, l0, ve0, vl0, _ = self.nodes[-1]
        h = self.steps[-1]
        n = e0.size
        halved = False
        while True:
            rest = abs(self.far - tau)
            t_new = self.far if h >= rest else tau + self.sign * h
            h = min(h, rest)
            eps, lam = np.empty(n), np.empty(3)
            ve, vl = np.empty(n), np.empty(3)
            ae0, al0 = self.accel[-1]
            status, iters, rf, tangent = _leg(*path.args, tau, e0, l0, ve0, vl0, ae0, al0, t_new, eps, lam, path.maxit,
                                              path.check_saddle, path.beta, True, ve, vl, *path.scratch)
            path.work += int(iters)
            self.work += int(iters)
            if status == _OK:
                if tangent:
                    self.nodes.append((t_new, eps, lam, ve, vl, float(rf)))
                    dt = t_new - tau
                    self.accel.append(((ve - ve0) / dt, (vl - vl0) / dt))
                    # no growth right after a rejected trial: the same trial would be rejected again
                    grow = 2.0 if (iters <= 4 and not halved) else 1.0
                    self.steps.append(self._trial(ve, grow * h))
                    if t_new == self.far:
                        self.stop = self.far
                    return
            # a prediction beyond the corrector's reach: its residual grows like h², so shorten to
            # where it would be Path.AIM of the reach (by a factor between a quarter and 0.85)
            h *= min(0.85, max(0.25, math.sqrt(Path.AIM * _REACH / rf))) if status == _FAR else 0.5
            halved = True
            if h < Path.H_MIN or len(self.nodes) >= Path.MAX_NODES or self.work > Path.MAX_WORK:
                self.stop = tau
                self.capped = h >= Path.H_MIN  # stopped by a cap, not at a fold
                return

    def _leg(self, i: int, t: float):
        tau, e0, l0, ve, vl, _ = self.nodes[i]
        return self._leg_from(tau, e0, l0, ve, vl, *self.accel[i], t)

    def _leg_from(self, tau, e0, l0, ve, vl, ae, al, t: float):
        """The leg (not a node) from the branch point ``(e0, l0)`` of τ to t: ``(ok, ε, λ, residual)``."""
        path = self.path
        n = e0.size
        eps, lam = np.empty(n), np.empty(3)
        status, iters, rf, _ = _leg(*path.args, tau, e0, l0, ve, vl, ae, al, t, eps, lam, path.maxit, path.check_saddle,
                                    path.beta, False, self._no_tangent, self._no_tangent, *path.scratch)  # (not a node)
        path.work += int(iters)
        return status == _OK, eps, lam, float(rf)

    #: intermediate points :meth:`_legs` may place between a node and t
    SUB_LEGS = 4

    def _legs(self, i: int, t: float):
        """From node i to t by way of intermediate points, each halfway from the last to t.

        Where the branch bends hard between two nodes, the legs from both may fail even though
        the march passed between them (the corrector's move allowance grows with the step, the
        prediction's error faster): held-out seed 2, jagged → jagged, n = 1020, Alg. 2, failed
        in (0.9248, 0.9258) between nodes at 0.9225 and 0.9270, and the blend there jumped to
        another solution. Each intermediate point is solved like a node (with its tangent, the
        second derivative from the last point's); the rule depends on i and t only, so a cold
        solve and a warm one still agree. Nothing is kept.
        """
        path = self.path
        tau, e, l, ve, vl, _ = self.nodes[i]
        ae, al = self.accel[i]
        n = e.size
        for _ in range(self.SUB_LEGS):
            m = tau + 0.5 * (t - tau)
            eps, lam, ve_m, vl_m = np.empty(n), np.empty(3), np.empty(n), np.empty(3)
            status, iters, _, tangent = _leg(*path.args, tau, e, l, ve, vl, ae, al, m, eps, lam, path.maxit,
                                             path.check_saddle, path.beta, True, ve_m, vl_m, *path.scratch)
            path.work += int(iters)
            if status != _OK or not tangent:
                break
            ae, al = (ve_m - ve) / (m - tau), (vl_m - vl) / (m - tau)
            tau, e, l, ve, vl = m, eps, lam, ve_m, vl_m
            res = self._leg_from(tau, e, l, ve, vl, ae, al, t)
            if res[0]:
                return res
        return False, np.zeros(n), np.zeros(3), float("nan")

    def reach(self, t: float) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float]:
        """The branch at t: ``(ok, ε, λ, closure residual)``, from the first node whose trial step covers t.

        The same nodes and the same leg for a given t whatever was asked before, so a cold solve
        and a warm :class:`Path` agree exactly.
        """
        n = self.nodes[0][1].size
        i = 0
        tried = -1  # the last node whose leg to t failed (a march does not change that leg)
        while True:
            tau, e, l, _, _, rf = self.nodes[i]
            dist = (t - tau) * self.sign
            # at the start (ε = 0 solves it in exact arithmetic) Newton still removes the rounding
            # of the input's invariants, which near the rim is ~1e−8
            if 0.0 <= dist <= self.steps[i] and i != tried:
                tried = i
                res = self._leg(i, t)
                if res[0]:
                    return res
            if i + 1 < len(self.nodes):
                if dist > 0.0 and (self.nodes[i + 1][0] - t) * self.sign > 0.0:
                    # t lies before the next node, but the leg from node i did not converge on the
                    # branch: come back from node i + 1, else go from node i in shorter legs
                    res = self._leg(i + 1, t)
                    return res if res[0] else self._legs(i, t)
                i += 1
                continue
            if self.stop is not None or dist <= 0.0:
                return False, np.zeros(n), np.zeros(3), float("nan")
            self._march()

    def extent(self, t: float) -> float | None:
        """March until the nodes pass t; the τ where the branch stops before that, else None."""
        while (self.nodes[-1][0] - t) * self.sign < 0.0 and self.stop is None:
            self._march()
        if (self.nodes[-1][0] - t) * self.sign >= 0.0:
            return None
        return self.stop


class Path:
    """The solution branches of one source/target pair, followed by continuation in t.

    Each end (``t = 0`` or ``1``, where ``ε = 0`` is the exact solution) starts a branch
    (:class:`_Branch`): tangent predictor, steps controlled by the predicted change, a corrector
    that must stay on the branch, and the branch's end located at a fold (turning point or loss
    of the strict-minimum inertia) to within :attr:`H_MIN`. A branch's nodes depend on the pair
    only, never on the t asked for, and a t is reached by one leg from a node, so a cold solve
    and a :class:`Path` that has already solved other times (the :class:`~core.blend.Blender`) do
    the very same computation for t, and along one branch the vertices are a continuous function
    of t. Solved nodes are kept.
    """

    #: largest predicted change ``h Σ_k |dε_k/dτ|`` of one step (radians of total turning)
    CHANGE = 2.5

    #: a corrector may move at most this fraction of the predicted change (and always
    #: :data:`_MOVE_FLOOR`)
    BETA = 0.5

    #: a step whose prediction is beyond the corrector's reach is shortened to where the prediction's
    #: closure residual would be this fraction of the reach
    AIM = 0.4

    #: smallest step: a branch that cannot advance by this much ends there (a fold)
    H_MIN = 2e-7

    #: at most this many nodes, and Newton iterations of marching, per branch
    MAX_NODES = 400
    MAX_WORK = 4000

    #: gaps between folds are filled by seeded branches at most this many levels deep
    MAX_SEEDS = 3

    #: from each end, at most this many branches found in a row around folds (:func:`around_fold`)
    MAX_AROUND = 8

    def __init__(self, d0, d1, x0, x1, method: int, maxit: int = 10, check_saddle: bool = True,
                 beta: float | None = None, grow=None, descend=None, shoot=None, extend=None) -> None:
        self.args = (
            np.ascontiguousarray(d0, dtype=np.float64),
            np.ascontiguousarray(d1, dtype=np.float64),
            np.ascontiguousarray(x0, dtype=np.float64),
            np.ascontiguousarray(x1, dtype=np.float64),
            int(method),
        )
        self.maxit = int(maxit)
        #: the kernels' scratch (:func:`scratch`)
        self.scratch = scratch(self.args[0].size)
        #: refuse saddles (docs/solver.md §7); False only for the last-resort path of :meth:`solve`
        self.check_saddle = bool(check_saddle)
        #: the corrector's move allowance (:attr:`BETA`; the last-resort path has no guard)
        self.beta = self.BETA if beta is None else float(beta)
        self._free: Path | None = None
        #: Newton iterations spent so far (nodes and legs)
        self.work = 0
        self._branches: dict[float, _Branch] = {}
        #: the gap between the two ends' folds, and its middle branches (see :meth:`_middle`)
        self._mids: list | None = None
        self._turning: tuple[int | None, int | None] | None = None
        #: the last resorts t -> (ok, ε, λ, residual, iterations) (``core.growth.Growth``, then ``core.shooting.Shooting``) or None
        self.grow, self.shoot = grow, shoot
        self.descend, self.extend = descend, extend  # core.descent.descend and descend_extended, or None

    @property
    def turning(self) -> tuple[int | None, int | None]:
        """Turning numbers of the two ends (:func:`end_turnings`; computed on first use)."""
        if self._turning is None:
            self._turning = end_turnings(*self.args)
        return self._turning

    def branch(self, end: float) -> _Branch:
        """The branch from ``end`` (0.0 or 1.0), created on first use."""
        if end not in self._branches:
            self._branches[end] = _Branch(self, end)
        return self._branches[end]

    def along(self, end: float, t: float) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float]:
        """Follow the branch from ``end`` to ``t``: ``(ok, eps, lam, closure residual)``."""
        return self.branch(end).reach(float(t))

    def _strict_minimum(self, tau: float, e, l):
        """Polish a gap's seed ``(e, l)`` of τ in place: ``(strict minimum by the corrector's test, d, δ)``."""
        d, delta, w = interpolate(*self.args, tau)
        status, iters, _ = _newton(d, delta, w, e, l, max(self.maxit, 20), False, self.check_saddle, math.inf, _LOOSE,
                                   math.inf)
        self.work += int(iters)
        return status == _OK, d, delta

    def _seeded(self, lo: float, hi: float, depth: int, out: list) -> None:
        """Fill ``(lo, hi)``, a gap no branch covers, with branches seeded at its middle (see :meth:`_middle`)."""
        if not hi - lo > 2.0 * self.H_MIN or depth > self.MAX_SEEDS:
            return
        tm = 0.5 * (lo + hi)
        ok, eps, lam, _, iters = _from_zero(*self.args, tm, self.maxit)
        self.work += iters
        if not ok:
            return
        e, l = eps.copy(), lam.copy()
        strict, d, delta = self._strict_minimum(tm, e, l)
        if not strict:
            return
        down = _Branch(self, tm, (e, l), lo)
        up = _Branch(self, tm, (e.copy(), l.copy()), hi)
        s_lo = down.extent(lo)
        s_hi = up.extent(hi)
        s_lo = lo if s_lo is None else s_lo
        s_hi = hi if s_hi is None else s_hi
        # a branch keeps its seed's turning number: one seeded on another curve serves nothing,
        # but where it ends still bounds the gaps seeded next
        if other_curve(self.turning, d, delta + e) is None:
            out.append((s_lo, tm, down))
            out.append((tm, s_hi, up))
        self._seeded(lo, s_lo, depth + 1, out)
        self._seeded(s_hi, hi, depth + 1, out)

    def _around(self, lo: float, hi: float, out: list) -> tuple[float, float]:
        """Fill the gap ``(lo, hi)`` between the ends' folds from its edges, around the folds.

        From the branch that ends at ``lo`` (the one from 0), :func:`around_fold` follows
        the family of KKT points past its fold, along the saddles, to the next strict minimum
        beyond a second turning point; that point, confirmed by the corrector's own strict-minimum
        test and winding as the ends do, starts a branch toward ``hi`` (and back to ``lo`` if it
        lies beyond it), which serves the gap from ``lo`` to where it ends; from there the same
        again, at most :attr:`MAX_AROUND` times. Then the same from the branch that ends at ``hi``
        (the one from 1) toward ``lo``. Appends ``(lo, hi, branch)`` entries to ``out``; returns
        the gap that is left.
        """
        for end in (0.0, 1.0):
            b = self.branch(end)
            for _ in range(self.MAX_AROUND):
                if not hi - lo > 2.0 * self.H_MIN or b.stop is None or b.capped:
                    break
                tau, e, l, ve, vl, _ = b.nodes[-1]
                point, work = around_fold(self.args, (tau, e, l, ve, vl), b.sign)
                self.work += work
                if point is None:
                    break
                ts, es, ls = point
                strict, d, delta = self._strict_minimum(ts, es, ls)
                if not strict or other_curve(self.turning, d, delta + es) is not None:
                    break
                edge, toward = (lo, hi) if end == 0.0 else (hi, lo)
                if (ts - edge) * b.sign > 0.0:  # the minimum was found beyond the edge: serve back to it
                    back = _Branch(self, ts, (es.copy(), ls.copy()), edge)
                    if back.extent(edge) is not None:
                        break
                    out.append((min(edge, ts), max(edge, ts), back))
                nb = _Branch(self, ts, (es, ls), toward)
                s = nb.extent(toward)
                s = toward if s is None else s
                # a branch that ends short of the edge serves nothing, but around its own fold
                # the march goes on
                if end == 0.0 and s - max(edge, ts) > self.H_MIN:
                    out.append((max(edge, ts), s, nb))
                    lo = s
                elif end == 1.0 and min(edge, ts) - s > self.H_MIN:
                    out.append((s, min(edge, ts), nb))
                    hi = s
                b = nb
        return lo, hi

    def _middle(self) -> list:
        """Branches of minima in the gap that neither end's branch covers: ``[(lo, hi, branch)]``.

        Where the branch from 0 ends at f0 and the one from 1 at f1 > f0, the gap is first filled
        from its edges by the branches of minima found around their folds (:meth:`_around`). What
        is left, ``(g0, g1)``, is seeded by an SQP from ε = 0 (:func:`_from_zero`) at
        ``(g0 + g1) / 2``: a branch followed by the same continuation toward both sides; where
        those end short of g0 or g1, the gaps left are seeded the same way (at most
        :attr:`MAX_SEEDS` deep). The gap is then served by a few continuous families that jump
        only where one ends (all listed in :meth:`folds`). Computed once, as a whole.
        """
        if self._mids is None:
            self._mids = []
            f0 = self.branch(0.0).extent(1.0)
            f1 = self.branch(1.0).extent(0.0)
            if f0 is not None and f1 is not None and f0 < f1:
                if self.check_saddle:  # (the last-resort path follows its branches through saddles anyway)
                    f0, f1 = self._around(f0, f1, self._mids)
                self._seeded(f0, f1, 0, self._mids)
        return self._mids

    def solve(self, t: float) -> ClosureResult:
        """Close the blend at ``t``: the branch from the nearer end, else from the farther one,
        else the middle branch of the gap between their folds (:meth:`_middle`), else an SQP
        started at ε = 0 (:func:`_from_zero`), else the branches followed past their folds without
        the saddle test, else :attr:`grow`, else :attr:`shoot` (``branch`` NaN for the last five; a saddle from
        the last four taken down to a strict minimum by :attr:`descend`, ``core.descent``). A closed polygon from one of
        those whose turning number neither end has is another curve and is refused (the result's ``turning`` says
        how it winds, where nothing else closed)."""
        d, delta, w = interpolate(*self.args, t)
        work = self.work
        for end in ((0.0, 1.0) if t <= 0.5 else (1.0, 0.0)):
            ok, eps, lam, rf = self.along(end, t)
            if ok:
                return ClosureResult(eps, lam, d, delta, True, self.work - work, rf, end, minimal=True)
        for lo, hi, b in self._middle():
            if lo <= t <= hi:
                ok, eps, lam, rf = b.reach(t)
                if ok:
                    return ClosureResult(eps, lam, d, delta, True, self.work - work, rf, minimal=True)
        ok, eps, lam, rf, iters = _from_zero(*self.args, float(t), self.maxit)
        self.work += iters
        wrong = other_curve(self.turning, d, delta + eps) if ok else None
        if wrong is not None:
            ok = False
        if not ok and self.check_saddle:
            # last resort: the branches followed without the saddle test and without the guard
            # on the corrector's move (past their folds, onto whatever KKT point Newton reaches):
            # a closed saddle or a point of another branch beats a BlendError
            if self._free is None:
                self._free = Path(*self.args, maxit=self.maxit, check_saddle=False, beta=math.inf)
            before = self._free.work
            res = self._free.solve(t)
            self.work += self._free.work - before
            other = other_curve(self.turning, d, delta + res.correction) if res.converged else res.turning
            if res.converged and other is None:
                return _last_resort(self, d, delta, w, res.correction, res.multipliers, True, work, res.residual)
            wrong = other if wrong is None else wrong
            for resort in (r for r in (self.grow, self.shoot) if r is not None):  # core.growth, core.shooting
                ok_r, e_r, l_r, rf_r, iters = resort(float(t))
                self.work += iters
                other = other_curve(self.turning, d, delta + e_r) if ok_r else None
                if ok_r and other is None:
                    return _last_resort(self, d, delta, w, e_r, l_r, True, work, rf_r)
                wrong = other if wrong is None else wrong
        return _last_resort(self, d, delta, w, eps, lam, ok, work, rf, wrong)

    def folds(self, tol: float = 1e-6) -> tuple[float, ...]:
        """The times at which :meth:`solve` switches from one end's branch to the other's.

        Both branches reach t = 1/2: none if they meet there (``max |Δε| <= tol``: one branch
        joins the ends), else ``(0.5,)``. One branch ends at a fold f short of 1/2: ``(f,)``, the
        other branch serving the times beyond f, if it reaches back to f; where it ends too
        (at g), both ends ``(f, g)``: between them no branch of minima exists and the SQP from
        ε = 0 is used.
        """
        ok, sols = {}, {}
        for end in (0.0, 1.0):
            ok[end], sols[end], _, _ = self.along(end, 0.5)
        if ok[0.0] and ok[1.0]:
            gap = float(np.max(np.abs(sols[0.0] - sols[1.0])))
            return () if gap <= tol else (0.5,)
        out = []
        for end in (0.0, 1.0):
            if not ok[end]:
                b = self.branch(end)
                f = b.stop if b.stop is not None else 0.5
                out.append(f)
                g = self.branch(1.0 - end).extent(f)
                if g is not None:
                    out.append(g)
        for lo, hi, b in self._middle():
            # the seeded branches serve the gap; where each ends is a switch too (not its seed)
            out.append(lo if b.sign < 0.0 else hi)
        return tuple(sorted(set(out)))


def _from_zero(d0, d1, x0, x1, method: int, t: float, maxit: int = 10, iterations: int = 60):
    """An SQP started at ε = 0, globalised by backtracking: the fallback where no branch reaches ``t``.

    Least-norm Gauss–Newton steps ``ε⁺ = −W⁻¹ Jᵀ μ``, ``(J W⁻¹ Jᵀ) μ = F − J ε`` (the rows of
    ``Re s2, Im s2`` divided by the size σ), halved until the closure residual decreases, then a
    Newton polish on the KKT system with the exact Hessian (which may end in a saddle: no
    second-order test here, this is the last resort). Returns
    ``(ok, eps, lam, residual, iterations)``; the residual is never NaN (``inf`` if nothing finite
    was reached).
    """
    d, delta, w = np.empty(d0.size), np.empty(d0.size), np.empty(d0.size)
    _problem(d0, d1, x0, x1, method, t, d, delta, w)
    n = d.size
    evaluate, row = scaled_closure(d, delta)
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
    status, iters, rf = _newton(d, delta, w, e2, l2, max(maxit, 20), False, True, math.inf, _LOOSE, math.inf)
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
    grow=None, descend=None, shoot=None, extend=None,
) -> ClosureResult:
    """Solve eqs. 21–22 at time ``t``, cold (see :class:`Path`; ``grow``, ``shoot``, ``descend`` and ``extend``
    are its last resorts).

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
    return Path(d0, d1, x0, x1, method, maxit, grow=grow, descend=descend, shoot=shoot, extend=extend).solve(float(t))


# --- around a fold: from where a branch of minima ends, along the saddles beyond it, to the next branch of minima.
#
# A branch of the closing problem (:class:`Path`) ends at a fold: a turning point in
# τ, where the family of KKT points ``(ε(τ), λ(τ))`` turns back and goes on as saddles (the reduced
# Hessian has one negative eigenvalue). Continuation in τ cannot pass it, but the family itself goes
# on, and on jagged inputs blended by curvature (Algorithm 2) it often turns forward again at a
# second fold, where it becomes a strict minimum once more: an S in the (τ, ε) plane. That second
# branch of minima can cover the gap between the two ends' folds where an SQP from ε = 0 finds
# nothing (docs/solver.md §7).
#
# :func:`around_fold` follows the family past the fold by **pseudo-arclength continuation**: the unknowns
# are ``x = (ε, λ, τ)``, each step predicts along the unit tangent ``a`` of the family and corrects
# by Newton on ``G(ε, λ; τ) = 0`` (the KKT conditions) together with ``aᵀ (x − x_pred) = 0``, whose
# Jacobian stays regular at a turning point. Each Newton step is solved by bordering with two
# solves of the KKT matrix K (which is singular only at the fold itself):
# ``y₁ = −K⁻¹ G`` and ``y₂ = −K⁻¹ ∂G/∂τ``, then ``Δτ`` from the arclength row and
# ``Δ(ε, λ) = y₁ + Δτ y₂`` (:func:`_arc_parts` gives both). The tangent at a point is ``(y₂, 1)``
# normalised, oriented along the previous one. The metric measures ε in radians, λ relative to its
# size at the start and τ as it is.
#
# The march stops at the first point past a second turning point whose KKT matrix has the inertia
# of a strict minimum (the sign test of :func:`_kkt_solve`); the solver then confirms it
# with its own corrector and follows it by ordinary continuation in τ. The saddles on the way are
# never returned: only the branch of minima found beyond them serves a t.

#: The first march around a fold in a fresh install compiles :func:`_arc_parts` (about 8 s of CPU
#: on the 2-core build machine, after the solver's): said once on stderr.
FOLD_NOTICE = compiling.Notice("the fold continuation", "5-15 s", lambda: _arc_parts)

#: at most this many arclength steps around one fold
ARC_STEPS = 300

#: a Newton correction of an arclength step may move any ε_k at most this far (radians): the
#: corrector must stay on the family it started on
ARC_MOVE = 0.1

#: largest and smallest arclength step (in the metric described above)
ARC_DS_MAX = 0.5
ARC_DS_MIN = 1e-9

#: closure residual and stationarity (radians) to which the points of the march are solved
ARC_TOL = 1e-9

#: no march from a fold where ``max_k |P_k|²`` exceeds this: on the curves of hyperbolic radius
#: 4–5 of ``tiler bench core --robust --large`` (3e3–1.2e4 at their folds) the marches found no
#: branch of minima and cost up to 27 s a pair (dense KKT solves), where held-out pairs of
#: ordinary size, whose marches do find them, read 1–26
ARC_CMAX = 1e3


@njit(cache=True, fastmath={"contract"})
def _arc_parts(d0, d1, x0, x1, method, tau, eps, lam, y1e, y1l, y2e, y2l):
    """At ``(ε, λ)`` of τ: the Newton step ``y₁ = −K⁻¹ (G, F)`` at fixed τ and ``y₂ = −K⁻¹ ∂(G, F)/∂τ``.

    Writes ``y1e, y1l, y2e, y2l``; returns ``(ok, closure residual, stationarity, curv, cmax)`` with
    the residuals of :func:`_residuals`, ``curv`` the inertia sign of :func:`_kkt_solve` (positive
    at a strict local minimum) and ``cmax = max_k |P_k|²`` (the scale of rounding in S).
    """
    n = d0.size
    base = _EVALUATED_ROWS + _TANGENT_ROWS
    work = np.empty((base + 8) * n)
    cwork = np.empty(_COMPLEX_ROWS * n + 2, dtype=np.complex128)
    d, w, J, U, F, _, _, s1, s2 = _evaluated(d0, d1, x0, x1, method, tau, eps, work, cwork)
    sigma = min(1.0, np.sum(d))
    rf, rg = _residuals(F, J, w, eps, lam, sigma)
    cmax = 1.0
    for k in range(n):
        if 2.0 * U[k, 0] > cmax:  # (U[k, 0] is half of |P_k|²)
            cmax = 2.0 * U[k, 0]
    G = work[base * n:(base + 1) * n]
    for k in range(n):
        G[k] = w[k] * eps[k] + J[0, k] * lam[0] + J[1, k] * lam[1] + J[2, k] * lam[2]
    R = work[(base + 1) * n:(base + 5) * n].reshape((n, 4))
    eta = work[(base + 5) * n:(base + 8) * n].reshape((n, 3))
    ok, curv = _kkt_solve(U, w, J, s1, s2, lam, G, F, R, eta, y1e, y1l)
    if not ok:
        return False, rf, rg, 0.0, cmax
    ok = _tangent_at(d0, d1, x0, x1, method, tau, eps, lam, w, J, U, F, s1, s2, y2e, y2l,
                     work[_EVALUATED_ROWS * n:base * n], cwork)
    return ok and np.isfinite(rf) and np.isfinite(rg), rf, rg, curv, cmax


def _unit(ve: NDArray[np.float64], vl: NDArray[np.float64], vt: float, scale: float) -> NDArray[np.float64]:
    """``(ve, vl, vt)`` as one vector of unit length in the metric (λ divided by ``scale``)."""
    v = np.concatenate([ve, vl, [vt]])
    norm = math.sqrt(float(ve @ ve) + float(vl @ vl) / scale**2 + vt * vt)
    return v / norm


def around_fold(args: tuple, start: tuple[float, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                     NDArray[np.float64]], sign: float, steps: int = ARC_STEPS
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
        the march stalls, ``steps`` run out, or the walk at the start is too large to be worth it
        (``max_k |P_k|² > ARC_CMAX``).
    work : int
        KKT solves spent (two per Newton step).
    """
    FOLD_NOTICE()
    tau, e, l, ve, vl = start
    n = e.size
    scale = max(1.0, float(np.max(np.abs(l))))
    metric = np.concatenate([np.ones(n), np.full(3, 1.0 / scale**2), [1.0]])
    a = _unit(ve * sign, vl * sign, sign, scale)  # forward, past the branch's end
    x = np.concatenate([e, l, [tau]])
    y1e, y1l, y2e, y2l = np.empty(n), np.empty(3), np.empty(n), np.empty(3)
    if _arc_parts(*args, float(tau), e, l, y1e, y1l, y2e, y2l)[4] > ARC_CMAX:
        return None, 2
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
            good, rf, rg, curv, cmax = _arc_parts(*args, float(y[-1]), y[:n], y[n:n + 3], y1e, y1l, y2e, y2l)
            work += 2
            if not good:
                break
            # (as the corrector: rounding in S grows with max_k |P_k|², ask no more than it allows)
            tol = max(ARC_TOL, min(1e-14 + 2e-15 * math.sqrt(n) * cmax, _TOL_CAP))
            if rf <= tol and rg <= tol:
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
            if not math.isfinite(moved) or moved > ARC_MOVE:
                break
            y[:n] += step_e
            y[n:n + 3] += y1l + dt * y2l
            y[-1] += dt
        if not ok or not 0.0 <= y[-1] <= 1.0:
            if ok:  # the family leaves the blend's interval: nothing beyond serves a t
                return None, work
            ds *= 0.5
            if ds < ARC_DS_MIN:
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
            ds = min(ds * 1.5, ARC_DS_MAX)
    return None, work


def scaled_closure(d: NDArray[np.float64], delta: NDArray[np.float64]):
    """The closure conditions at lengths ``d`` and angles ``δ + ε`` as least-norm steps use them.

    Returns ``(evaluate, row)``: ``evaluate(ε)`` gives ``(F, J, max_k |P_k|²)`` with the rows of
    ``Re s2, Im s2`` divided by the size ``σ = min(1, Σ d)`` (``row`` holds the factors), fresh
    arrays each call from work arrays allocated once here (the SQP from ε = 0, :func:`_from_zero`,
    and :func:`pull_back`).
    """
    n = d.size
    ch, sh = np.cosh(0.5 * d), np.sinh(0.5 * d)
    J, U, F = np.empty((3, n)), np.empty((n, 3)), np.empty(3)
    theta, pa, pb = np.empty(n), np.empty(n + 1, dtype=np.complex128), np.empty(n + 1, dtype=np.complex128)
    ma, mb = np.empty(n, dtype=np.complex128), np.empty(n, dtype=np.complex128)
    sigma = min(1.0, float(np.sum(d)))
    row = np.array([1.0 / sigma, 1.0 / sigma, 1.0])

    def evaluate(e: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        _, _, cmax = _evaluate(ch, sh, delta, e, theta, pa, pb, ma, mb, J, U, F)
        return F * row, J * row[:, None], cmax

    return evaluate, row


def _last_resort(path: Path, d, delta, w, eps, lam, ok: bool, work: int, rf: float, turning: int | None = None) -> ClosureResult:
    """The result of one of :meth:`Path.solve`'s last resorts: where it closed the polygon at a saddle
    and ``path.descend`` reaches a strict minimum from there that winds as the ends do, that minimum;
    else, where ``path.extend`` reaches one from the closed polygon in double-double, that one."""
    minimal, low = None, None
    if ok and path.descend is not None:
        down, e, l, r, iterations = path.descend(d, delta, w, eps)
        path.work += iterations
        if down and other_curve(path.turning, d, delta + e) is None:
            eps, lam, rf, minimal = e, l, r, True  # the descent ends where the corrector confirms a strict minimum
    if ok and minimal is None and path.extend is not None:
        down, hi, lo, l, r, steps = path.extend(d, delta, w, eps)
        path.work += steps
        if down and another_turning(path.turning, extended.Walk(d, delta).turning(hi, lo)) is None:
            minimal = True
            if np.max(np.abs(hi - eps)) > 1e-12 * (1.0 + np.max(np.abs(eps))):  # else ε was one already
                eps, lam, rf, low = hi, l, r, lo
        elif steps > 0:
            minimal = False  # closed in double-double, and the descent from it did not stop there
    return ClosureResult(eps, lam, d, delta, ok, path.work - work, rf, turning=turning, minimal=minimal, low=low)


#: least-norm Gauss–Newton steps allowed to :func:`pull_back`
PULL_BACK_STEPS = 30


def pull_back(d, delta, w, e: NDArray[np.float64]) -> NDArray[np.float64]:
    """``ε`` pulled back onto the closed polygons: least-norm Gauss–Newton steps
    ``Δε = −W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹F`` on the closure conditions (scaled as for the SQP from ε = 0,
    :func:`scaled_closure`), each halved until the residual decreases, at most
    :data:`PULL_BACK_STEPS` (growth's predictions, ``core.growth``; the descent, ``core.descent``)."""
    evaluate, _ = scaled_closure(d, delta)
    f, jac, _ = evaluate(e)
    r = float(np.max(np.abs(f)))
    for _ in range(PULL_BACK_STEPS):
        if not np.isfinite(r) or r < 1e-12:
            break
        try:
            step = -((jac.T @ np.linalg.solve((jac / w) @ jac.T, f)) / w)
        except np.linalg.LinAlgError:
            break
        a = 1.0
        while a > 1e-4:
            f2, jac2, _ = evaluate(e + a * step)
            r2 = float(np.max(np.abs(f2)))
            if np.isfinite(r2) and r2 < (1.0 - 1e-4 * a) * r:
                break
            a *= 0.5
        if a <= 1e-4:
            break
        e, f, jac, r = e + a * step, f2, jac2, r2
    return e


def closed_tol(n: int, cmax: float) -> float:
    """The corrector's rounding allowance for the closure residual of an n-gon whose walk reaches
    ``cmax = max_k |P_k|²`` (the same formula is written inline in the numba kernels)."""
    return min(1e-14 + 2e-15 * math.sqrt(n) * cmax, _TOL_CAP)


def another_turning(ends: tuple[int | None, int | None], m: int | None) -> int | None:
    """The turning number m where it is known and neither end has it, else None (see :func:`other_curve`)."""
    if ends[0] is None or ends[1] is None or m is None:
        return None
    return m if m not in ends else None

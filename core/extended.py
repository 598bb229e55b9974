"""The walk of the closing problem in double-double precision (about 32 significant digits).

On curves of large hyperbolic size the smallest correction can lie where the walk's prefix
products reach ``max_k |P_k|² ~ 1e12`` (vertices some 28 from the start vertex): there the
float64 walk of :mod:`core.polygon` loses about 12 of its 16 digits in the part of the walk that
comes back from far out, so its closure residual, Jacobian and second derivatives are noise at
the level a descent needs (docs/solver.md §8). This module walks the same polygon with every
product in *double-double* arithmetic — a number is an unevaluated sum ``hi + lo`` of two float64
numbers, added and multiplied with the error-free transformations of Knuth (two-sum) and Dekker
(two-product by splitting) — and returns what the descent of :func:`core.descent.descend_extended`
needs: the closure residual, its Jacobian (in double-double), the gradient of the Lagrangian
and its Hessian, each rounded once from double-double, and the prefix products from which
:mod:`core.blend` places the vertices. The gradient of the Lagrangian ``W ε + Jᵀ λ`` is where the
first order needs more than float64: near a minimum far out, ``Jᵀ λ`` cancels ``W ε`` from terms
some 1e13 times larger, so float64's J and λ alone misread it by up to 0.3 of ``|W ε|``.

Conventions as in :mod:`core.closure`: ``M_k = R(θ_k) L(d_k)`` with ``θ_k = δ_k + ε_k``,
``P_k = M_0 … M_{k−1}`` stored as first rows ``(a_k, b_k)``, ``S = P_n``, closure conditions
``Re s2 = Im s2 = Im s1 = 0``. The correction is carried as ``ε = hi + lo`` (two float64 arrays).
The rotation ``R(δ_k)`` of the uncorrected angle is taken from float64's ``cos, sin`` of ``δ_k / 2``
(a fixed perturbation of the problem of one rounding, the same at every call), and ``R(ε_k)`` by a
Taylor series in double-double, so the walk is a smooth function of ε to double-double
precision. Lengths enter as float64 ``cosh, sinh`` of ``d_k / 2``: the factors' determinant is
then 1 only to one rounding, which scales ``S`` by ``1 + O(n 1e−16)`` and leaves the three
closure conditions (homogeneous in S) and the vertices (Möbius maps) as they are.

The kernels are compiled without fast-math: reassociation or contraction into fused
multiply-adds would break the error-free transformations.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from core import polygon

__all__ = ["Evaluation", "Walk", "add_into", "lagrangian_gradient"]

#: Dekker's splitting constant 2^27 + 1
SPLITTER = 134217729.0


@njit(cache=True, inline="always")
def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@njit(cache=True, inline="always")
def _two_prod(a, b):
    p = a * b
    t = SPLITTER * a
    ah = t - (t - a)
    al = a - ah
    t = SPLITTER * b
    bh = t - (t - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@njit(cache=True, inline="always")
def _add(ah, al, bh, bl):
    s, e = _two_sum(ah, bh)
    t, f = _two_sum(al, bl)
    e += t
    h = s + e
    e = e - (h - s) + f
    s = h + e
    return s, e - (s - h)


@njit(cache=True, inline="always")
def _mul(ah, al, bh, bl):
    p, e = _two_prod(ah, bh)
    e += ah * bl + al * bh
    h = p + e
    return h, e - (h - p)


@njit(cache=True, inline="always")
def _scale(ah, al, b):
    """``(ah + al) · b`` for a float64 b."""
    p, e = _two_prod(ah, b)
    e += al * b
    h = p + e
    return h, e - (h - p)


@njit(cache=True, inline="always")
def _combine(xh, xl, a, yh, yl, b):
    """``a (xh + xl) + b (yh + yl)`` for float64 ``a, b`` (two scalings and one sum)."""
    p, pl = _scale(xh, xl, a)
    q, ql = _scale(yh, yl, b)
    return _add(p, pl, q, ql)


@njit(cache=True, inline="always")
def _div(ah, al, b):
    """``(ah + al) / b`` for a float64 b (one correction of the float64 quotient)."""
    q = ah / b
    p, e = _two_prod(q, b)
    r = ((ah - p) - e + al) / b
    h = q + r
    return h, r - (h - q)


@njit(cache=True, inline="always")
def _cmul(xr, xrl, xi, xil, yr, yrl, yi, yil):
    """Complex double-double product ``x · y``."""
    p, pl = _mul(xr, xrl, yr, yrl)
    q, ql = _mul(xi, xil, yi, yil)
    rr, rl = _add(p, pl, -q, -ql)
    p, pl = _mul(xr, xrl, yi, yil)
    q, ql = _mul(xi, xil, yr, yrl)
    ii, il = _add(p, pl, q, ql)
    return rr, rl, ii, il


@njit(cache=True, inline="always")
def _half_turn(eh, el):
    """``(cos(ε/2), sin(ε/2))`` in double-double for ``ε = eh + el`` (Taylor series; |ε| < 8)."""
    xh, xl = _scale(eh, el, 0.5)
    x2h, x2l = _mul(xh, xl, xh, xl)
    # cos: Σ (−x²)^k / (2k)!, sin: x Σ (−x²)^k / (2k+1)!
    ch, cl = 1.0, 0.0
    sh, sl = xh, xl
    th, tl = 1.0, 0.0  # (−x²)^k / (2k)!
    uh, ul = xh, xl  # x (−x²)^k / (2k+1)!
    for k in range(1, 40):
        th, tl = _mul(th, tl, -x2h, -x2l)
        th, tl = _div(th, tl, (2.0 * k - 1.0) * (2.0 * k))
        uh, ul = _mul(uh, ul, -x2h, -x2l)
        uh, ul = _div(uh, ul, (2.0 * k) * (2.0 * k + 1.0))
        ch, cl = _add(ch, cl, th, tl)
        sh, sl = _add(sh, sl, uh, ul)
        if abs(th) < 1e-36 and abs(uh) < 1e-36:
            break
    return ch, cl, sh, sl


@njit(cache=True)
def _walk(cd, sd, ch, sh, eh, el, pa, pb, parts):
    """Prefix products in double-double; ``pa, pb`` (n + 1, complex) receive them rounded and
    ``parts`` (n + 1, 8) their double-double parts ``(Re a, lo, Im a, lo, Re b, lo, Im b, lo)``.

    ``cd, sd`` are ``cos, sin`` of ``δ_k / 2``, ``ch, sh`` ``cosh, sinh`` of ``d_k / 2``; the last
    row of ``parts`` is ``S``'s first row ``(s1, s2)``.
    """
    n = cd.size
    ar, arl, ai, ail = 1.0, 0.0, 0.0, 0.0
    br, brl, bi, bil = 0.0, 0.0, 0.0, 0.0
    pa[0] = 1.0 + 0.0j
    pb[0] = 0.0j
    parts[0, :] = 0.0
    parts[0, 0] = 1.0
    for k in range(n):
        c, cl, s, sl = _half_turn(eh[k], el[k])
        # r = e^{iθ_k/2} = e^{iδ_k/2} e^{iε_k/2}
        rr, rrl, ri, ril = _cmul(cd[k], 0.0, sd[k], 0.0, c, cl, s, sl)
        # a' = ch (a r) + sh (b r̄),  b' = sh (a r) + ch (b r̄)
        xr, xrl, xi, xil = _cmul(ar, arl, ai, ail, rr, rrl, ri, ril)
        yr, yrl, yi, yil = _cmul(br, brl, bi, bil, rr, rrl, -ri, -ril)
        ar, arl = _combine(xr, xrl, ch[k], yr, yrl, sh[k])
        ai, ail = _combine(xi, xil, ch[k], yi, yil, sh[k])
        br, brl = _combine(xr, xrl, sh[k], yr, yrl, ch[k])
        bi, bil = _combine(xi, xil, sh[k], yi, yil, ch[k])
        pa[k + 1] = complex(ar + arl, ai + ail)
        pb[k + 1] = complex(br + brl, bi + bil)
        parts[k + 1, 0], parts[k + 1, 1], parts[k + 1, 2], parts[k + 1, 3] = ar, arl, ai, ail
        parts[k + 1, 4], parts[k + 1, 5], parts[k + 1, 6], parts[k + 1, 7] = br, brl, bi, bil


@njit(cache=True, inline="always")
def _frame(parts, k, s1r, s1rl, s1i, s1il, s2r, s2rl, s2i, s2il):
    """Vertex k's ``c_k / 2``, ``y_k`` and ``(u, v) = ((Y_k S)_00, (Y_k S)_01)`` in double-double.

    ``Y_k = [[i c_k/2, y_k], [ȳ_k, −i c_k/2]]`` with ``c_k = |a_k|² + |b_k|²``, ``y_k = −i a_k b_k``
    (``∂S/∂ε_k = Y_k S``); ``u = i(c/2) s1 + y s̄2``, ``v = i(c/2) s2 + y s̄1``. Returns 14 parts:
    ``(c/2, y.re, y.im, u.re, u.im, v.re, v.im)``, each as ``hi, lo``."""
    ar, arl, ai, ail = parts[k, 0], parts[k, 1], parts[k, 2], parts[k, 3]
    br, brl, bi, bil = parts[k, 4], parts[k, 5], parts[k, 6], parts[k, 7]
    p, pl = _mul(ar, arl, ar, arl)
    q, ql = _mul(ai, ail, ai, ail)
    c, cl = _add(p, pl, q, ql)
    p, pl = _mul(br, brl, br, brl)
    c, cl = _add(c, cl, p, pl)
    p, pl = _mul(bi, bil, bi, bil)
    c, cl = _add(c, cl, p, pl)
    hc, hcl = 0.5 * c, 0.5 * cl
    xr, xrl, xi, xil = _cmul(ar, arl, ai, ail, br, brl, bi, bil)
    yr, yrl, yi, yil = xi, xil, -xr, -xrl  # −i a b
    ur, url, ui, uil = _cmul(yr, yrl, yi, yil, s2r, s2rl, -s2i, -s2il)
    p, pl = _mul(hc, hcl, s1i, s1il)
    ur, url = _add(ur, url, -p, -pl)
    p, pl = _mul(hc, hcl, s1r, s1rl)
    ui, uil = _add(ui, uil, p, pl)
    vr, vrl, vi, vil = _cmul(yr, yrl, yi, yil, s1r, s1rl, -s1i, -s1il)
    p, pl = _mul(hc, hcl, s2i, s2il)
    vr, vrl = _add(vr, vrl, -p, -pl)
    p, pl = _mul(hc, hcl, s2r, s2rl)
    vi, vil = _add(vi, vil, p, pl)
    return hc, hcl, yr, yrl, yi, yil, ur, url, ui, uil, vr, vrl, vi, vil


@njit(cache=True)
def _hessian(parts, lam, lam_lo, w, H):
    """``H = W + Σ_c λ_c ∂²F_c`` (n, n) in double-double, rounded once per entry, for the
    multipliers ``λ = lam + lam_lo``.

    ``∂²S/∂ε_j∂ε_k = Y_j Y_k S`` (j ≤ k) with ``Y_k`` and ``u, v`` as in :func:`_frame`;
    ``Σ_c λ_c F_c(Y_j M) = Re(Y_j)_00 …`` reduces to ``−(c_j/2) Im B0_k + Re y_j Re B1_k − Im y_j Im B1_k``
    with ``B0 = ᾱ v − iλ2 u``, ``B1 = ᾱ ū − iλ2 v̄``, ``ᾱ = λ0 − iλ1``. The entries of ``Y_j`` and
    ``B_k`` are of order ``|P|²`` and cancel where j ≈ k; in float64 that cancellation leaves noise
    far above the weights once ``max |P|² ≳ 1e8``.
    """
    n = H.shape[0]
    s1r, s1rl, s1i, s1il = parts[n, 0], parts[n, 1], parts[n, 2], parts[n, 3]
    s2r, s2rl, s2i, s2il = parts[n, 4], parts[n, 5], parts[n, 6], parts[n, 7]
    half_c = np.empty((n, 2))
    y = np.empty((n, 4))
    b0i = np.empty((n, 2))
    b1 = np.empty((n, 4))
    for k in range(n):
        hc, hcl, yr, yrl, yi, yil, ur, url, ui, uil, vr, vrl, vi, vil = _frame(
            parts, k, s1r, s1rl, s1i, s1il, s2r, s2rl, s2i, s2il)
        half_c[k, 0], half_c[k, 1] = hc, hcl
        y[k, 0], y[k, 1], y[k, 2], y[k, 3] = yr, yrl, yi, yil
        # B0 = (λ0 − iλ1) v − iλ2 u: its imaginary part λ0 Im v − λ1 Re v − λ2 Re u
        p, pl = _mul(vi, vil, lam[0], lam_lo[0])
        q, ql = _mul(vr, vrl, -lam[1], -lam_lo[1])
        p, pl = _add(p, pl, q, ql)
        q, ql = _mul(ur, url, -lam[2], -lam_lo[2])
        b0i[k, 0], b0i[k, 1] = _add(p, pl, q, ql)
        # B1 = (λ0 − iλ1) ū − iλ2 v̄: Re = λ0 Re u − λ1 Im u − λ2 Im v, Im = −λ0 Im u − λ1 Re u − λ2 Re v
        p, pl = _mul(ur, url, lam[0], lam_lo[0])
        q, ql = _mul(ui, uil, -lam[1], -lam_lo[1])
        p, pl = _add(p, pl, q, ql)
        q, ql = _mul(vi, vil, -lam[2], -lam_lo[2])
        b1[k, 0], b1[k, 1] = _add(p, pl, q, ql)
        p, pl = _mul(ui, uil, -lam[0], -lam_lo[0])
        q, ql = _mul(ur, url, -lam[1], -lam_lo[1])
        p, pl = _add(p, pl, q, ql)
        q, ql = _mul(vr, vrl, -lam[2], -lam_lo[2])
        b1[k, 2], b1[k, 3] = _add(p, pl, q, ql)
    for j in range(n):
        for k in range(j, n):
            p, pl = _mul(half_c[j, 0], half_c[j, 1], b0i[k, 0], b0i[k, 1])
            q, ql = _mul(y[j, 0], y[j, 1], b1[k, 0], b1[k, 1])
            g, gl = _add(q, ql, -p, -pl)
            q, ql = _mul(y[j, 2], y[j, 3], b1[k, 2], b1[k, 3])
            g, gl = _add(g, gl, -q, -ql)
            H[j, k] = g + gl
            H[k, j] = g + gl
        H[j, j] += w[j]


@njit(cache=True)
def _jacobian(parts, J, J_lo):
    """The closure residual's Jacobian ``∂(Re s2, Im s2, Im s1)/∂ε_k = (Re v, Im v, Im u)`` (see
    :func:`_frame`) in double-double: ``J + J_lo`` (3, n), ``J`` its rounding. Returns ``max_k |P_k|²``."""
    n = J.shape[1]
    s1r, s1rl, s1i, s1il = parts[n, 0], parts[n, 1], parts[n, 2], parts[n, 3]
    s2r, s2rl, s2i, s2il = parts[n, 4], parts[n, 5], parts[n, 6], parts[n, 7]
    cmax = 1.0
    for k in range(n):
        hc, hcl, yr, yrl, yi, yil, ur, url, ui, uil, vr, vrl, vi, vil = _frame(
            parts, k, s1r, s1rl, s1i, s1il, s2r, s2rl, s2i, s2il)
        cmax = max(cmax, 2.0 * hc)
        J[0, k], J_lo[0, k] = vr, vrl
        J[1, k], J_lo[1, k] = vi, vil
        J[2, k], J_lo[2, k] = ui, uil
    return cmax


@njit(cache=True)
def _lagrangian_gradient(J, J_lo, lam, lam_lo, w, hi, lo, r):
    """``r = W ε + Jᵀ λ`` in double-double for ``ε = hi + lo``, ``J + J_lo`` and ``λ = lam + lam_lo``,
    rounded once: where ``Jᵀ λ`` cancels ``W ε`` from ``|J| |λ| ≫ |W ε|`` (1e13 times at
    ``max |P|² ~ 1e15``) a float64 J or λ would leave a stationarity of its rounding times that."""
    n = J.shape[1]
    for k in range(n):
        s, sl = _scale(hi[k], lo[k], w[k])
        for c in range(3):
            p, pl = _mul(J[c, k], J_lo[c, k], lam[c], lam_lo[c])
            s, sl = _add(s, sl, p, pl)
        r[k] = s + sl


class Evaluation(NamedTuple):
    """One double-double walk's first-order data, rounded once to float64 (the Jacobian also kept
    to double-double as ``jacobian + jacobian_lo``)."""

    #: the closure residual ``(Re s2, Im s2, Im s1)``
    residual: NDArray[np.float64]
    #: its Jacobian (3, n) ...
    jacobian: NDArray[np.float64]
    #: ... and the Jacobian's low part
    jacobian_lo: NDArray[np.float64]
    #: ``S``'s entry ``s1`` (−1 or +1 on a closed polygon)
    s1: complex
    #: ``max_k |P_k|²``
    cmax: float


class Walk:
    """The walk of one closing problem (lengths ``d``, angles ``δ``) in double-double precision.

    :meth:`evaluate` takes the correction as ``(hi, lo)`` and returns float64 values rounded once
    from double-double; the work arrays are allocated once here and reused.
    """

    def __init__(self, d: NDArray[np.float64], delta: NDArray[np.float64]) -> None:
        d = np.ascontiguousarray(d, dtype=np.float64)
        delta = np.ascontiguousarray(delta, dtype=np.float64)
        self.n = n = d.size
        self.cd, self.sd = np.cos(0.5 * delta), np.sin(0.5 * delta)
        self.ch, self.sh = np.cosh(0.5 * d), np.sinh(0.5 * d)
        self.pa = np.empty(n + 1, dtype=np.complex128)
        self.pb = np.empty(n + 1, dtype=np.complex128)
        self.parts = np.empty((n + 1, 8))
        self.delta = delta
        #: the closure residual ``(Re s2, Im s2, Im s1)`` of the last walk, from its double-double parts
        self.residual = np.full(3, np.nan)

    def walk(self, hi: NDArray[np.float64], lo: NDArray[np.float64]) -> None:
        """Walk ``ε = hi + lo``: fill :attr:`parts` with the prefix products in double-double,
        :attr:`pa`, :attr:`pb` with their roundings and :attr:`residual` with the closure residual."""
        hi = np.ascontiguousarray(hi, dtype=np.float64)
        lo = np.ascontiguousarray(lo, dtype=np.float64)
        _walk(self.cd, self.sd, self.ch, self.sh, hi, lo, self.pa, self.pb, self.parts)
        last = self.parts[self.n]
        self.residual = np.array([last[4] + last[5], last[6] + last[7], last[2] + last[3]])

    @property
    def cmax(self) -> float:
        """``max_k |P_k|²`` of the last :meth:`walk` (the size of the walk's rounding, as in
        :func:`core.closure.closed_tol`)."""
        return float(np.max(self.pa.real ** 2 + self.pa.imag ** 2 + self.pb.real ** 2 + self.pb.imag ** 2))

    def evaluate(self, hi: NDArray[np.float64], lo: NDArray[np.float64]) -> Evaluation:
        """Walk ``ε = hi + lo`` and return the closure residual, its Jacobian and ``S``'s ``s1``."""
        self.walk(hi, lo)
        return self.evaluation()

    def evaluation(self) -> Evaluation:
        """:meth:`evaluate`'s data for the last :meth:`walk` (whose own :attr:`residual` costs no
        Jacobian: a pull-back's refused trials need only that)."""
        J, J_lo = np.empty((3, self.n)), np.empty((3, self.n))
        cmax = _jacobian(self.parts, J, J_lo)
        return Evaluation(self.residual.copy(), J, J_lo, complex(self.pa[self.n]), cmax)

    def _from_middle(self) -> tuple[int, NDArray[np.complex128], NDArray[np.float64]]:
        """``(m, z, c)``: the middle vertex of the last :meth:`walk` (:func:`core.polygon.middle_vertex`,
        with distances from double-double products) and every vertex and its ``cosh`` distance seen from it."""
        z, c = np.empty(self.n, dtype=np.complex128), np.empty(self.n)

        def cosh_from(j: int) -> NDArray[np.float64]:
            _from_vertex(self.parts, j, z, c)
            return c.copy()

        m = polygon.middle_vertex(cosh_from)
        _from_vertex(self.parts, m, z, c)
        return m, z, c

    def middle(self) -> tuple[int, float]:
        """The middle vertex m of the last :meth:`walk` and ``max_k cosh d(z_m, z_k)``, the size of
        the walk's rounding were it to start at m."""
        m, _, c = self._from_middle()
        return m, float(np.max(c))

    def vertices(self) -> NDArray[np.complex128]:
        """The vertices of the last :meth:`walk` seen from its middle vertex (:meth:`middle`):
        ``P_m⁻¹ P_k · 0`` for ``k < n``, each product in double-double and rounded once, so a
        polygon closed to double-double is placed closed to float64's rounding even where its
        float64 walk has lost every digit. For :func:`core.polygon.turning_of`."""
        return self._from_middle()[1]

    def turning(self, hi: NDArray[np.float64], lo: NDArray[np.float64]) -> int | None:
        """Walk ``ε = hi + lo`` and return the turning number of that polygon, closed to double-double:
        :func:`core.polygon.turning_of` of its :meth:`vertices` and angles ``δ + ε``. (Far out,
        :func:`core.polygon.turning_from`'s float64 walk of the same angles does not close: on
        circle → star at radius 5 it ended 0.45 from its start, and its answer flickered between 1
        and None under changes of ε of 1e−16.)"""
        self.walk(hi, lo)
        return polygon.turning_of(self.vertices(), self.delta + hi)

    def hessian(self, w: NDArray[np.float64], lam: NDArray[np.float64], lam_lo: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
        """The Lagrangian's Hessian ``W + Σ_c λ_c ∂²F_c`` at the last :meth:`walk` for the
        multipliers ``λ = lam + lam_lo`` (see :func:`_hessian`)."""
        h = np.empty((self.n, self.n))
        lam_lo = np.zeros(3) if lam_lo is None else np.ascontiguousarray(lam_lo, dtype=np.float64)
        _hessian(self.parts, np.ascontiguousarray(lam, dtype=np.float64), lam_lo, np.ascontiguousarray(w, dtype=np.float64), h)
        return h


def lagrangian_gradient(ev: Evaluation, lam: NDArray[np.float64], lam_lo: NDArray[np.float64], w: NDArray[np.float64],
                        hi: NDArray[np.float64], lo: NDArray[np.float64]) -> NDArray[np.float64]:
    """``W ε + Jᵀ λ`` at the evaluation ``ev`` of ``ε = hi + lo``, for ``λ = lam + lam_lo``, in
    double-double and rounded once (see :func:`_lagrangian_gradient`)."""
    r = np.empty(hi.size)
    _lagrangian_gradient(ev.jacobian, ev.jacobian_lo, np.ascontiguousarray(lam, dtype=np.float64),
                         np.ascontiguousarray(lam_lo, dtype=np.float64), np.ascontiguousarray(w, dtype=np.float64),
                         np.ascontiguousarray(hi, dtype=np.float64), np.ascontiguousarray(lo, dtype=np.float64), r)
    return r


def add_into(hi: NDArray[np.float64], lo: NDArray[np.float64], step: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(hi + lo) + step`` as a new double-double pair (two-sum, then renormalised)."""
    s = hi + step
    bb = s - hi
    e = (hi - (s - bb)) + (step - bb) + lo
    h = s + e
    return h, e - (h - s)


@njit(cache=True)
def _from_vertex(parts, m, z, c):
    """Every vertex seen from vertex m, from the double-double prefix products: ``z_k = Q_k · 0`` and
    ``c_k = cosh d(z_m, z_k)`` for ``Q_k = P_m⁻¹ P_k`` (k < n), each rounded once. With
    ``P = [[a, b], [b̄, ā]]``, ``Q_k``'s first row is ``(ā_m a_k − b_m b̄_k, ā_m b_k − b_m ā_k)``,
    ``Q · 0 = q_b / q̄_a`` and ``cosh d = |q_a|² + |q_b|²``."""
    mr, mrl, mi, mil = parts[m, 0], parts[m, 1], -parts[m, 2], -parts[m, 3]  # ā_m
    nr, nrl, ni, nil = parts[m, 4], parts[m, 5], parts[m, 6], parts[m, 7]  # b_m
    for k in range(z.size):
        ar, arl, ai, ail = parts[k, 0], parts[k, 1], parts[k, 2], parts[k, 3]
        br, brl, bi, bil = parts[k, 4], parts[k, 5], parts[k, 6], parts[k, 7]
        xr, xrl, xi, xil = _cmul(mr, mrl, mi, mil, ar, arl, ai, ail)
        yr, yrl, yi, yil = _cmul(nr, nrl, ni, nil, br, brl, -bi, -bil)
        qar, qarl = _add(xr, xrl, -yr, -yrl)
        qai, qail = _add(xi, xil, -yi, -yil)
        xr, xrl, xi, xil = _cmul(mr, mrl, mi, mil, br, brl, bi, bil)
        yr, yrl, yi, yil = _cmul(nr, nrl, ni, nil, ar, arl, -ai, -ail)
        qbr, qbrl = _add(xr, xrl, -yr, -yrl)
        qbi, qbil = _add(xi, xil, -yi, -yil)
        qa, qb = complex(qar + qarl, qai + qail), complex(qbr + qbrl, qbi + qbil)
        z[k] = qb / qa.conjugate()
        c[k] = qa.real * qa.real + qa.imag * qa.imag + qb.real * qb.real + qb.imag * qb.imag


@njit(cache=True, inline="always")
def _dd_div(ah, al, bh, bl):
    """``(ah + al) / (bh + bl)`` (one correction of the float64 quotient)."""
    q = ah / bh
    p, e = _mul(q, 0.0, bh, bl)
    r, rl = _add(ah, al, -p, -e)
    return _two_sum(q, (r + rl) / bh)


@njit(cache=True, inline="always")
def _dd_sqrt(ah, al):
    """``√(ah + al)`` for ``ah > 0`` (one Newton correction of the float64 root)."""
    s = np.sqrt(ah)
    p, e = _two_prod(s, s)
    r, rl = _add(ah, al, -p, -e)
    return _two_sum(s, (r + rl) / (2.0 * s))


@njit(cache=True)
def _row_space(J, J_lo, sc, cw, q, r):
    """Modified Gram–Schmidt, twice, of the rows of ``diag(sc) (J + J_lo) diag(cw)`` in
    double-double: ``q`` (n, 3) and ``r`` (3, 3), each rounded once, with that matrix ``= rᵀ qᵀ``."""
    m, n = J.shape
    qh, ql = np.zeros((m, n)), np.zeros((m, n))
    vh, vl = np.empty(n), np.empty(n)
    for i in range(m):
        for k in range(n):
            vh[k], vl[k] = _scale(J[i, k] * sc[i], J_lo[i, k] * sc[i], cw[k])  # sc: powers of two, exact
        for j in range(m):
            r[j, i] = 0.0
        for _ in range(2):
            for j in range(i):
                ch, cl = 0.0, 0.0
                for k in range(n):
                    p, pl = _mul(qh[j, k], ql[j, k], vh[k], vl[k])
                    ch, cl = _add(ch, cl, p, pl)
                for k in range(n):
                    p, pl = _mul(ch, cl, qh[j, k], ql[j, k])
                    vh[k], vl[k] = _add(vh[k], vl[k], -p, -pl)
                r[j, i] += ch + cl
        sh, sl = 0.0, 0.0
        for k in range(n):
            p, pl = _mul(vh[k], vl[k], vh[k], vl[k])
            sh, sl = _add(sh, sl, p, pl)
        nh, nl = _dd_sqrt(sh, sl)
        r[i, i] = nh + nl
        for k in range(n):
            qh[i, k], ql[i, k] = _dd_div(vh[k], vl[k], nh, nl)
            q[k, i] = qh[i, k] + ql[i, k]


def row_space(ev: Evaluation, cw: NDArray[np.float64] | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(q, r, sc)``: an orthonormal basis ``q`` (n, 3) of the span of the rows of ``J diag(cw)``
    (``cw`` = 1 by default) and the triangular ``r`` (3, 3) with ``diag(sc) J diag(cw) = rᵀ qᵀ``
    (``sc`` powers of two that scale each row of J's largest entry to about 1), from the Jacobian
    in double-double.

    Far out the three closure gradients are nearly parallel: on heart → circle at radius 5
    (``max |P|² = 6.5e16``) the scaled J's singular values are 1.9, 7e−15 and 6e−16, so the two
    weak directions of float64's J are its rounding, and a tangent basis or multipliers from it
    are wrong there by O(1). Orthogonalised in double-double they are accurate to about 1e−17 of
    ``|J|`` before the final rounding."""
    J = np.ascontiguousarray(ev.jacobian)
    top = np.max(np.abs(J), axis=1)
    sc = np.exp2(-np.round(np.log2(np.where(top > 0.0, top, 1.0))))
    cw = np.ones(J.shape[1]) if cw is None else np.ascontiguousarray(cw, dtype=np.float64)
    q, r = np.empty((J.shape[1], J.shape[0])), np.empty((J.shape[0], J.shape[0]))
    _row_space(J, np.ascontiguousarray(ev.jacobian_lo), sc, cw, q, r)
    return q, r, sc

"""Multiple shooting for the closing problem of curves of large hyperbolic size (docs/solver.md §8).

The single product ``S = M_0 … M_{n−1}`` of the closure condition has entries of size
``e^{diameter/2}``: on a curve of hyperbolic radius 4–5 a change of one angle moves ``S`` by
``max_k |P_k|² ~ 1e4``, and an SQP from ε = 0 diverges. Here every vertex k gets its own SU(1,1)
frame ``Q_k`` (``Q_0 = I``, ``Q_n = ±I``) and the closure becomes n matching conditions, one per
edge, ``F(Q_{k+1}⁻¹ Q_k M_k) = 0`` with ``F = (Re s2, Im s2, Im s1)``, each with entries of the
size of one edge. The frames start at the vertices of the source and target polygons interpolated
along geodesics (their directions interpolated by angle), which spreads the defect over all edges.

Two solvers work on this form. A penalty path ``½ Σ w_k ε_k² + ½ ρ ‖F‖²`` for ρ = 1 … 1e8 is
minimised by Levenberg–Marquardt on the sparse (block-banded) Jacobian (:func:`penalty_path`);
least-norm SQP steps from ε = 0 (:func:`sqp_from_zero`) move toward the smallest correction
whose linearised matching conditions hold. :class:`Shooting`, the very last resort of
:meth:`core.closure.Path.solve` (after the size homotopy of :mod:`core.growth`), tries the
penalty path, then the SQP, each pulled back onto the closed polygons of the single product
(``core.closure.pull_back``). On the large built-in curves of ``tiler bench core --robust
--large`` (n = 256, hyperbolic radius 4–5) it closes blends where the branches, the SQP from
ε = 0 on the single product and growth all fail: the penalty path in 1–2 s (with ``max_k |P_k|²``
of 2e5–3e7, where the inputs' is about 1e4), the SQP in 10–20 s where the penalty path reaches
only curves that wind several times.

The closed polygon found is then lowered by Newton-SQP with the exact Hessian on the same form
(:func:`newton_polish`, frames in 80-bit extended precision), as long as the frames stay below
``max_k |Q_k|² =`` :data:`POLISH_CMAX` and the polish keeps it closed within the corrector's
allowance and winding as the inputs do: heart → circle at radius 5 (n = 256, Alg. 1, t = 1/2)
goes from 0.284 to 0.143, circle → star at t = 0.2 from 0.141 to 0.018.

What it returns is a closed polygon, not the smallest correction: no KKT point (``‖W ε + Jᵀ λ‖``
about ``‖W ε‖`` itself). Descending further, the objective keeps falling while the polygon runs
toward the rim: on heart → circle at t = 1/2 the polish reaches 0.0754 at ``max_k |Q_k|² =
2.7e9`` and 0.0748 at 6e10 after 2000 steps, still descending, where no complex128 correction
closes the polygon to the corrector's allowance (docs/solver.md §8). Such a blend has
``Blend.branch`` NaN, like every last resort. It often closes as a curve that winds several
times; the solver refuses those (``core.closure.other_curve``).
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from core import closure
from core.disc import _su11 as _pairs, geodesic
from core.polygon import closure_residual, prefix_products

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["Shooting", "SHOOT_MAX_N", "SQP_STEPS", "POLISH_STEPS", "POLISH_CMAX", "frames_guess", "newton_polish",
           "penalty_path", "sqp_from_zero"]

#: su(1,1) basis E_0 = diag(i, −i), E_1 = [[0, 1], [1, 0]], E_2 = [[0, i], [−i, 0]]
_E = np.array([[[1j, 0], [0, -1j]], [[0, 1], [1, 0]], [[0, 1j], [-1j, 0]]], dtype=np.complex128)

#: ∂R(θ)/∂θ = X R(θ)
_X = 0.5 * _E[0]
#: the symmetric parts ``(E_a E_b + E_b E_a) / 2`` of the basis' products: exp's second order
_SYM = 0.5 * (np.einsum("aij,bjl->abil", _E, _E) + np.einsum("bij,ajl->abil", _E, _E))

#: penalty weights of the path (each warm-started from the last)
_RHOS = 10.0 ** np.arange(0, 9)
#: least-norm SQP steps allowed to :func:`sqp_from_zero`
SQP_STEPS = 1500
#: the frames' weight in the SQP step's metric, relative to the mean of the angles' weights w
SQP_FRAME_WEIGHT = 0.03
#: Newton-SQP steps allowed to :func:`newton_polish`
NEWTON_STEPS = 400
#: :func:`newton_polish` stops where STALL_STEPS steps lowered the objective by less than this share
STALL_DROP = 1e-3
STALL_STEPS = 50
#: :class:`Shooting` polishes its closed polygon by at most this many Newton-SQP steps (15-20 ms
#: each at n = 256) ...
POLISH_STEPS = 300
#: ... and stops where the frames pass this ``max_k |Q_k|²``: beyond it the single product's
#: rounding (about 3e−17 of it) nears what the corrector accepts (1e−8)
POLISH_CMAX = 1e8
#: :class:`Shooting` applies to polygons of at most this many vertices: its penalty path takes
#: 1–2 s at n = 256 and 11 s at n = 1701, an SQP step 8 ms at n = 512 and 25 ms at n = 1701, and
#: on the held-out benchmark's pair of n = 1701 that fails (seed 6) it closes nothing
SHOOT_MAX_N = 512


def _exp(xi: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``exp(Σ_α ξ_α E_α)`` in closed form (``Z² = κ I``), shape (..., 2, 2)."""
    z = np.einsum("...a,aij->...ij", xi.astype(np.complex128), _E)
    kappa = -xi[..., 0] ** 2 + xi[..., 1] ** 2 + xi[..., 2] ** 2
    r = np.sqrt(np.abs(kappa))
    c = np.where(kappa >= 0, np.cosh(r), np.cos(r))
    safe = np.where(r > 1e-8, r, 1.0)
    s = np.where(r > 1e-8, np.where(kappa >= 0, np.sinh(safe), np.sin(safe)) / safe, 1.0 + kappa / 6.0)
    return c[..., None, None] * np.eye(2) + s[..., None, None] * z


def frames_guess(d0, d1, theta0, theta1, t: float) -> NDArray[np.complex128]:
    """Frames ``Q_k`` (k = 0 … n) of the polygon whose vertices and directions interpolate those of
    the source (``d0, theta0``) and target walks at t: ``Q = T(z) R(φ)``, z along the geodesic
    between the two vertices, the half angle ``φ/2 = arg a`` (unwrapped along k, so that the sign
    of ``Q_n = ±I`` follows the turning number) linear in t."""
    pa0, pb0 = prefix_products(np.ascontiguousarray(theta0), np.ascontiguousarray(d0))
    pa1, pb1 = prefix_products(np.ascontiguousarray(theta1), np.ascontiguousarray(d1))
    z = geodesic(pa0 * pb0 / np.abs(pa0) ** 2, pa1 * pb1 / np.abs(pa1) ** 2, t)
    half = (1.0 - t) * np.unwrap(np.angle(pa0)) + t * np.unwrap(np.angle(pa1))
    r = np.abs(z)
    s = 1.0 / np.sqrt((1.0 - r) * (1.0 + r))
    return _pairs(np.exp(1j * half) * s, z * np.exp(-1j * half) * s)


class _Shooting:
    """The matching conditions of one closing problem with a frame at every vertex.

    Unknowns: ``ε_k`` and the frames ``Q_1 … Q_{n−1}`` (moved as ``Q_k exp(ξ_k · E)``);
    ``Q_0 = I`` and ``Q_n = ±I`` (the sign of the guess's ``Q_n``) are fixed. Variable order
    ``ε_0, ξ_1, ε_1, ξ_2, …, ε_{n−1}`` keeps the Jacobian block-banded. With ``extended`` the
    frames and each edge's product are held in numpy's longdouble (80-bit on x86; on platforms
    where it is float64, such as arm64 macOS, nothing is gained and nothing breaks), the
    conditions and the Jacobian returned in float64.
    """

    def __init__(self, d, delta, frames, extended: bool = False):
        self.d, self.delta = d, delta
        self.n = n = d.size
        if extended:  # frames and products in 80-bit extended precision (numpy's longdouble)
            self.delta = np.asarray(delta, dtype=np.longdouble)
            half = 0.5 * np.asarray(d, dtype=np.longdouble)
            self.ch, self.sh = np.cosh(half), np.sinh(half)
            frames = np.asarray(frames, dtype=np.clongdouble)
        else:
            self.ch, self.sh = np.cosh(0.5 * d), np.sinh(0.5 * d)
        self.frames = frames.copy()
        sign = 1.0 if frames[n, 0, 0].real > 0.0 else -1.0
        self.frames[0] = np.eye(2)
        self.frames[n] = sign * np.eye(2)
        self.eps = np.zeros(n)
        self.size = 4 * n - 3
        self.ie = 4 * np.arange(n)
        # columns of each edge's local unknowns: ξ_k (3), ε_k, ξ_{k+1} (3); −1 where fixed
        cols = np.full((n, 7), -1)
        k = np.arange(n)
        cols[1:, :3] = 4 * (k[1:, None] - 1) + 1 + np.arange(3)
        cols[:, 3] = 4 * k
        cols[:-1, 4:] = 4 * k[:-1, None] + 1 + np.arange(3)
        self.cols = cols

    def _parts(self, eps, frames):
        r = np.exp(0.5j * (self.delta + eps))
        a, b = r * self.ch, r * self.sh
        edges = np.empty(a.shape + (2, 2), dtype=a.dtype)  # core.disc's helpers would round to complex128
        edges[..., 0, 0], edges[..., 0, 1], edges[..., 1, 0], edges[..., 1, 1] = a, b, np.conj(b), np.conj(a)
        inv = np.empty_like(frames[1:])
        inv[..., 0, 0], inv[..., 1, 1] = frames[1:, 1, 1], frames[1:, 0, 0]
        inv[..., 0, 1], inv[..., 1, 0] = -frames[1:, 0, 1], -frames[1:, 1, 0]
        return inv @ frames[:-1], edges

    def residual(self, eps=None, frames=None) -> NDArray[np.float64]:
        """The 3n matching conditions."""
        a, b = self._parts(self.eps if eps is None else eps, self.frames if frames is None else frames)
        return closure_residual(a @ b).reshape(-1)

    def jacobian(self) -> sp.csr_matrix:
        import scipy.sparse as sp  # here, not at the top: `import core` stays fast (the solver rarely shoots)

        n = self.n
        a, b = self._parts(self.eps, self.frames)
        local = np.empty((n, 7, 3))
        local[:, :3] = closure_residual(np.einsum("kij,ajl->kail", a, _E) @ b[:, None])
        local[:, 3] = closure_residual(a @ _X @ b)
        local[:, 4:] = closure_residual(-np.einsum("aij,kjl->kail", _E, a @ b))
        rows = np.broadcast_to(3 * np.arange(n)[:, None, None] + np.arange(3), (n, 7, 3))
        cols = np.broadcast_to(self.cols[:, :, None], (n, 7, 3))
        keep = cols >= 0
        return sp.csr_matrix((local[keep], (rows[keep], cols[keep])), shape=(3 * n, self.size))

    def moved(self, dx, alpha: float = 1.0):
        """``(ε, frames)`` after the step ``α dx``."""
        eps = self.eps + alpha * dx[self.ie]
        frames = self.frames.copy()
        xi = alpha * np.delete(dx, self.ie).reshape(self.n - 1, 3)
        frames[1:self.n] = frames[1:self.n] @ _exp(xi)
        return eps, frames


def _penalty_step(sh: _Shooting, w, rho: float, mu: float, iterations: int = 60) -> tuple[float, bool, int]:
    """Levenberg–Marquardt on ``½ Σ w ε² + ½ ρ ‖F‖²`` from the current point; ``(μ, ok, iterations)``."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl

    weights = _on_angles(sh, w)

    def cost(eps, frames):
        f = sh.residual(eps, frames)
        return 0.5 * float(np.sum(w * eps * eps)) + 0.5 * rho * float(f @ f), f

    phi, f = cost(sh.eps, sh.frames)
    it = 0
    for it in range(1, iterations + 1):
        jac = sh.jacobian()
        grad = rho * (jac.T @ f)
        grad[sh.ie] += w * sh.eps
        normal = (rho * (jac.T @ jac) + sp.diags(weights)).tocsc()
        diag = sp.diags(normal.diagonal() + 1e-12)
        while True:
            dx = -spl.spsolve((normal + mu * diag).tocsc(), grad)
            eps, frames = sh.moved(dx)
            phi_new, f_new = cost(eps, frames)
            if np.isfinite(phi_new) and phi_new < phi:
                break
            mu *= 4.0
            if mu > 1e10:
                return mu, False, it
        sh.eps, sh.frames = eps, frames
        done = phi - phi_new <= 1e-9 * phi
        phi, f = phi_new, f_new
        mu = max(mu / 4.0, 1e-9)
        if done:
            break
    return mu, True, it


def penalty_path(d, delta, w, frames, rhos=_RHOS) -> tuple[NDArray[np.float64], NDArray[np.complex128], float, int]:
    """Minimise ``½ Σ w_k ε_k² + ½ ρ ‖F‖²`` over ε and the frames along the penalty path ``rhos``.

    Parameters
    ----------
    d, delta, w : ndarray of float, shape (n,)
        Lengths, exterior angles and weights of the closing problem (``core.closure.interpolate``).
    frames : ndarray of complex, shape (n + 1, 2, 2)
        Starting frames, e.g. :func:`frames_guess`; the sign of ``frames[n]`` fixes ``Q_n = ±I``.
    rhos : sequence of float
        Increasing penalty weights, each solved warm from the last.

    Returns
    -------
    eps, frames, residual, iterations
        The corrections, the frames, ``max |F|`` of the matching conditions at the end of the path
        (NaN where Levenberg–Marquardt could not decrease the penalty) and the LM iterations.
    """
    sh = _Shooting(np.ascontiguousarray(d, dtype=np.float64), np.ascontiguousarray(delta, dtype=np.float64),
                   np.asarray(frames, dtype=np.complex128))
    mu, total = 1e-3, 0
    for rho in rhos:
        mu, ok, it = _penalty_step(sh, np.asarray(w, dtype=np.float64), float(rho), mu)
        total += it
        if not ok:
            return sh.eps, sh.frames, float("nan"), total
    return sh.eps, sh.frames, float(np.max(np.abs(sh.residual()))), total


def sqp_from_zero(d, delta, w, frames, steps: int = SQP_STEPS) -> tuple[NDArray[np.float64], int]:
    """Least-norm SQP steps on the multiple-shooting form from ε = 0: ``(ε, steps taken)``.

    Each step ``Δ = (Δε, Δξ)`` is the smallest in the metric ``D = diag(W, γ I)`` (γ =
    :data:`SQP_FRAME_WEIGHT` × mean w: the frames move at a price, so that they do not run off to
    where the single product cannot be closed) whose linearised matching conditions hold and
    which moves toward the smallest correction: ``Δ = −D⁻¹(g + Jᵀμ)``, ``(J D⁻¹ Jᵀ) μ = F −
    J D⁻¹ g``, ``g = (W ε, 0)`` (a banded solve), halved until the ℓ1 merit
    ``½ Σ w ε² + ν Σ |F|`` (ν ≥ 1.1 max |μ|) decreases enough. A fixed point is a KKT point of the
    closing problem (the frames' multipliers vanish), but the steps leave out the constraints'
    curvature and converge slowly: what comes back after :data:`SQP_STEPS` is closed, and
    stationary only to ~1 (docs/solver.md §8). Unlike the penalty path it is not drawn to small
    corrections: on heart → circle at radius 5 (n = 256, Alg. 1, t = 1/2) it closes a curve
    winding once where the penalty path reaches only curves winding 4 times.
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl

    sh = _Shooting(np.ascontiguousarray(d, dtype=np.float64), np.ascontiguousarray(delta, dtype=np.float64),
                   np.asarray(frames, dtype=np.complex128))
    w = np.asarray(w, dtype=np.float64)
    dinv = 1.0 / _metric(sh, w)
    nu = 1.0
    f = sh.residual()
    step = 0
    for step in range(1, steps + 1):
        jac = sh.jacobian()
        g = _gradient(sh, w)
        try:
            mu = spl.spsolve((jac @ sp.diags(dinv) @ jac.T).tocsc(), f - jac @ (dinv * g))
        except RuntimeError:  # a singular factorisation
            break
        if not np.all(np.isfinite(mu)):
            break
        dx = -dinv * (g + jac.T @ mu)
        nu = max(nu, 1.1 * float(np.max(np.abs(mu))))
        infeasible = float(np.sum(np.abs(f)))
        merit = 0.5 * float(np.sum(w * sh.eps**2)) + nu * infeasible
        alpha = 1.0
        while alpha > 1e-10:
            eps, frames_try = sh.moved(dx, alpha)
            f_try = sh.residual(eps, frames_try)
            merit_try = 0.5 * float(np.sum(w * eps**2)) + nu * float(np.sum(np.abs(f_try)))
            if np.isfinite(merit_try) and merit_try <= merit - 1e-4 * alpha * nu * infeasible:
                break
            alpha *= 0.5
        if alpha <= 1e-10:
            break
        sh.eps, sh.frames, f = eps, frames_try, f_try
        if alpha * float(np.max(np.abs(dx))) < 1e-12 and float(np.max(np.abs(f))) < 1e-12:
            break
    return sh.eps, step


def _lagrangian_curvature(sh: _Shooting, mu: NDArray[np.float64]) -> sp.csr_matrix:
    """``Σ μ_i ∇²F_i``: the matching conditions' curvature weighted by their multipliers.

    Each condition ``F(e^{−η·E} A e^{ξ·E} B(ε))`` (``A = Q_{k+1}⁻¹ Q_k``, ``B = M_k``, ``∂B/∂ε =
    X B``) depends on its edge's 7 local unknowns ``(ξ_k, ε_k, ξ_{k+1})`` only, and F is linear in
    the matrix, so the Hessian is block-banded with the second derivatives at ``ξ = η = 0``:
    ``A (E_a E_b)ₛ B``, ``(E_a E_b)ₛ A B``, ``−E_b A E_a B``, ``A E_a X B``, ``−E_a A X B`` and
    ``A X² B`` (``(·)ₛ`` the symmetric part of the product, from ``exp``'s second order)."""
    import scipy.sparse as sp

    n = sh.n
    a, b = sh._parts(sh.eps, sh.frames)
    h = np.zeros((n, 7, 7, 2, 2), dtype=np.complex128)
    h[:, :3, :3] = np.einsum("kij,abjl,klm->kabim", a, _SYM, b)
    h[:, 4:, 4:] = np.einsum("abij,kjl->kabil", _SYM, a @ b)
    cross = -np.einsum("bij,kajl->kabil", _E, np.einsum("kij,ajl,klm->kaim", a, _E, b))
    h[:, :3, 4:] = cross
    h[:, 4:, :3] = np.transpose(cross, (0, 2, 1, 3, 4))
    axb = a @ _X @ b
    h[:, :3, 3] = h[:, 3, :3] = np.einsum("kij,ajl,lm,kmn->kain", a, _E, _X, b)
    h[:, 4:, 3] = h[:, 3, 4:] = -np.einsum("aij,kjl->kail", _E, axb)
    h[:, 3, 3] = a @ _X @ _X @ b
    values = np.einsum("kijc,kc->kij", closure_residual(h), mu.reshape(n, 3))
    rows = np.broadcast_to(sh.cols[:, :, None], (n, 7, 7))
    cols = np.broadcast_to(sh.cols[:, None, :], (n, 7, 7))
    keep = (rows >= 0) & (cols >= 0)
    return sp.csr_matrix((values[keep], (rows[keep], cols[keep])), shape=(sh.size, sh.size))


def _metric(sh: _Shooting, w) -> NDArray[np.float64]:
    """The diagonal of the steps' metric ``D = diag(W, γ I)``, γ = :data:`SQP_FRAME_WEIGHT` × mean w."""
    out = np.full(sh.size, SQP_FRAME_WEIGHT * float(np.mean(w)))
    out[sh.ie] = w
    return out


def _gradient(sh: _Shooting, w) -> NDArray[np.float64]:
    """The objective's gradient ``(W ε, 0)`` in the variable order of ``sh``."""
    return _on_angles(sh, w * sh.eps)


def _on_angles(sh: _Shooting, values) -> NDArray[np.float64]:
    """A vector over ``sh``'s unknowns with ``values`` at the angles ε_k and 0 at the frames."""
    out = np.zeros(sh.size)
    out[sh.ie] = values
    return out


def newton_polish(d, delta, w, eps, steps: int = NEWTON_STEPS,
                  cmax_stop: float = math.inf) -> tuple[NDArray[np.float64], int, float]:
    """Newton-SQP on the multiple-shooting form from the closed polygon ``δ + ε``: ``(ε, steps taken,
    max_k |Q_k|²)``, the last of the frames at the end.

    The frames start at the polygon's own prefix products (every matching condition holds to
    rounding) and are kept in 80-bit extended precision (numpy's longdouble), so that the
    matching conditions hold to about 3e−20 of ``max_k |Q_k|²`` where the same frames in
    complex128 meet them to about 1e−17 of it (measured at 1.3e11); the multipliers start at
    their least-squares values. It stops early
    where the frames' ``max_k |Q_k|²`` exceeds ``cmax_stop``. Each step solves the KKT system with
    the Lagrangian's exact Hessian ``diag(W, 0) + Σ μ_i ∇²F_i`` (:func:`_lagrangian_curvature`)
    plus ``τ D`` (``D = diag(W, γ I)`` as in :func:`sqp_from_zero`), one sparse LU a step:
    ``τ`` is quartered after an accepted step and quadrupled until the step has positive curvature
    (``Δᵀ(H + τD)Δ > 10⁻⁸ ΔᵀDΔ``, a test that needs no inertia) and lowers the ℓ1 merit
    ``½ Σ w ε² + ν Σ |F|`` by a share of the model's decrease, after a second-order correction
    for the conditions' curvature where the step alone does not. With ``τ = 0`` it is Newton's
    method on the KKT conditions, so it converges to a KKT point fast once near one, where the
    least-norm steps of :func:`sqp_from_zero` crawl; it stops where no step is accepted (the
    merit's rounding), where a step moves less than 1e−13 (converged), where
    :data:`STALL_STEPS` steps lowered the objective by less than :data:`STALL_DROP` of it, or
    after ``steps``.
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl

    d = np.ascontiguousarray(d, dtype=np.float64)
    delta = np.ascontiguousarray(delta, dtype=np.float64)
    w = np.asarray(w, dtype=np.float64)
    pa, pb = prefix_products(np.ascontiguousarray(delta + eps), d)
    sh = _Shooting(d, delta, _pairs(pa, pb), extended=True)
    sh.eps = np.array(eps, dtype=np.float64)
    size = sh.size
    wfull = _on_angles(sh, w)
    dmetric = _metric(sh, w)
    jac = sh.jacobian()
    try:  # least-squares multipliers, so that the first step already sees the conditions' curvature
        mu = spl.spsolve((jac @ jac.T).tocsc(), -(jac @ _gradient(sh, w)))
    except RuntimeError:
        return sh.eps, 0, _frames_cmax(sh)
    f = sh.residual()
    nu, tau, step = 1.0, 1.0, 0
    before = math.inf
    for step in range(1, steps + 1):
        if step > 1:  # the first step's Jacobian is the one the multipliers were fitted with
            jac = sh.jacobian()
        g = _gradient(sh, w)
        hess = (_lagrangian_curvature(sh, mu) + sp.diags(wfull)).tocsr()
        obj = 0.5 * float(np.sum(w * sh.eps**2))
        tau = tau / 4.0 if tau > 1e-10 else 0.0
        while True:
            reg = hess + sp.diags(tau * dmetric)
            try:
                lu = spl.splu(sp.bmat([[reg, jac.T], [jac, None]]).tocsc())
                sol = lu.solve(-np.concatenate([g, f]))
            except RuntimeError:  # singular: regularise more
                sol = np.full(size + f.size, np.nan)
            dx, mu_new = sol[:size], sol[size:]
            if tau < 1.0 and float(np.max(np.abs(dx))) < 1e-13:
                # converged: (H + τD) Δ = −(g + Jᵀ μ), so the KKT residual is at rounding too
                return sh.eps, step, _frames_cmax(sh)
            curvature = float(dx @ (reg @ dx))
            accepted = False
            if np.all(np.isfinite(sol)) and curvature > 1e-8 * float(dx @ (dmetric * dx)):
                nu = max(nu, 1.1 * float(np.max(np.abs(mu_new))))
                infeasible = float(np.sum(np.abs(f)))
                merit = obj + nu * infeasible
                model = float(g @ dx) + 0.5 * float(dx @ (hess @ dx)) - nu * infeasible
                trial, f_try = dx, f
                for second in (False, True):
                    if second:  # second-order correction: back onto the conditions' linearisation
                        trial = dx + lu.solve(-np.concatenate([np.zeros(size), f_try]))[:size]
                    eps_try, frames_try = sh.moved(trial)
                    f_try = sh.residual(eps_try, frames_try)
                    merit_try = 0.5 * float(np.sum(w * eps_try**2)) + nu * float(np.sum(np.abs(f_try)))
                    if not np.isfinite(merit_try):
                        break
                    if model < 0.0 and merit_try <= merit + 1e-4 * model:
                        accepted = True
                        break
            if accepted:
                break
            tau = max(4.0 * tau, 1e-6)
            if tau > 1e12:
                return sh.eps, step, _frames_cmax(sh)
        sh.eps, sh.frames, f, mu = eps_try, frames_try, f_try, mu_new
        if _frames_cmax(sh) > cmax_stop:
            break
        if step % STALL_STEPS == 0:  # crawling along a valley toward the rim: not worth the time
            if obj > (1.0 - STALL_DROP) * before:
                break
            before = obj
    return sh.eps, step, _frames_cmax(sh)


def _frames_cmax(sh: _Shooting) -> float:
    """``max_k |Q_k|²`` (``|a|² + |b|²`` of each frame)."""
    return float(np.max(np.abs(sh.frames[:, 0, 0]) ** 2 + np.abs(sh.frames[:, 0, 1]) ** 2))


class Shooting:
    """Multiple shooting as the solver's last resort for one blend pair (module docstring); call it with t.

    Parameters
    ----------
    args : tuple
        The pair's problem as :class:`core.closure.Path` takes it: ``(d0, d1, x0, x1, method)``.
    """

    def __init__(self, args: tuple) -> None:
        self.args = args
        self._ends: tuple | None = None

    def ends(self) -> tuple:
        """``(θ at t = 0, θ at t = 1, the ends' turning numbers)``: the same for every t (computed on first use)."""
        if self._ends is None:
            self._ends = (closure.interpolate(*self.args, 0.0)[1], closure.interpolate(*self.args, 1.0)[1],
                          closure.end_turnings(*self.args))
        return self._ends

    @property
    def useful(self) -> bool:
        """Whether it applies: at most :data:`SHOOT_MAX_N` vertices."""
        return 4 <= self.args[0].size <= SHOOT_MAX_N

    def __call__(self, t: float) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float, int]:
        """Close the blend at t: ``(ok, ε, λ, residual, iterations)``.

        The penalty path first (:func:`penalty_path`), then, where that does not close the polygon
        as a curve winding as an end does, the SQP from ε = 0 (:func:`sqp_from_zero`); each
        pulled back onto the closed polygons of the single product and kept where its closure
        residual is within the corrector's rounding allowance (``core.closure.closed_tol``).
        ``ok`` False where neither closes, or neither as an in-between (the last candidate is
        returned then, for the caller to name its turning number). An in-between found is lowered
        by :func:`newton_polish` where that keeps it closed and winding as the ends do."""
        n = self.args[0].size
        if not self.useful:
            return False, np.zeros(n), np.zeros(3), math.inf, 0
        d, delta, w = closure.interpolate(*self.args, t)
        theta0, theta1, ends = self.ends()
        with np.errstate(all="ignore"):  # vertices at the rim give non-finite frames: nothing closes then
            frames = frames_guess(self.args[0], self.args[1], theta0, theta1, t)
        if not np.all(np.isfinite(frames)):
            return False, np.zeros(n), np.zeros(3), math.inf, 0
        iterations = 0
        out = (False, np.zeros(n), np.zeros(3), math.inf, 0)

        def by_penalty() -> tuple[NDArray[np.float64], int]:
            eps, _, _, its = penalty_path(d, delta, w, frames)
            return eps, its

        for solve in (by_penalty, lambda: sqp_from_zero(d, delta, w, frames)):
            # trial steps that overflow are rejected as non-finite; a factorisation that breaks
            # down (frames at the rim, a singular system) means this solver closes nothing
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    eps, its = solve()
                except (RuntimeError, ValueError, np.linalg.LinAlgError):
                    continue
            iterations += its
            closed, eps, lam, residual = _closed(d, delta, w, eps)
            if closed:
                out = (True, eps, lam, residual, iterations)
                if closure.other_curve(ends, d, delta + eps) is None:
                    return _lowered(d, delta, w, out, ends)
        return out[:4] + (iterations,)


def _lowered(d, delta, w, out: tuple, ends: tuple) -> tuple:
    """``out``'s closed polygon lowered by :func:`newton_polish` (at most :data:`POLISH_STEPS`
    steps, stopped where the frames pass :data:`POLISH_CMAX`), where the polished one is closed
    within the corrector's allowance, winds as the ends do and has a smaller correction."""
    ok, eps, lam, residual, iterations = out
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            e, steps, _ = newton_polish(d, delta, w, eps, POLISH_STEPS, POLISH_CMAX)
        except (RuntimeError, ValueError, np.linalg.LinAlgError):
            return out
    closed, e, l, r = _closed(d, delta, w, e)
    if closed and float(np.sum(w * e * e)) < float(np.sum(w * eps * eps)) and closure.other_curve(ends, d, delta + e) is None:
        return True, e, l, r, iterations + steps
    return ok, eps, lam, residual, iterations + steps


def _closed(d, delta, w, eps) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float]:
    """``eps`` pulled back onto the closed polygons: ``(closed, ε, λ, closure residual)``."""
    n = d.size
    if not np.all(np.isfinite(eps)):
        return False, np.zeros(n), np.zeros(3), math.inf
    eps = closure.pull_back(d, delta, w, eps)
    evaluate, row = closure.scaled_closure(d, delta)
    f, jac, cmax = evaluate(eps)
    residual = float(np.max(np.abs(f / row)))
    if not (np.isfinite(residual) and residual <= closure.closed_tol(n, cmax)):
        return False, eps, np.zeros(3), residual if np.isfinite(residual) else math.inf
    lam = row * np.linalg.lstsq(jac.T, -w * eps, rcond=None)[0]  # least-squares multipliers, unscaled rows
    return True, eps, lam, residual

"""The fast solver's derivatives against finite differences of S (independent of the scans)."""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import closure, examples, polygon
from core.blend import _Pair

N = 30


def _problem(t=0.4):
    z0, z1 = examples.pair("star-heart", N)
    p = _Pair(z0, z1, "curvature")
    d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, t)
    eps = 0.05 * np.sin(np.arange(N))
    return d, delta, w, eps


def _residual(d, theta):
    return polygon.closure_residual(polygon.closure_matrix(d, theta))


def _jacobian_fd(d, theta, h=1e-6):
    jac = np.empty((3, d.size))
    for k in range(d.size):
        e = np.zeros(d.size)
        e[k] = h
        jac[:, k] = (_residual(d, theta + e) - _residual(d, theta - e)) / (2 * h)
    return jac


def _evaluate(d, delta, eps):
    n = d.size
    J, U, F = np.empty((3, n)), np.empty((n, 3)), np.empty(3)
    pa, pb = np.empty(n + 1, complex), np.empty(n + 1, complex)
    s1, s2, _ = closure._evaluate(np.cosh(d / 2), np.sinh(d / 2), delta, eps, np.empty(n), pa, pb,
                                  np.empty(n, complex), np.empty(n, complex), J, U, F)
    return J, U, F, s1, s2


def test_closure_jacobian_matches_finite_differences():
    d, delta, _, eps = _problem()
    J, _, F, _, _ = _evaluate(d, delta, eps)
    np.testing.assert_allclose(F, _residual(d, delta + eps), atol=1e-14)
    np.testing.assert_allclose(J, _jacobian_fd(d, delta + eps), atol=1e-8)


def test_semiseparable_hessian_solve_matches_the_dense_lagrangian_hessian():
    d, delta, w, eps = _problem()
    lam = np.array([0.7, -1.3, 2.1])
    J, U, _, s1, s2 = _evaluate(d, delta, eps)
    # dense Hessian of the Lagrangian ½ Σ w ε² + λ·F by second differences of λ·F(S) itself
    f = lambda e: lam @ _residual(d, delta + e)
    h = 1e-4
    hess = np.diag(w).astype(float)
    eye = np.eye(N) * h
    for j in range(N):
        for k in range(j, N):
            v = f(eps + eye[j] + eye[k]) - f(eps + eye[j] - eye[k]) - f(eps - eye[j] + eye[k]) + f(eps - eye[j] - eye[k])
            hess[j, k] += v / (4 * h * h)
            if k != j:
                hess[k, j] += v / (4 * h * h)
    rng = np.random.default_rng(3)
    rhs = rng.standard_normal((N, 4))
    x, ok = closure._hessian_solve(U, w, closure._curvature_matrix(s1, s2, lam), rhs)
    assert ok
    expect = np.linalg.solve(hess, rhs)
    np.testing.assert_allclose(x, expect, rtol=0, atol=2e-5 * np.max(np.abs(expect)))
    # the antisymmetric part of C matters: with C symmetrized the solve is visibly off
    y, _ = closure._hessian_solve(U, w, 0.5 * (closure._curvature_matrix(s1, s2, lam) + closure._curvature_matrix(s1, s2, lam).T), rhs)
    assert np.max(np.abs(y - expect)) > 1e-3 * np.max(np.abs(expect))


def test_solution_is_a_kkt_point():
    z0, z1 = examples.pair("star-heart", N)
    p = _Pair(z0, z1, "angle")
    res = closure.solve(p.d0, p.d1, p.x0, p.x1, p.code, 0.5)
    assert res.converged
    d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, 0.5)
    theta = delta + res.correction
    assert np.max(np.abs(_residual(d, theta))) < 1e-13
    # stationarity W ε + Jᵀ λ = 0 with an independent (finite-difference) Jacobian
    g = w * res.correction + _jacobian_fd(d, theta).T @ res.multipliers
    assert np.max(np.abs(g / w)) < 1e-7


def test_hessian_determinant_sign_from_the_recursion():
    """``det(W + T) = Π w_j · det(I − B_n)`` (matrix determinant lemma on the recursion's
    triangular factor): checked on the augmented Hessian ``H + ρ JᵀJ`` that the corrector's
    saddle test reads, at solutions of real blends and at perturbed multipliers."""
    z0, z1 = examples.pair("star-heart", N)
    for method, t in (("curvature", 0.4), ("angle", 0.5), ("curvature", 0.7)):
        p = _Pair(z0, z1, method)
        res = closure.solve(p.d0, p.d1, p.x0, p.x1, p.code, t)
        d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, t)
        eps = res.correction
        J, U, _, s1, s2 = _evaluate(d, delta, eps)
        for lam in (res.multipliers, res.multipliers * 1.5, -res.multipliers):
            C = closure._curvature_matrix(s1, s2, lam)
            rho = 2.0 * np.max(np.abs(C)) + closure._RHO0
            _, ok, det = closure._hessian_solve_det(U, w, C + rho * closure._closure_gram(s1, s2), np.zeros((N, 4)))
            dense = np.diag(w) + _dense_t(d, delta, eps, lam) + rho * J.T @ J
            sign, logdet = np.linalg.slogdet(dense)
            assert ok
            assert np.sign(det) == sign
            assert np.log(abs(det)) + np.sum(np.log(w)) == pytest.approx(logdet, abs=1e-6)


def _dense_t(d, delta, eps, lam):
    """The curvature part T of the Lagrangian Hessian from ∂²S/∂ε_j∂ε_k = Y_j Y_k S (j ≤ k), densely."""
    n = d.size
    theta = delta + eps
    p = np.eye(2, dtype=complex)
    ys = []
    for k in range(n):
        pinv = np.array([[p[1, 1], -p[0, 1]], [-p[1, 0], p[0, 0]]])
        ys.append(p @ np.diag([0.5j, -0.5j]) @ pinv)
        r = np.exp(0.5j * theta[k])
        c, s = np.cosh(d[k] / 2), np.sinh(d[k] / 2)
        p = p @ np.array([[r * c, r * s], [np.conj(r) * s, np.conj(r) * c]])
    S = p
    t = np.zeros((n, n))
    for j in range(n):
        for k in range(j, n):
            m = ys[j] @ ys[k] @ S
            t[j, k] = lam[0] * m[0, 1].real + lam[1] * m[0, 1].imag + lam[2] * m[0, 0].imag
            t[k, j] = t[j, k]
    return t


def test_dense_kkt_solve_matches_the_kkt_matrix_of_the_dense_hessian():
    """The dense KKT path (taken on curves of large hyperbolic size) against the KKT matrix built
    from the independent dense Hessian of :func:`_dense_t`, and against the O(n) recursion where
    the recursion is accurate (a small curve): same step, same inertia sign."""
    z0, z1 = examples.pair("star-heart", N)
    rng = np.random.default_rng(5)
    for method, t in (("curvature", 0.4), ("angle", 0.5)):
        p = _Pair(z0, z1, method)
        res = closure.solve(p.d0, p.d1, p.x0, p.x1, p.code, t)
        d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, t)
        eps, lam = res.correction, res.multipliers
        J, U, _, s1, s2 = _evaluate(d, delta, eps)
        for _ in range(3):
            G, F = rng.standard_normal(N), rng.standard_normal(3)
            C = closure._curvature_matrix(s1, s2, lam)
            rho = 2.0 * np.max(np.abs(C)) + closure._RHO0
            de, dl = np.empty(N), np.empty(3)
            ok, curv = closure._kkt_solve_dense(U, w, J, C + rho * closure._closure_gram(s1, s2), G, F, rho, de, dl)
            kkt = np.block([[np.diag(w) + _dense_t(d, delta, eps, lam), J.T], [J, np.zeros((3, 3))]])
            expect = np.linalg.solve(kkt, -np.concatenate([G, F]))
            assert ok
            np.testing.assert_allclose(np.concatenate([de, dl]), expect, rtol=0, atol=1e-9 * np.max(np.abs(expect)))
            assert np.sign(curv) == -np.sign(np.linalg.det(kkt))
            de2, dl2 = np.empty(N), np.empty(3)
            ok2, curv2 = closure._kkt_solve(U, w, J, s1, s2, lam, G, F, np.empty((N, 4)), np.empty((N, 3)), de2, dl2)
            assert ok2 and np.sign(curv2) == np.sign(curv)
            np.testing.assert_allclose(de2, de, rtol=0, atol=1e-9 * np.max(np.abs(de)))


def test_a_large_curve_that_the_recursion_could_not_close():
    """Circle -> star of hyperbolic radius 4 (n = 256, Alg. 1) raised BlendError from t ≈ 0.05 to
    0.8: the O(n) recursion's KKT solutions were off by more than their own size there
    (max |P_k|² ~ 1e5). With the dense solve every t closes, at a strict local minimum (the
    reduced Hessian of the robustness benchmark's independent construction)."""
    from core import shapes
    from tiler.bench.robust import _reduced_hessian_min

    src, tgt = shapes.get("circle", 256, radius=4.0), shapes.get("star", 256, radius=4.0)
    blender = core.Blender(src, tgt, method="angle")
    p = _Pair(src, tgt, "angle")
    for t in (0.3, 0.5):
        b = blender.at(t)
        d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, t)
        assert np.max(np.abs(_residual(d, delta + b.correction))) < 1e-8
        assert _reduced_hessian_min(d, delta, w, b.correction) > 1e-4


def test_scratch_is_kept_per_thread_and_leaves_no_state_between_solves():
    """Blenders of different pairs that share one thread's scratch give, interleaved, bit for bit
    what each gives alone (the kernels keep nothing in it between calls); small n reuse the same
    memory, and an n above the kept size gets memory of its own."""
    import threading

    pairs = [examples.pair(name, 300) for name in ("star-heart", "ellipse-blob")]
    ts = [0.1, 0.37, 0.5, 0.81, 0.93]
    alone = [[core.Blender(*pair, method="curvature").at(t).vertices for t in ts] for pair in pairs]
    blenders = [core.Blender(*pair, method="curvature") for pair in pairs]
    for i, t in enumerate(ts):
        for j, b in enumerate(blenders):
            assert np.array_equal(b.at(t).vertices, alone[j][i])
            assert np.array_equal(core.blend(*pairs[1 - j], t, method="curvature").vertices, alone[1 - j][i])

    w1, c1 = closure.scratch(50)
    w2, c2 = closure.scratch(40)
    assert w1.size == closure._SCRATCH_ROWS * 50 and c1.size == closure._COMPLEX_ROWS * 50 + 2
    assert np.shares_memory(w1, w2) and np.shares_memory(c1, c2)
    other = {}
    thread = threading.Thread(target=lambda: other.update(arrays=closure.scratch(40)))
    thread.start()
    thread.join()
    assert not np.shares_memory(other["arrays"][0], w2)
    big = closure._KEEP_SCRATCH_N + 1
    wb, _ = closure.scratch(big)
    assert wb.size == closure._SCRATCH_ROWS * big
    assert np.shares_memory(closure.scratch(40)[0], w2)  # the big one was not kept

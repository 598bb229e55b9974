"""The multiple-shooting formulation of the closing problem (core.shooting, docs/solver.md §8).

Expectations are independent of the code under test: central finite differences for the
Jacobian, the polygon's own prefix products (core.polygon) for the frames of a closed polygon,
the closure matrix of core.polygon for what the matching conditions imply, and the followed
branch of core.closure for the correction the penalty path ends at.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from core import closure, descent, polygon, shapes, shooting


def _random_problem(n: int, rng: np.random.Generator):
    d = rng.uniform(0.2, 1.2, n)
    delta = rng.uniform(0.3, 1.5, n)
    frames = shooting._pairs(np.ones(n + 1, dtype=complex), np.zeros(n + 1, dtype=complex))
    frames = frames @ shooting._exp(rng.normal(0.0, 0.4, (n + 1, 3)))
    frames[n] = -np.eye(2)
    sh = shooting._Shooting(d, delta, frames)
    sh.eps = rng.normal(0.0, 0.2, n)
    return sh


@pytest.mark.parametrize("seed", [0, 1])
def test_jacobian_matches_central_differences(seed: int) -> None:
    sh = _random_problem(7, np.random.default_rng(seed))
    jac = sh.jacobian().toarray()
    h = 1e-6
    numeric = np.empty_like(jac)
    for v in range(sh.size):
        dx = np.zeros(sh.size)
        dx[v] = h
        numeric[:, v] = (sh.residual(*sh.moved(dx)) - sh.residual(*sh.moved(-dx))) / (2 * h)
    assert np.max(np.abs(jac - numeric)) < 1e-8 * (1 + np.max(np.abs(jac)))


def test_exp_is_in_su11_and_matches_series() -> None:
    rng = np.random.default_rng(3)
    xi = rng.normal(0.0, 1.0, (20, 3))
    m = shooting._exp(xi)
    assert np.allclose(np.linalg.det(m), 1.0, atol=1e-12)
    z = np.einsum("ka,aij->kij", xi.astype(complex), shooting._E)
    series = np.broadcast_to(np.eye(2, dtype=complex), z.shape).copy()
    term = series.copy()
    for k in range(1, 40):
        term = term @ z / k
        series = series + term
    assert np.max(np.abs(m - series)) < 1e-10 * np.max(np.abs(series))


def test_frames_of_a_closed_walk_satisfy_every_matching_condition() -> None:
    z = shapes.get("heart", 40, radius=3.0)
    inv = polygon.invariants(z)
    pa, pb = polygon.prefix_products(inv.angles, inv.lengths)
    sh = shooting._Shooting(inv.lengths, inv.angles, shooting._pairs(pa, pb))
    # the frames are the walk's: every edge matches to the rounding of |P_k|² (~e^6 here)
    cmax = float(np.max(np.abs(pa) ** 2 + np.abs(pb) ** 2))
    assert np.max(np.abs(sh.residual())) < 1e-13 * cmax
    # and a turned angle breaks exactly the edge it belongs to
    eps = np.zeros(inv.lengths.size)
    eps[11] = 1e-3
    f = sh.residual(eps, sh.frames).reshape(-1, 3)
    broken = np.flatnonzero(np.max(np.abs(f), axis=1) > 1e-8)
    assert broken.tolist() == [11]


@pytest.mark.parametrize("end", [0.0, 1.0])
def testframes_guess_is_exact_at_the_ends(end: float) -> None:
    z0 = shapes.get("circle", 48, radius=2.5)
    z1 = shapes.get("star", 48, radius=2.5)
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    for method, x0, x1 in ((closure.ANGLE, i0.angles, i1.angles), (closure.CURVATURE, i0.curvatures, i1.curvatures)):
        d, delta, _ = closure.interpolate(i0.lengths, i1.lengths, x0, x1, method, end)
        th0 = closure.interpolate(i0.lengths, i1.lengths, x0, x1, method, 0.0)[1]
        th1 = closure.interpolate(i0.lengths, i1.lengths, x0, x1, method, 1.0)[1]
        frames = shooting.frames_guess(i0.lengths, i1.lengths, th0, th1, end)
        # Q_n = −I for simple counterclockwise curves (docs/solver.md §2)
        assert np.allclose(frames[-1], -np.eye(2), atol=1e-9)
        sh = shooting._Shooting(d, delta, frames)
        assert np.max(np.abs(sh.residual())) < 1e-9


def test_penalty_path_closes_a_blend_that_the_walk_confirms() -> None:
    # a moderate pair (radius 1.5, n = 24): the path must end with matching conditions at
    # rounding, and the polygon rebuilt from its corrections by one product must then close
    z0 = shapes.get("ellipse", 24, radius=1.5)
    z1 = shapes.get("heart", 24, radius=1.5)
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    t = 0.5
    d, delta, w = closure.interpolate(i0.lengths, i1.lengths, i0.angles, i1.angles, closure.ANGLE, t)
    frames = shooting.frames_guess(i0.lengths, i1.lengths, i0.angles, i1.angles, t)
    eps, _, residual, _ = shooting.penalty_path(d, delta, w, frames)
    assert residual < 1e-7
    s = polygon.closure_matrix(d, delta + eps)
    assert np.max(np.abs(s + np.eye(2))) < 1e-5
    assert np.max(np.abs(polygon.closure_matrix(d, delta) + np.eye(2))) > 1e-2  # it needed closing
    # and it ends at the smallest correction the followed branch finds (the penalty's bias is 1/ρ)
    res = closure.solve(i0.lengths, i1.lengths, i0.angles, i1.angles, closure.ANGLE, t)
    assert res.converged
    assert np.max(np.abs(eps - res.correction)) < 1e-5


@pytest.fixture(scope="module")
def large_pair():
    """Circle → star at hyperbolic radius 5, n = 64 (Alg. 1): at t = 0.05 and 0.1 neither branch, nor
    the SQP from ε = 0, nor the branches past their folds, nor growth close it (checked below)."""
    from core.blend import _Pair

    pair = _Pair(shapes.get("circle", 64, radius=5), shapes.get("star", 64, radius=5), "angle", "transport")
    return pair, (pair.d0, pair.d1, pair.x0, pair.x1, pair.code)


@pytest.mark.parametrize("t", [0.05, 0.1])
def test_shooting_closes_a_large_blend_that_every_other_resort_leaves_open(large_pair, t: float) -> None:
    pair, args = large_pair
    without = closure.solve(*args, t, grow=pair.grow, descend=pair.resorts["descend"])
    assert not without.converged
    ok, eps, lam, residual, iterations = shooting.Shooting(args)(t)
    assert ok and iterations > 0
    d, delta, w = closure.interpolate(*args, t)
    # closed by the polygon's own product, well beyond what the interpolated angles give
    s = polygon.closure_matrix(d, delta + eps)
    pa, pb = polygon.prefix_products(delta + eps, d)
    cmax = float(np.max(np.abs(pa) ** 2 + np.abs(pb) ** 2))
    assert residual <= closure.closed_tol(d.size, cmax)
    assert np.max(np.abs(s + np.eye(2))) < 1e-12 * cmax
    assert np.max(np.abs(polygon.closure_matrix(d, delta) + np.eye(2))) > 1.0
    # and it is an in-between: it winds once, as both curves do
    assert polygon.turning_from(d, delta + eps) == 1


@pytest.mark.parametrize("t, budget, descends", [(0.05, None, True), (0.1, None, True), (0.1, 3, False)])
def test_blend_returns_the_shooting_result_cold_and_warm(large_pair, t: float, budget: int | None, descends: bool,
                                                        monkeypatch) -> None:
    import core

    if budget is not None:  # a budget in which the descent cannot reach the minimum at t = 0.1
        full = descent.descend_extended
        monkeypatch.setattr(descent, "descend_extended", lambda d, delta, w, eps: full(d, delta, w, eps, steps=budget))
    pair, args = large_pair
    z0, z1 = pair.z0, pair.z1
    cold = core.blend(z0, z1, t, method="angle")
    warm = core.Blender(z0, z1, method="angle")
    warm.at(0.5 * t)  # solved something else before
    b = warm.at(t)
    ok, eps, *_ = shooting.Shooting(args)(t)
    d, delta, _ = closure.interpolate(*args, t)
    pa, pb = polygon.prefix_products(delta + eps, d)
    cmax = float(np.max(np.abs(pa) ** 2 + np.abs(pb) ** 2))
    # z_n rebuilt within ten times the corrector's allowance of z_0 (cmax ~ 1e7 here)
    assert math.isnan(cold.branch) and cold.closure_error < 10 * closure.closed_tol(d.size, cmax)
    assert np.max(np.abs(cold.vertices - b.vertices)) < 1e-9
    # shooting's polygon is no minimum: the double-double descent goes on from it to a lower one; where
    # it finds none (at t = 0.1 within 3 steps) shooting's comes back, said so
    _, _, w = closure.interpolate(*args, t)
    assert ok and np.array_equal(cold.correction, b.correction)
    if descends:
        assert cold.minimal is True and cold.correction_low is not None
        assert cold.objective < 0.9 * float(np.sum(w * eps * eps))
        assert np.array_equal(cold.correction_low, b.correction_low)
    else:
        assert cold.minimal is False and cold.correction_low is None and b.minimal is False
        assert np.max(np.abs(cold.correction - eps)) < 1e-12
    assert polygon.turning_number(cold.vertices) == 1


def test_shooting_does_not_apply_beyond_its_size() -> None:
    n = shooting.SHOOT_MAX_N + 1
    args = (np.full(n, 0.1), np.full(n, 0.1), np.full(n, 2 * np.pi / n), np.full(n, 2 * np.pi / n), closure.ANGLE)
    sh = shooting.Shooting(args)
    assert not sh.useful
    assert sh(0.5)[0] is False


def test_the_sqp_closes_an_in_between_where_the_penalty_path_reaches_another_curve(monkeypatch) -> None:
    import core

    # heart → circle at radius 5, n = 64, t = 1/2: nothing before shooting closes it; the penalty
    # path closes it only as a curve that winds many times, the SQP from ε = 0 as one winding once
    from core.blend import _Pair

    z0, z1 = shapes.get("heart", 64, radius=5.0), shapes.get("circle", 64, radius=5.0)
    pair = _Pair(z0, z1, "angle", "transport")
    args = (pair.d0, pair.d1, pair.x0, pair.x1, pair.code)
    d, delta, w = closure.interpolate(*args, 0.5)
    frames = shooting.frames_guess(pair.d0, pair.d1, closure.interpolate(*args, 0.0)[1],
                                   closure.interpolate(*args, 1.0)[1], 0.5)
    by_penalty = closure.pull_back(d, delta, w, shooting.penalty_path(d, delta, w, frames)[0])
    m = polygon.turning_from(d, delta + by_penalty)
    s = polygon.closure_matrix(d, delta + by_penalty)
    assert min(np.max(np.abs(s + np.eye(2))), np.max(np.abs(s - np.eye(2)))) < 1e-6 and m not in (None, 1)  # ±I
    ok, eps, *_ = pair.shoot(0.5)
    assert ok and polygon.turning_from(d, delta + eps) == 1
    assert np.max(np.abs(polygon.closure_matrix(d, delta + eps) + np.eye(2))) < 1e-6
    b = core.blend(z0, z1, 0.5, method="angle")
    assert math.isnan(b.branch) and polygon.turning_number(b.vertices) == 1
    # without the SQP the penalty path's curve is refused, and the error names its turning number
    monkeypatch.setattr(shooting, "sqp_from_zero", lambda d, *a, **k: (np.full(d.size, np.nan), 5))
    with pytest.raises(core.BlendError, match=rf"turning number {m}\), where the source turns"):
        core.blend(z0, z1, 0.5, method="angle")
    # where neither closes anything, the error says shooting was tried
    monkeypatch.setattr(shooting, "penalty_path", lambda d, *a: (np.full(d.size, np.nan), None, np.nan, 7))
    with pytest.raises(core.BlendError, match=r"nor does growing both curves from smaller copies, nor multiple shooting$"):
        core.blend(z0, z1, 0.5, method="angle")


@pytest.mark.parametrize("t", [0.3, 0.5])
def test_sqp_from_zero_converges_to_the_followed_branchs_kkt_point(t: float) -> None:
    # its fixed points are KKT points: on a moderate pair it stops early, at the branch's solution
    z0, z1 = shapes.get("ellipse", 24, radius=1.5), shapes.get("heart", 24, radius=1.5)
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    d, delta, w = closure.interpolate(i0.lengths, i1.lengths, i0.angles, i1.angles, closure.ANGLE, t)
    frames = shooting.frames_guess(i0.lengths, i1.lengths, i0.angles, i1.angles, t)
    eps, steps = shooting.sqp_from_zero(d, delta, w, frames)
    assert steps < shooting.SQP_STEPS
    assert np.max(np.abs(polygon.closure_matrix(d, delta + eps) + np.eye(2))) < 1e-12
    res = closure.solve(i0.lengths, i1.lengths, i0.angles, i1.angles, closure.ANGLE, t)
    assert res.converged and np.max(np.abs(eps - res.correction)) < 1e-6


def test_shooting_at_the_rim_gives_up_quietly() -> None:
    # vertices at |z| = 1 − 1e−12 put the guessed frames beyond float64: not closed, no warning
    import warnings

    from core.blend import _Pair

    s = np.linspace(0.0, 2.0 * np.pi, 32, endpoint=False)
    pair = _Pair((1 - 1e-12) * np.exp(1j * s), (1 - 1e-9) * np.exp(1j * s), "angle", "transport")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok, eps, lam, residual, iterations = pair.shoot(0.5)
    assert not ok and residual == math.inf and iterations == 0


# --- the Newton-SQP polish (newton_polish) ---------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1])
def test_lagrangian_curvature_matches_central_second_differences(seed: int) -> None:
    rng = np.random.default_rng(seed)
    sh = _random_problem(6, rng)
    mu = rng.normal(size=3 * sh.n)
    hess = shooting._lagrangian_curvature(sh, mu).toarray()
    h = 1e-4

    def lagrangian(dx):
        return float(mu @ sh.residual(*sh.moved(dx)))

    numeric = np.empty_like(hess)
    for i in range(sh.size):
        for j in range(sh.size):
            a, b = np.zeros(sh.size), np.zeros(sh.size)
            a[i], b[j] = h, h
            numeric[i, j] = (lagrangian(a + b) - lagrangian(a - b) - lagrangian(b - a) + lagrangian(-a - b)) / (4 * h * h)
    assert np.max(np.abs(hess - numeric)) < 1e-6 * (1 + np.max(np.abs(hess)))


@pytest.mark.skipif(np.finfo(np.longdouble).eps >= np.finfo(np.float64).eps,
                    reason="numpy's longdouble is float64 on this platform (e.g. arm64 macOS)")
def test_extended_frames_resolve_a_walk_that_complex128_rounds() -> None:
    # a walk reaching max_k |P_k|² ~ 1e10: its frames, multiplied out in 80-bit precision, meet
    # every matching condition far more closely than the same frames rounded to complex128 do
    rng = np.random.default_rng(4)
    n = 24
    d = np.full(n, 1.1)
    delta = rng.uniform(-0.2, 0.2, n)
    r = np.exp(0.5j * delta.astype(np.longdouble))
    half = 0.5 * d.astype(np.longdouble)
    frames = np.empty((n + 1, 2, 2), dtype=np.clongdouble)
    frames[0] = np.eye(2)
    for k in range(n):
        m = np.array([[r[k] * np.cosh(half[k]), r[k] * np.sinh(half[k])],
                      [np.conj(r[k] * np.sinh(half[k])), np.conj(r[k] * np.cosh(half[k]))]])
        frames[k + 1] = frames[k] @ m
    cmax = float(np.max(np.abs(frames[:, 0, 0]) ** 2 + np.abs(frames[:, 0, 1]) ** 2))
    assert cmax > 1e9
    # Q_n is fixed at ±I by the form: compare the n − 1 free edges only
    extended = shooting._Shooting(d, delta, frames, extended=True).residual().reshape(n, 3)[:-1]
    rounded = shooting._Shooting(d, delta, frames.astype(np.complex128)).residual().reshape(n, 3)[:-1]
    assert np.max(np.abs(rounded)) > 1e-18 * cmax  # 9e−18 of it (cmax 1.3e11)
    assert np.max(np.abs(extended)) < 1e-2 * np.max(np.abs(rounded))  # 3e−20 of it
    assert np.max(np.abs(extended)) < 1e-19 * cmax


def test_newton_polish_goes_down_to_the_followed_branchs_minimum() -> None:
    # from a closed polygon beside the minimum (a random tangent-ish move pulled back onto the
    # closed polygons), Newton with the exact Hessian returns to the branch's KKT point
    z0, z1 = shapes.get("ellipse", 24, radius=1.5), shapes.get("heart", 24, radius=1.5)
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    t = 0.5
    d, delta, w = closure.interpolate(i0.lengths, i1.lengths, i0.angles, i1.angles, closure.ANGLE, t)
    res = closure.solve(i0.lengths, i1.lengths, i0.angles, i1.angles, closure.ANGLE, t)
    assert res.converged
    start = closure.pull_back(d, delta, w, res.correction + np.random.default_rng(2).normal(0.0, 0.02, d.size))
    assert np.max(np.abs(polygon.closure_matrix(d, delta + start) + np.eye(2))) < 1e-10
    assert np.sum(w * start**2) > 1.01 * np.sum(w * res.correction**2)
    eps, steps, cmax = shooting.newton_polish(d, delta, w, start)
    assert steps < shooting.STALL_STEPS and cmax < 1e3  # it stops once converged
    assert np.max(np.abs(eps - res.correction)) < 1e-8


def test_shooting_lowers_its_closed_polygon_by_the_polish(monkeypatch) -> None:
    # heart → circle at radius 5, n = 64, t = 1/2: the SQP's closed polygon winding once is no
    # minimum; the polish lowers its correction and keeps it closed and winding once
    from core.blend import _Pair

    pair = _Pair(shapes.get("heart", 64, radius=5.0), shapes.get("circle", 64, radius=5.0), "angle", "transport")
    args = (pair.d0, pair.d1, pair.x0, pair.x1, pair.code)
    d, delta, w = closure.interpolate(*args, 0.5)
    ok, eps, lam, residual, _ = shooting.Shooting(args)(0.5)
    monkeypatch.setattr(shooting, "_lowered", lambda d, delta, w, out, ends: out)
    ok0, eps0, *_ = shooting.Shooting(args)(0.5)
    assert ok and ok0
    assert np.sum(w * eps**2) < 0.9 * np.sum(w * eps0**2)
    pa, pb = polygon.prefix_products(delta + eps, d)
    cmax = float(np.max(np.abs(pa) ** 2 + np.abs(pb) ** 2))
    assert residual <= closure.closed_tol(d.size, cmax)
    assert np.max(np.abs(polygon.closure_matrix(d, delta + eps) + np.eye(2))) < 1e-6
    assert polygon.turning_from(d, delta + eps) == 1

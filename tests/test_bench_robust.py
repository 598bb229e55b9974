"""The held-out robustness benchmark (tiler/bench/robust.py): its smoke run and its independent checks."""

from __future__ import annotations

import inspect

import numpy as np

import core
from core import closure, examples, polygon, shooting
from core.blend import _Pair
from tiler.bench import robust


def test_quick_run_reports_every_share_and_formats():
    result = robust.measure(quick=True, seed=3)
    assert set(result["per_method"]) == {"angle", "curvature"}
    for stats in result["per_method"].values():
        assert stats["pairs"] == 4 and stats["blends"] == 4 * 9
        for key in ("share_unlisted_jump", "share_folds", "share_false_errors", "share_wrong_turning",
                    "share_not_strict_minimum", "share_worse"):
            assert 0.0 <= stats[key] <= 1.0
        assert stats["share_unlisted_jump"] == 0.0  # a jump not at a listed fold is a bug
        assert stats["wrong_turning"] == 0  # no blend is another curve
    table = robust.format_table(result)
    assert "unlisted jumps" in table and "curvature" in table
    assert "argparse" not in inspect.getsource(robust)


def test_independent_sqp_and_dense_hessian_agree_with_the_solver():
    z0, z1 = examples.pair("star-heart", 30)
    t = 0.4
    b = core.blend(z0, z1, t, method="curvature")
    d, delta, w = robust._problem(z0, z1, "curvature", t)
    closed, eps = robust._sqp_from_zero(d, delta, w)
    assert closed
    # the followed branch is a strict local minimum, and no worse than the SQP from 0
    assert robust._reduced_hessian_min(d, delta, w, b.correction) > 1e-6
    assert b.objective <= 1.001 * float(np.sum(w * eps**2))
    # the dense Lagrangian Hessian built here is the one the solver's O(n) recursion inverts
    p = _Pair(z0, z1, "curvature")
    res = closure.solve(p.d0, p.d1, p.x0, p.x1, p.code, t)
    n = d.size
    J, U, F = np.empty((3, n)), np.empty((n, 3)), np.empty(3)
    s1, s2, _ = closure._evaluate(np.cosh(d / 2), np.sinh(d / 2), delta, res.correction, np.empty(n),
                                  np.empty(n + 1, complex), np.empty(n + 1, complex), np.empty(n, complex),
                                  np.empty(n, complex), J, U, F)
    rhs = np.random.default_rng(0).standard_normal((n, 4))
    x, ok = closure._hessian_solve(U, w, closure._curvature_matrix(s1, s2, res.multipliers), rhs)
    assert ok
    fr = robust._frames(d, delta + res.correction)
    ys = np.array([p_ @ np.diag([0.5j, -0.5j]) @ np.array([[p_[1, 1], -p_[0, 1]], [-p_[1, 0], p_[0, 0]]]) for p_ in fr[:-1]])
    prod = np.einsum("jab,kbc->jkac", ys, ys @ fr[-1])
    lam = res.multipliers
    tt = lam[0] * prod[..., 0, 1].real + lam[1] * prod[..., 0, 1].imag + lam[2] * prod[..., 0, 0].imag
    h = np.triu(tt) + np.triu(tt, 1).T + np.diag(w)
    np.testing.assert_allclose(h @ x, rhs, atol=1e-8 * np.max(np.abs(rhs)) * np.max(np.abs(h)))


def test_large_curve_check_counts_failures_against_the_independent_sqp(monkeypatch):
    """One radius, a coarse grid: the rows are there, and a BlendError forced at every t is counted
    as a failure, and as false exactly where the independent SQP from ε = 0 closes."""
    result = robust.measure_large(radii=(0.5,), n=24, grid=3, methods=("angle",))
    (row,) = result["large"]
    assert row["blends"] == len(robust.LARGE_PAIRS) * 3 and row["failures"] == 0 and row["false_failures"] == 0
    # the interior blend (t = 1/2) of each pair is checked, and each is a strict minimum
    assert row["checked"] == len(robust.LARGE_PAIRS) and row["not_strict_minimum"] == 0

    # a reduced Hessian read as indefinite is counted for every checked blend
    monkeypatch.setattr(robust, "_reduced_hessian_min", lambda *args: -0.5)
    (row,) = robust.measure_large(radii=(0.5,), n=24, grid=3, methods=("angle",))["large"]
    assert row["not_strict_minimum"] == row["checked"] == len(robust.LARGE_PAIRS)

    def refuse(self, t):
        raise core.BlendError("forced")

    monkeypatch.setattr(core.Blender, "at", refuse)
    (row,) = robust.measure_large(radii=(0.5,), n=24, grid=3, methods=("angle",))["large"]
    assert row["failures"] == row["blends"]
    # at radius 0.5 plain SQP from ε = 0 closes every one of them (at t = 0 and 1, ε = 0 itself),
    # and so does multiple shooting, each as a curve winding once
    assert row["false_failures"] == row["false_by_sqp"] == row["blends"] and row["checked"] == 0
    assert row["false_by_shooting"] == row["blends"] and row["closed_as_another_curve"] == 0
    assert "large curves" in robust.format_table({**robust.measure(quick=True, pairs=1), **result})


def test_a_blend_that_winds_once_more_is_counted_as_another_curve(monkeypatch):
    """A correction with one angle turned by a further 2π places the same vertices (and closes),
    but winds once more: every interior blend of the large-curve check made so reads as a wrong
    turning number, and a BlendError there is false only if the independent SQP closes with an
    end's turning number."""
    at = core.Blender.at

    def once_more(self, t):
        b = at(self, t)
        eps = b.correction.copy()
        eps[3] += 2 * np.pi
        return core.Blend(b.vertices, eps, b.objective, b.closure_error, b.iterations, b.branch)

    monkeypatch.setattr(core.Blender, "at", once_more)
    (row,) = robust.measure_large(radii=(0.5,), n=24, grid=3, methods=("angle",))["large"]
    assert row["wrong_turning"] == row["checked"] == len(robust.LARGE_PAIRS)
    z0, z1 = examples.pair("star-heart", 24)
    d, delta, w = robust._problem(z0, z1, "angle", 0.5)
    assert robust._closes_as_ends(d, delta, w, (1, 1))[0] and not robust._closes_as_ends(d, delta, w, (2, 3))[0]


def test_multiple_shooting_check_closes_as_the_walk_confirms():
    """The second independent solver of the large-curve check: on a moderate pair its polygon is
    closed by plain sequential products (S = −I), winds once as the inputs do, and counts as an
    in-between only against an end with that turning number."""
    z0, z1 = examples.pair("star-heart", 24)
    d, delta, w = robust._problem(z0, z1, "angle", 0.5)
    closed, m = robust._shoots_as_ends(z0, z1, "angle", 0.5, (1, 1))
    assert closed and m == 1
    assert robust._shoots_as_ends(z0, z1, "angle", 0.5, (2, 3)) == (False, 1)
    # its pull-back ends on a closed polygon: from the penalty path's correction, S = −I
    frames = shooting.frames_guess(*(polygon.invariants(z).lengths for z in (z0, z1)),
                                   robust._problem(z0, z1, "angle", 0.0)[1], robust._problem(z0, z1, "angle", 1.0)[1], 0.5)
    eps = shooting.penalty_path(d, delta, w, frames)[0]
    r, eps = robust._least_norm_steps(d, delta, w, eps, 30, sqp=False)
    assert r < 1e-9 and np.max(np.abs(polygon.closure_matrix(d, delta + eps) + np.eye(2))) < 1e-8
    assert np.max(np.abs(polygon.closure_matrix(d, delta) + np.eye(2))) > 1e-2  # it needed closing


def test_stationarity_tells_a_kkt_point_from_a_closed_polygon_that_is_none():
    """The branch's blend is a KKT point (stationary to rounding); the closed polygon of multiple
    shooting on circle → star at radius 5 (n = 64, Alg. 1, t = 0.05) is not, and counts as no
    strict minimum however its reduced Hessian reads."""
    z0, z1 = examples.pair("star-heart", 24)
    b = core.blend(z0, z1, 0.5)
    d, delta, w = robust._problem(z0, z1, "angle", 0.5)
    assert robust._stationarity(d, delta, w, b.correction) < 1e-10
    assert robust._not_strict_minimum(d, delta, w, b.correction, 1e-9) == (False, False)
    assert robust._stationarity(d, delta, w, np.zeros_like(d)) == 0.0

    pair = _Pair(*(core.shapes.get(s, 64, radius=5.0) for s in ("circle", "star")), "angle")
    ok, eps, *_ = shooting.Shooting((pair.d0, pair.d1, pair.x0, pair.x1, pair.code))(0.05)
    d, delta, w = robust._problem(pair.z0, pair.z1, "angle", 0.05)
    assert ok and np.max(np.abs(polygon.closure_matrix(d, delta + eps) + np.eye(2))) < 1e-5
    assert robust._stationarity(d, delta, w, eps) > 0.1
    assert robust._not_strict_minimum(d, delta, w, eps, 1e-9) == (True, True)

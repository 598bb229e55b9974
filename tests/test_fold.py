"""Branches of minima found around folds (core.closure.around_fold): the gap between the ends' folds is closed.

The pair is held out: drawn by the robustness benchmark's generator (seed 140, the third pair of
at most 300 vertices: a jagged trace into a deep non-convex outline, n = 247, placed by random
Möbius maps), blended by curvature (Algorithm 2). Its branch from t = 0 ends at a fold at
t ≈ 0.394 and the one from t = 1 at t ≈ 0.704; the SQP from ε = 0 closes nothing between. Every
check here is independent of the solver: closure and stationarity from plain sequential matrix
products, the reduced Hessian densely, the turning number from the vertices.
"""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import closure, growth, polygon
from core.blend import _Pair
from tiler.bench import robust


@pytest.fixture(scope="module")
def gap_pair():
    rng = np.random.default_rng(140)
    for _ in range(3):
        label, z0, z1 = robust._pair(rng, 300)
    assert label == "jagged->nonconvex n=247"
    return z0, z1


def _kkt_residuals(d, delta, w, eps):
    """Closure residual and stationarity of ``eps`` (λ by least squares), from sequential products."""
    frames = robust._frames(d, delta + eps)
    jac, s = robust._jacobian(frames)
    lam = np.linalg.lstsq(jac.T, -w * eps, rcond=None)[0]
    return float(np.max(np.abs(robust._f(s)))), float(np.max(np.abs((w * eps + jac.T @ lam) / w)))


def test_the_gap_between_the_folds_is_closed_by_strict_minima(gap_pair):
    z0, z1 = gap_pair
    ends = (polygon.turning_number(z0), polygon.turning_number(z1))
    path = core.Blender(z0, z1, method="curvature")._path
    f0, f1 = path.branch(0.0).extent(1.0), path.branch(1.0).extent(0.0)
    assert f0 is not None and f1 is not None and 0.35 < f0 < 0.45 and 0.65 < f1 < 0.75  # the gap
    blender = core.Blender(z0, z1, method="curvature")
    for t in np.linspace(f0 + 0.01, f1 - 0.01, 7):
        d, delta, w = robust._problem(blender._pair.z0, blender._pair.z1, "curvature", float(t))
        assert not robust._closes_as_ends(d, delta, w, ends)[0]  # the independent SQP from 0 cannot
        res = blender.at(float(t))
        closure_res, stationarity = _kkt_residuals(d, delta, w, res.correction)
        assert closure_res < 1e-9 and stationarity < 1e-7
        assert robust._reduced_hessian_min(d, delta, w, res.correction) > 1e-9  # a strict local minimum
        assert robust._turning(d, delta + res.correction) in ends  # a curve of the inputs' kind
        cold = core.blend(z0, z1, float(t), method="curvature")
        assert np.max(np.abs(cold.vertices - res.vertices)) < 1e-9


def _jump(blender, a: float, b: float, va, vb) -> float | None:
    """Bisect ``[a, b]`` toward the half that moves more, down to Δt = 1e−6; the t of a jump there
    (a move above 1e−4 over that Δt: a continuous blend moves ~1e−5), else None."""
    while b - a > 1e-6:
        m = 0.5 * (a + b)
        vm = blender.at(m).vertices
        if np.max(np.abs(vm - va)) >= np.max(np.abs(vb - vm)):
            b, vb = m, vm
        else:
            a, va = m, vm
    return 0.5 * (a + b) if np.max(np.abs(vb - va)) > 1e-4 else None


def test_the_blend_jumps_only_at_listed_folds(gap_pair):
    z0, z1 = gap_pair
    blender = core.Blender(z0, z1, method="curvature")
    folds = blender.folds
    assert len(folds) >= 2
    ts = np.linspace(0.0, 1.0, 201)
    verts = [blender.at(float(t)).vertices for t in ts]
    jumps = []
    for a, b, va, vb in zip(ts[:-1], ts[1:], verts[:-1], verts[1:]):
        if np.max(np.abs(va - vb)) > 0.01:
            t = _jump(blender, float(a), float(b), va, vb)
            if t is not None:
                jumps.append(t)
    assert jumps  # (the switches at the folds are real jumps)
    for t in jumps:
        assert min(abs(t - f) for f in folds) < 2e-6, f"a jump at t = {t}, where no fold is listed ({folds})"


def test_around_turns_back_past_the_fold_to_a_second_minimum(gap_pair):
    """The point :func:`core.closure.around_fold` finds lies below the fold in τ (the family turned back
    and forward again, an S), where the end's own branch is a different strict minimum."""
    z0, z1 = gap_pair
    p = _Pair(z0, z1, "curvature")
    path = closure.Path(p.d0, p.d1, p.x0, p.x1, p.code)
    b = path.branch(0.0)
    f0 = b.extent(1.0)
    tau, e, l, ve, vl, _ = b.nodes[-1]
    point, work = closure.around_fold(path.args, (tau, e, l, ve, vl), b.sign)
    assert point is not None and work > 0
    ts, es, ls = point
    assert 0.0 < ts < f0
    d, delta, w = closure.interpolate(*path.args, ts)
    closure_res, stationarity = _kkt_residuals(d, delta, w, es)
    assert closure_res < 1e-8 and stationarity < 1e-6
    assert robust._reduced_hessian_min(d, delta, w, es) > 0.0
    ok, e_end, _, _ = path.along(0.0, ts)
    assert ok and np.max(np.abs(e_end - es)) > 1e-3  # two minima at one τ: the branch from 0 and this one


def test_a_hard_bend_between_two_nodes_is_crossed_in_shorter_legs():
    """Held-out seed 2 (jagged -> jagged, n = 1020, Alg. 2): a branch found around a fold bends so
    hard between two of its nodes (near t = 0.925) that the legs from both failed there and the
    blend jumped to another solution; legs by way of intermediate points keep it continuous."""
    rng = np.random.default_rng(2)
    pairs = {label: (a, b) for label, a, b in (robust._pair(rng, 2000) for _ in range(40))}
    z0, z1 = pairs["jagged->jagged n=1020"]
    blender = core.Blender(z0, z1, method="curvature")
    folds = blender.folds
    a, b = 0.9240, 0.9262
    assert not any(a <= f <= b for f in folds)
    ts = np.linspace(a, b, 23)
    res = [blender.at(float(t)) for t in ts]
    assert all(r.closure_error < 1e-9 for r in res)
    verts = [r.vertices for r in res]
    for ta, tb, va, vb in zip(ts[:-1], ts[1:], verts[:-1], verts[1:]):
        assert _jump(blender, float(ta), float(tb), va, vb) is None


def test_the_first_march_around_a_fold_says_once_that_it_compiles(gap_pair, monkeypatch, capsys):
    from core import compiling

    z0, z1 = gap_pair
    monkeypatch.setattr(closure.FOLD_NOTICE, "announced", False)
    monkeypatch.setattr(closure.FOLD_NOTICE, "cache_is_empty", lambda: True)
    for _ in range(2):
        assert core.Blender(z0, z1, method="curvature").folds  # (the gap is filled around the folds)
    err = capsys.readouterr().err
    assert err.count("compiling the fold continuation (first run only, usually") == 1
    assert compiling.cache_is_empty(closure._arc_parts) is False  # the notice reads the real kernel's cache


def test_no_march_where_the_walk_is_large(gap_pair, monkeypatch):
    """Above ARC_CMAX (max_k |P_k|² at the fold) no march is tried: one evaluation, and the gap is
    left to the seeds, as before the march existed (here they close nothing in it)."""
    z0, z1 = gap_pair
    p = _Pair(z0, z1, "curvature")
    path = closure.Path(p.d0, p.d1, p.x0, p.x1, p.code)
    b = path.branch(0.0)
    b.extent(1.0)
    tau, e, l, ve, vl, _ = b.nodes[-1]
    monkeypatch.setattr(closure, "ARC_CMAX", 0.5)  # (every walk has max_k |P_k|² >= 1)
    assert closure.around_fold(path.args, (tau, e, l, ve, vl), b.sign) == (None, 2)
    # the last resort (core.growth) closes it, as a curve that turns as the inputs do (§3 of
    # docs/solver.md: the unwrapped angles' turning); without that too, nothing does
    grown = core.blend(z0, z1, 0.55, method="curvature")
    d, delta, _ = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, 0.55)
    assert np.isnan(grown.branch) and polygon.turning_from(d, delta + grown.correction) == 1
    from tiler.bench.robust import _frames

    np.testing.assert_allclose(_frames(d, delta + grown.correction)[-1], -np.eye(2), atol=1e-9)
    monkeypatch.setattr(growth.Growth, "useful", property(lambda self: False))
    with pytest.raises(core.BlendError):
        core.blend(z0, z1, 0.55, method="curvature")

"""The last resort for curves of large hyperbolic size: growing both curves from smaller copies (core.growth).

Checked against constructions that share nothing with the solver's kernels: the closure matrix
as a product of 2x2 matrices taken one by one, stationarity and the reduced Hessian of the
robustness benchmark (tiler.bench.robust), and the turning number counted from the vertices.
"""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import closure, disc, growth, polygon, shapes, shooting
from core.blend import _Pair
from tiler.bench.robust import _closes_as_ends, _frames, _jacobian, _reduced_hessian_min

#: heart -> circle of hyperbolic radius 5, Alg. 2: from t ≈ 0.6 on, neither end's branch, nor the
#: gap seeds, nor an SQP from ε = 0, nor the branches followed without the saddle test close it
N = 64
RADIUS = 5.0
TIMES = (0.6, 0.7, 0.8)


@pytest.fixture(scope="module")
def large():
    z0, z1 = shapes.get("heart", N, radius=RADIUS), shapes.get("circle", N, radius=RADIUS)
    return z0, z1, core.Blender(z0, z1, method="curvature")


def test_growth_closes_large_blends_nothing_else_closes(large) -> None:
    z0, z1, blender = large
    p = _Pair(z0, z1, "curvature")
    for t in TIMES:
        d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, t)
        # without growth the solver fails here, and so does the benchmark's independent SQP
        assert not closure.Path(p.d0, p.d1, p.x0, p.x1, p.code).solve(t).converged
        assert not _closes_as_ends(d, delta, w, p.turning)[0]
        b = blender.at(t)
        assert np.isnan(b.branch)  # a last resort, on no branch followed in t
        frames = _frames(d, delta + b.correction)
        np.testing.assert_allclose(frames[-1], -np.eye(2), atol=1e-9)  # closed: S = −I
        jac, _ = _jacobian(frames)
        lam = np.linalg.lstsq(jac.T, -w * b.correction, rcond=None)[0]
        assert np.max(np.abs(w * b.correction + jac.T @ lam)) < 1e-9 * np.max(np.abs(w * b.correction))
        assert _reduced_hessian_min(d, delta, w, b.correction) > 1e-3  # a strict local minimum
        assert polygon.turning_number(b.vertices) == 1
        cold = core.blend(z0, z1, t, method="curvature")
        np.testing.assert_allclose(cold.vertices, b.vertices, rtol=0, atol=1e-9)


def test_growth_is_isometry_equivariant(large) -> None:
    """The centre the curves shrink toward is that of the smallest disc holding them, so moving both
    curves moves the blend and leaves its correction as it was."""
    z0, z1, blender = large
    m = disc.compose(disc.translation(0.55 - 0.3j), disc.rotation_matrix(1.1))
    moved = core.blend(disc.mobius(m, z0), disc.mobius(m, z1), 0.7, method="curvature")
    b = blender.at(0.7)
    np.testing.assert_allclose(moved.correction, b.correction, rtol=0, atol=1e-9)
    np.testing.assert_allclose(moved.vertices, disc.mobius(m, b.vertices), rtol=0, atol=1e-9)
    g, g_moved = (_Pair(a, b, "curvature").grow for a, b in ((z0, z1), (disc.mobius(m, z0), disc.mobius(m, z1))))
    for part, part_moved in zip(g.problem(0.6)[:4], g_moved.problem(0.6)[:4]):
        np.testing.assert_allclose(part_moved, part, rtol=0, atol=1e-9)


def test_growth_ends_on_the_pairs_own_problem(large) -> None:
    """At s = 1 the problem is the pair's lengths and curvatures themselves (not recomputed), and
    the shrunk copies' invariants approach them as s → 1."""
    z0, z1, _ = large
    p = _Pair(z0, z1, "curvature")
    assert p.grow.problem(1.0) is p.grow.args
    assert p.grow.args[0] is p.d0 and p.grow.args[3] is p.x1
    near = p.grow.problem(1.0 - 1e-9)
    for part, own in zip(near[:4], p.grow.args[:4]):
        np.testing.assert_allclose(part, own, rtol=1e-6, atol=1e-6)
    # the copies growth starts from have the size GROW_FROM
    assert p.grow.radius == pytest.approx(RADIUS, rel=0.1)
    assert p.grow.start == pytest.approx(growth.GROW_FROM / p.grow.radius)
    assert max(np.max(np.abs(w)) for w in p.grow._centred()) == pytest.approx(np.tanh(p.grow.radius / 2))


def test_where_growth_is_tried() -> None:
    """Curves of ordinary size start from half their size, at any n; large ones only where the
    dense KKT solve is used (n <= 512); tiny ones are solved as a scaled twin and never grown."""
    small = _Pair(shapes.get("heart", N, radius=2.0), shapes.get("circle", N, radius=2.0), "curvature")
    assert small.grow.useful and small.grow.start == growth.GROW_HALF
    n = closure._DENSE_MAX_N + 1
    long_small = _Pair(shapes.get("heart", n, radius=2.0), shapes.get("circle", n, radius=2.0), "curvature")
    assert long_small.grow.useful
    long_large = _Pair(shapes.get("heart", n, radius=RADIUS), shapes.get("circle", n, radius=RADIUS), "curvature")
    assert not long_large.grow.useful
    ok, eps, _, residual, iterations = long_large.grow(0.5)
    assert not ok and residual == np.inf and iterations == 0 and not np.any(eps)
    tiny = _Pair(shapes.get("heart", N, radius=1e-7), shapes.get("circle", N, radius=1e-7), "curvature")
    assert tiny.grow is None
    assert growth.GROW_FROM < growth.GROW_ABOVE


def test_a_large_blend_growth_cannot_close_says_it_was_tried(monkeypatch) -> None:
    z0, z1 = shapes.get("heart", N, radius=RADIUS), shapes.get("circle", N, radius=RADIUS)
    # multiple shooting, the resort after growth, closes this one as a curve winding 10 times
    # (another curve, refused: tests/test_shooting.py); without it the error says growth was tried
    monkeypatch.setattr(shooting, "SHOOT_MAX_N", 0)
    with pytest.raises(core.BlendError, match=r"does not close it \(closure residual [0-9.e+-]+ after \d+ "
                       r"iterations\), nor does growing both curves from smaller copies$"):
        core.blend(z0, z1, 0.5, method="angle")

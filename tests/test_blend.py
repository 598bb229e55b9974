"""Algorithms 1 and 2 (§5): endpoints, interpolated lengths, closure, Blender, errors."""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import disc, examples, polygon
from core.blend import Blend, BlendError, Blender


def _to_boundary(z, angle, reach=1 - 1e-9):
    """Translate ``z`` hyperbolically toward ``e^{i angle}`` until its largest |z| is ``reach``."""
    u = np.exp(1j * angle)
    lo, hi = 0.0, 60.0
    for _ in range(200):  # bisection on the translation distance
        mid = 0.5 * (lo + hi)
        a = np.tanh(0.5 * mid) * u
        if np.max(np.abs((z + a) / (1 + np.conj(a) * z))) < reach:
            lo = mid
        else:
            hi = mid
    a = np.tanh(0.5 * lo) * u
    return (z + a) / (1 + np.conj(a) * z)


N = 120
PAIRS = {name: examples.pair(name, N) for name in examples.PAIRS}
# the smooth pair moved by isometries until each reaches |z| = 0.99
PAIRS["moved-0.99"] = (
    _to_boundary(PAIRS["ellipse-blob"][0], 0.3, 0.99),
    _to_boundary(PAIRS["ellipse-blob"][1], 2.0, 0.99),
)
for _z in PAIRS["moved-0.99"]:
    assert 0.99 - 1e-9 < np.max(np.abs(_z)) < 0.99

METHODS = ("angle", "curvature")
TS = (0.0, 0.2, 0.5, 0.85, 1.0)


@pytest.mark.parametrize("name", sorted(PAIRS))
@pytest.mark.parametrize("method", METHODS)
def test_endpoints_are_source_and_target(name, method):
    z0, z1 = PAIRS[name]
    assert np.max(np.abs(core.blend(z0, z1, 0.0, method=method).vertices - z0)) <= 1e-10
    assert np.max(np.abs(core.blend(z0, z1, 1.0, method=method).vertices - z1)) <= 1e-10


@pytest.mark.parametrize("name", sorted(PAIRS))
@pytest.mark.parametrize("method", METHODS)
def test_blends_have_interpolated_lengths_and_close(name, method):
    z0, z1 = PAIRS[name]
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    for t in TS:
        b = core.blend(z0, z1, t, method=method)
        assert isinstance(b, Blend) and b.vertices.shape == (N,)
        assert b.closure_error <= 1e-10
        out = polygon.invariants(b.vertices)  # measured on the output, closing edge included
        d = (1 - t) * i0.lengths + t * i1.lengths
        np.testing.assert_allclose(out.lengths, d, atol=1e-9, rtol=0)
        # the output's angles are the interpolated ones plus the correction
        if method == "angle":
            delta = (1 - t) * i0.angles + t * i1.angles
        else:
            delta = 0.5 * ((1 - t) * i0.curvatures + t * i1.curvatures) * (np.roll(d, 1) + d)
        np.testing.assert_allclose(out.angles, delta + b.correction, atol=1e-9, rtol=0)
        assert b.objective == pytest.approx(np.sum(4 * b.correction**2 / (np.roll(d, 1) + d) ** 2), rel=1e-12)
        # start vertex on the geodesic between the two start vertices (eq. 17)
        assert abs(b.vertices[0] - disc.geodesic(z0[0], z1[0], t)) <= 1e-12


def test_correction_is_a_kkt_point_that_beats_nearby_closed_polygons():
    """Any other small closing correction (projected back onto S = ±I) costs more."""
    z0, z1 = PAIRS["star-heart"]
    b = core.blend(z0, z1, 0.5, method="curvature")
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    d = 0.5 * (i0.lengths + i1.lengths)
    delta = 0.25 * (i0.curvatures + i1.curvatures) * (np.roll(d, 1) + d)
    w = 4 / (np.roll(d, 1) + d) ** 2
    rng = np.random.default_rng(1)
    for _ in range(5):
        e = b.correction + 1e-4 * rng.standard_normal(N)
        # project back onto the closure manifold with Gauss–Newton least-norm steps
        for _ in range(20):
            s = polygon.closure_matrix(d, delta + e)
            f = polygon.closure_residual(s)
            jac = np.empty((3, N))
            for k in range(N):
                ek = e.copy()
                ek[k] += 1e-7
                jac[:, k] = (polygon.closure_residual(polygon.closure_matrix(d, delta + ek)) - f) / 1e-7
            e = e - jac.T @ np.linalg.solve(jac @ jac.T, f)
        assert np.max(np.abs(polygon.closure_residual(polygon.closure_matrix(d, delta + e)))) < 1e-9
        assert np.sum(w * e**2) > b.objective


@pytest.mark.parametrize("method", METHODS)
def test_blender_equals_cold_blend_whatever_came_before(method):
    z0, z1 = PAIRS["star-heart"]
    rng = np.random.default_rng(7)
    ts = np.concatenate([np.linspace(0, 1, 11), rng.uniform(0, 1, 8), np.linspace(1, 0, 6)])
    blender = Blender(z0, z1, method=method)
    assert blender.method == method
    for t in ts:
        warm = blender.at(t)
        cold = core.blend(z0, z1, t, method=method)
        assert np.max(np.abs(warm.vertices - cold.vertices)) <= 1e-9
        assert np.max(np.abs(warm.correction - cold.correction)) <= 1e-9


def test_blender_equals_cold_blend_on_a_large_stiff_pair():
    """Curves reaching |z| = 0.9 around the centre: the closing problem has several solutions
    close together, and the Blender still does the very computation of a cold blend."""
    z0 = examples.star(200, outer=0.9, inner=0.55)
    z1 = examples.blob(200, radius=0.8, wobble=0.15)
    blender = Blender(z0, z1, method="curvature")
    for t in (0.7, 0.3, 0.45, 0.8):
        try:
            warm = blender.at(t)
        except BlendError:
            with pytest.raises(BlendError):
                core.blend(z0, z1, t, method="curvature")
            continue
        cold = core.blend(z0, z1, t, method="curvature")
        assert np.array_equal(warm.vertices, cold.vertices)
        assert warm.closure_error <= 1e-10


def test_large_blend_closes_with_the_sharp_pair():
    z0, z1 = examples.pair("star-heart", 2000)
    for method in METHODS:
        b = core.blend(z0, z1, 0.5, method=method)
        assert b.closure_error <= 1e-10
        assert np.all(np.abs(b.vertices) < 1)


def test_blend_at_the_boundary_stays_closed_inside_and_finite():
    """"Blending to infinity": both curves moved by isometries until they reach |z| = 1 − 1e−9.

    Closure is intrinsic (S does not see where the polygon sits), so it holds to 1e−10; the
    placement is only as good as float64 allows there, one ulp × the conformal factor (docs/solver.md §1).
    """
    z0 = _to_boundary(examples.blob(150, radius=0.3), 0.3)
    z1 = _to_boundary(examples.ellipse(150, 0.3, 0.2), 0.6)
    assert 1 - np.max(np.abs(z0)) < 2e-9 and 1 - np.max(np.abs(z1)) < 2e-9
    i0, i1 = polygon.invariants(z0), polygon.invariants(z1)
    for method in METHODS:
        for t in (0.0, 0.3, 0.7, 1.0):
            b = core.blend(z0, z1, t, method=method)
            assert np.all(np.isfinite(b.vertices)) and np.all(np.abs(b.vertices) < 1)
            assert b.closure_error <= 1e-10
            lam = disc.conformal_factor(b.vertices)
            out = polygon.invariants(b.vertices)
            d = (1 - t) * i0.lengths + t * i1.lengths
            # lengths measured on the placed output: good to a few ulps × conformal factor
            assert np.max(np.abs(out.lengths - d) / (2.2e-16 * lam)) < 100
        ulps = disc.dist(core.blend(z0, z1, 0.0, method=method).vertices, z0) / (2.2e-16 * disc.conformal_factor(z0))
        assert np.max(ulps) < 100


def test_unclosable_blend_raises_blend_error(monkeypatch):
    """If the solver cannot close the polygon, no polygon is returned."""
    from core import closure

    import dataclasses

    real = closure.solve
    monkeypatch.setattr(closure, "solve", lambda *a, **k: dataclasses.replace(real(*a, **k), converged=False))
    z0, z1 = PAIRS["star-heart"]
    with pytest.raises(BlendError, match="could not close") as info:
        core.blend(z0, z1, 0.5, method="angle")
    assert isinstance(info.value, ValueError)


GOOD = examples.ellipse(10)


@pytest.mark.parametrize(
    "source,target,t,kw,match",
    [
        (np.append(GOOD[:-1], 1.0), GOOD, 0.5, {}, "on or outside the unit circle"),
        (np.append(GOOD[:-1], 1.5j), GOOD, 0.5, {}, "on or outside the unit circle"),
        (np.append(GOOD[:-1], np.nan), GOOD, 0.5, {}, "NaN or inf"),
        (np.append(GOOD[:-1], np.inf), GOOD, 0.5, {}, "NaN or inf"),
        (GOOD[:2], GOOD[:2], 0.5, {}, "at least 3"),
        (GOOD, examples.ellipse(12), 0.5, {}, "core.resample / core.correspond"),
        (np.insert(GOOD, 3, GOOD[3]), np.insert(GOOD, 3, GOOD[4]), 0.5, {}, "vertices 3 and 4 coincide"),
        (np.append(GOOD, GOOD[0]), np.append(GOOD, GOOD[1]), 0.5, {}, "drop the closing duplicate"),
        (np.full(10, 0.1 + 0.1j), GOOD, 0.5, {}, "all vertices of source are equal"),
        (GOOD.reshape(2, 5), GOOD.reshape(2, 5), 0.5, {}, "1-D"),
        (GOOD, GOOD * 0.5, 1.5, {}, r"t must be a finite number in \[0, 1\]"),
        (GOOD, GOOD * 0.5, -0.1, {}, r"t must be"),
        (GOOD, GOOD * 0.5, float("nan"), {}, r"t must be"),
        (GOOD, GOOD * 0.5, 0.5, {"method": "spline"}, "unknown method 'spline'"),
        (GOOD, GOOD * 0.5, 0.5, {"solver": "fmincon"}, "unknown solver 'fmincon'"),
        (GOOD.astype(str), GOOD, 0.5, {}, "complex numbers"),
    ],
)
def test_bad_input_raises_value_error_naming_the_problem(source, target, t, kw, match):
    with pytest.raises(ValueError, match=match):
        core.blend(source, target, t, **kw)


def test_target_problems_are_named_as_target():
    with pytest.raises(ValueError, match="target"):
        core.blend(GOOD, np.append(GOOD[:-1], 2.0), 0.5)
    with pytest.raises(ValueError, match="unknown method"):
        Blender(GOOD, GOOD * 0.5, method="x")
    with pytest.raises(ValueError, match="t must be"):
        Blender(GOOD, GOOD * 0.5).at(2.0)

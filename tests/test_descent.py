"""From a last resort's saddle down to a strict minimum (core.descent, docs/solver.md §4 and §8).

The case: circle → star of hyperbolic radius 4, n = 64, Alg. 1, at t = 0.02 and 0.05, where no
branch of minima reaches and the last resorts close the polygon at a saddle. The expectations
are independent of the code under test: the benchmark's dense reduced Hessian and Jacobian
(tiler.bench.robust, plain sequential products), the closure matrix of core.polygon, and the
turning number of the returned vertices.
"""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import closure, descent, polygon, shapes
from core.blend import _Pair
from tiler.bench import robust


@pytest.fixture(scope="module")
def pair():
    p = _Pair(shapes.get("circle", 64, radius=4.0), shapes.get("star", 64, radius=4.0), "angle")
    return p, (p.d0, p.d1, p.x0, p.x1, p.code)


@pytest.mark.parametrize("t", [0.02, 0.05])
def test_a_last_resort_saddle_goes_down_to_a_strict_minimum(pair, t: float) -> None:
    p, args = pair
    d, delta, w = closure.interpolate(*args, t)
    saddle = closure.solve(*args, t, grow=p.grow)
    assert saddle.converged and np.isnan(saddle.branch)
    assert robust._reduced_hessian_min(d, delta, w, saddle.correction) < -0.05  # the solver without descent

    res = closure.solve(*args, t, grow=p.grow, descend=descent.descend)
    eps = res.correction
    assert res.converged and np.isnan(res.branch)
    # closed: S = −I by the polygon's own closure matrix, within the solver's rounding allowance
    # (2e−10 to 1.06e−9 here, as numba's cached and fresh compilations round differently)
    cmax = polygon.walk(delta + eps, d, 0j, 0.0)[2]
    assert np.max(np.abs(polygon.closure_matrix(d, delta + eps) + np.eye(2))) < closure.closed_tol(d.size, cmax)
    # stationary: W ε is in the span of the closure conditions' gradients
    jac, _ = robust._jacobian(robust._frames(d, delta + eps))
    lam = np.linalg.lstsq(jac.T, -w * eps, rcond=None)[0]
    assert np.max(np.abs(w * eps + jac.T @ lam)) < 1e-8 * (1 + np.max(np.abs(w * eps)))
    # a strict minimum with a smaller correction, winding once as both inputs do
    assert robust._reduced_hessian_min(d, delta, w, eps) > 0.05
    assert np.sum(w * eps**2) < np.sum(w * saddle.correction**2)
    assert robust._turning(d, delta + eps) == 1


def test_reduced_hessian_agrees_with_the_benchmarks_dense_check(pair) -> None:
    p, args = pair
    d, delta, w = closure.interpolate(*args, 0.05)
    saddle = closure.solve(*args, 0.05, grow=p.grow)
    values, vectors = descent.reduced_hessian(d, delta, w, saddle.correction)
    ratio = values[0] / abs(values[-1])
    assert ratio == pytest.approx(robust._reduced_hessian_min(d, delta, w, saddle.correction), rel=1e-6)
    # the eigenvectors are tangent to the closed polygons: J v = 0
    jac, _ = robust._jacobian(robust._frames(d, delta + saddle.correction))
    assert np.max(np.abs(jac @ vectors)) < 1e-9 * np.max(np.abs(jac))


def test_a_strict_minimum_is_left_alone(pair) -> None:
    p, args = pair
    d, delta, w = closure.interpolate(*args, 0.5)
    res = closure.solve(*args, 0.5)  # on the branch from 1: a strict minimum
    assert res.branch == 1.0
    assert not descent.descend(d, delta, w, res.correction)[0]


def test_cold_blend_and_blender_agree_and_the_vertices_wind_once() -> None:
    z0, z1 = shapes.get("circle", 64, radius=4.0), shapes.get("star", 64, radius=4.0)
    cold = core.blend(z0, z1, 0.05)
    warm = core.Blender(z0, z1).at(0.05)
    assert np.max(np.abs(cold.vertices - warm.vertices)) < 1e-9
    assert polygon.turning_number(cold.vertices) == 1

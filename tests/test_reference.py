"""The fast solver against scipy's SLSQP on the same problem (eqs. 21–22), small n only.

The closing problem can have several local minima when the interpolated polygon is far from
closed: on the coarse (n = 40) star → heart angle blend at t = 0.8 SLSQP, started from ε = 0,
stops in a local minimum with over 100× the objective of the solution the fast solver follows
from t = 1; that case is checked separately.
"""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import examples

CASES = [
    ("ellipse-blob", 32, "angle", (0.25, 0.5, 0.8)),
    ("ellipse-blob", 32, "curvature", (0.25, 0.5, 0.8)),
    ("star-heart", 24, "angle", (0.25, 0.5, 0.8)),
    ("star-heart", 24, "curvature", (0.5,)),
    ("star-heart", 40, "angle", (0.25, 0.5)),
    ("star-heart", 64, "angle", (0.25, 0.5, 0.8)),
    ("star-heart", 64, "curvature", (0.25, 0.5, 0.8)),
]


@pytest.mark.slow
@pytest.mark.parametrize("name,n,method,ts", CASES)
def test_sqp_and_slsqp_agree(name, n, method, ts):
    z0, z1 = examples.pair(name, n)
    for t in ts:
        fast = core.blend(z0, z1, t, method=method)
        ref = core.blend(z0, z1, t, method=method, solver="slsqp")
        assert ref.closure_error <= 1e-10
        assert fast.objective == pytest.approx(ref.objective, rel=1e-8)
        np.testing.assert_allclose(fast.correction, ref.correction, atol=1e-6, rtol=0)
        assert np.max(np.abs(fast.vertices - ref.vertices)) <= 1e-5


@pytest.mark.slow
def test_where_slsqp_stops_in_a_worse_local_minimum_sqp_is_lower():
    z0, z1 = examples.pair("star-heart", 40)
    fast = core.blend(z0, z1, 0.8, method="angle")
    ref = core.blend(z0, z1, 0.8, method="angle", solver="slsqp")
    assert fast.closure_error <= 1e-10 and ref.closure_error <= 1e-10
    assert fast.objective < 0.1 * ref.objective

"""The fast solver against scipy's SLSQP on the same problem (eqs. 21–22), small n only.

The closing problem can have several local minima when the interpolated polygon is far from
closed: on the coarse (n = 40) star → heart angle blend at t = 0.8 SLSQP, started from ε = 0,
stops in a local minimum with over 10× the objective of the solution the fast solver follows
from t = 1, and that minimum is a figure eight (refused by ``blend`` as another curve); that
case is checked separately.
"""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import examples, reference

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
    """SLSQP from ε = 0 closes this polygon only as a figure eight (another curve, refused by
    ``blend``); the branch the fast solver follows has a tenth of its objective."""
    from core import closure, polygon
    from core.blend import _Pair

    z0, z1 = examples.pair("star-heart", 40)
    fast = core.blend(z0, z1, 0.8, method="angle")
    p = _Pair(z0, z1, "angle")
    ref = reference.solve(p.d0, p.d1, p.x0, p.x1, p.code, 0.8)
    assert fast.closure_error <= 1e-10 and ref.residual <= 1e-10
    assert fast.objective < 0.1 * float(np.sum(4 * ref.correction**2 / (np.roll(ref.lengths, 1) + ref.lengths) ** 2))
    # counted from the vertices the SLSQP correction places, independently of turning_from
    z = polygon.rebuild(0j, 0.0, ref.lengths, ref.angles + ref.correction)
    inv = polygon.invariants(z)
    m = polygon.turning_number(z) + round((np.sum(ref.angles + ref.correction) - np.sum(inv.angles)) / (2 * np.pi))
    assert not ref.converged and ref.turning == m == 0 and polygon.turning_number(z0) == 1
    with pytest.raises(core.BlendError, match=r"figure eight.*another curve"):
        core.blend(z0, z1, 0.8, method="angle", solver="slsqp")
    d = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, 0.8)[0]
    assert polygon.turning_from(d, ref.angles + fast.correction) == 1  # the followed branch winds once

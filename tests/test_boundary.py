"""Blending to infinity: moving curves toward the boundary; blends reaching |z| = 1 − 1e−9 stay sound."""

from __future__ import annotations

import numpy as np
import pytest

from core import disc, shapes, to_infinity, translate_along
from core.blend import Blender
from core.correspond import correspond
from core.polygon import invariants


def test_translation_is_an_isometry_along_the_geodesic():
    z = shapes.get("bat", 100, radius=0.8)
    moved = translate_along(z, 0.7, 3.0)
    # the curve's own geometry is unchanged
    a, b = invariants(z), invariants(moved)
    assert np.allclose(a.lengths, b.lengths, rtol=1e-9)
    assert np.allclose(a.angles, b.angles, atol=1e-9)
    # 0 travels distance 3 along the ray at angle 0.7
    (o,) = translate_along(np.array([0j]), 0.7, 3.0)
    assert disc.dist(0, o) == pytest.approx(3.0, rel=1e-12)
    assert np.angle(o) == pytest.approx(0.7, abs=1e-12)


def test_translation_about_a_base_point():
    base = 0.3 - 0.4j
    (w,) = translate_along(np.array([base]), 1.2, 0.9, base=base)
    assert disc.dist(base, w) == pytest.approx(0.9, rel=1e-12)
    # the base point moved along the geodesic whose tangent at base has direction 1.2
    v = disc.log(w, base)
    assert np.angle(v) == pytest.approx(1.2, abs=1e-9)


def test_reach_puts_the_curve_at_the_requested_radius():
    z = shapes.get("butterfly", 128, radius=1.0)
    far = to_infinity(z, -0.4, reach=1 - 1e-9)
    gap = 1 - np.abs(far)
    assert gap.min() == pytest.approx(1e-9, rel=1e-6)
    assert np.all(np.isfinite(far))
    with pytest.raises(ValueError, match="exactly one"):
        to_infinity(z, 0.0)
    with pytest.raises(ValueError, match="reach must lie"):
        to_infinity(z, 0.0, reach=1.0)


@pytest.mark.parametrize("method", ["angle", "curvature"])
def test_blend_to_infinity_stays_closed_inside_and_finite(method):
    src = shapes.get("bat", 128, radius=1.2)
    # corresponded at the centre, then moved out: core.correspond's orientation test (a shoelace
    # area of points at |z| ≈ 1) cannot tell the orientation of a curve at 1 − 1e−9 and turned
    # it clockwise, which core.blend now refuses
    s, g = correspond(src, shapes.get("butterfly", 128, radius=1.2))
    g = to_infinity(g, 0.5, reach=1 - 1e-9)
    blender = Blender(s, g, method=method)
    previous_gap = 1.0
    for t in np.linspace(0.0, 1.0, 11):
        b = blender.at(float(t))
        z = b.vertices
        assert np.all(np.isfinite(z))
        assert np.all(np.abs(z) < 1.0)
        # closure measured intrinsically; near the boundary compare with the local conformal scale
        assert b.closure_error < 1e-6
        gap = float(np.min(1 - np.abs(z)))
        assert gap <= previous_gap * (1 + 1e-6) or t < 0.2  # heads out toward infinity
        previous_gap = gap
    # at t = 1 the blend is the (resampled) target, out at 1 - 1e-9
    assert np.min(1 - np.abs(g)) == pytest.approx(1e-9, rel=1e-2)
    assert np.min(1 - np.abs(z)) == pytest.approx(np.min(1 - np.abs(g)), rel=1e-6)
    assert np.max(disc.dist(z, g) * disc.one_minus_abs2(g)) < 1e-6

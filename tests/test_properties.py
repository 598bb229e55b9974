"""Property tests over random smooth closed curves under random Möbius placements."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import core
from core import disc, polygon
from core.blend import BlendError

SETTINGS = settings(max_examples=25, deadline=None, derandomize=True)


@st.composite
def smooth_curves(draw, n=None):
    """A star-shaped Fourier curve r(φ) = r0 (1 + Σ small harmonics), counterclockwise, placed by a Möbius map."""
    n = n if n is not None else draw(st.integers(16, 120))
    r0 = draw(st.floats(0.15, 0.45))
    coef = draw(st.lists(st.floats(-0.12, 0.12), min_size=4, max_size=4))
    phase = draw(st.floats(0, 2 * np.pi))
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    r = r0 * (1 + sum(c * np.cos((k + 2) * phi + k) for k, c in enumerate(coef)))
    z = r * np.exp(1j * phi)
    a = draw(st.floats(0, 0.5)) * np.exp(1j * draw(st.floats(0, 2 * np.pi)))
    rot = draw(st.floats(0, 2 * np.pi))
    return np.exp(1j * rot) * (z + a) / (1 + np.conj(a) * z)


@st.composite
def isometries(draw):
    a = draw(st.floats(0, 0.7)) * np.exp(1j * draw(st.floats(0, 2 * np.pi)))
    rot = draw(st.floats(0, 2 * np.pi))
    return lambda z: np.exp(1j * rot) * (z + a) / (1 + np.conj(a) * z)


@SETTINGS
@given(smooth_curves())
def test_invariants_rebuild_round_trip(z):
    inv = polygon.invariants(z)
    np.testing.assert_allclose(polygon.closure_matrix(inv.lengths, inv.angles), -np.eye(2), atol=1e-12)
    back = polygon.rebuild(z[0], polygon.start_direction(z), inv.lengths, inv.angles)
    assert np.max(disc.dist(back, z)) <= 1e-9


@SETTINGS
@given(smooth_curves(), isometries())
def test_invariants_unchanged_by_isometries(z, g):
    a = polygon.invariants(z)
    b = polygon.invariants(g(z))
    np.testing.assert_allclose(b.lengths, a.lengths, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.angles, a.angles, atol=1e-9)
    np.testing.assert_allclose(b.curvatures, a.curvatures, rtol=1e-8, atol=1e-9)


@settings(max_examples=20, deadline=None, derandomize=True)
@given(st.data(), st.integers(16, 100), st.floats(0, 1), st.sampled_from(["angle", "curvature"]))
def test_every_blend_is_closed(data, n, t, method):
    z0 = data.draw(smooth_curves(n))
    z1 = data.draw(smooth_curves(n))
    try:
        b = core.blend(z0, z1, t, method=method)
    except BlendError:
        return  # allowed; an unclosed polygon never is
    assert b.closure_error <= 1e-10
    out = polygon.invariants(b.vertices)
    d = (1 - t) * polygon.invariants(z0).lengths + t * polygon.invariants(z1).lengths
    np.testing.assert_allclose(out.lengths, d, atol=1e-9, rtol=0)
    assert np.all(np.abs(b.vertices) < 1)

"""Polygon invariants, the closure matrix S and the rebuild (paper §4, eqs. 6, 9–11, 17–20)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core import disc, examples, polygon, regular


def _placed(z, a=0.3 - 0.2j, phi=0.7):
    """``z`` moved by the isometry w ↦ e^{iφ}(w + a)/(1 + conj(a) w)."""
    return np.exp(1j * phi) * (z + a) / (1 + np.conj(a) * z)


CURVES = {
    "ellipse": examples.ellipse(200),
    "blob": _placed(examples.blob(300)),
    "star": examples.star(250),
    "heart": _placed(examples.heart(180), 0.2j, -0.4),
}


def test_lengths_and_curvatures_match_the_definitions():
    z = CURVES["blob"]
    inv = polygon.invariants(z)
    np.testing.assert_allclose(inv.lengths, disc.dist(z, np.roll(z, -1)), rtol=1e-14)
    np.testing.assert_allclose(inv.curvatures, 2 * inv.angles / (np.roll(inv.lengths, 1) + inv.lengths), rtol=1e-14)


@pytest.mark.parametrize("p,q", [(7, 3), (5, 4), (8, 8)])
def test_regular_tile_has_known_exterior_angles(p, q):
    """A {p,q} tile: sides 2 × half_edge, interior angles 2π/q, so exterior angles π − 2π/q."""
    z = np.array([regular.vertex(p, q, k) for k in range(p)])
    inv = polygon.invariants(z)
    np.testing.assert_allclose(inv.lengths, 2 * regular.half_edge(p, q), rtol=1e-12)
    np.testing.assert_allclose(inv.angles, math.pi - 2 * math.pi / q, atol=1e-12)
    # Gauss–Bonnet: Σ δ = 2π + area, area = (p − 2)π − p · 2π/q
    assert inv.angles.sum() == pytest.approx(2 * math.pi + (p - 2) * math.pi - p * 2 * math.pi / q, abs=1e-11)


@pytest.mark.parametrize("name", sorted(CURVES))
def test_closure_matrix_of_a_simple_ccw_polygon_is_minus_identity(name):
    inv = polygon.invariants(CURVES[name])
    s = polygon.closure_matrix(inv.lengths, inv.angles)
    np.testing.assert_allclose(s, -np.eye(2), atol=1e-12)
    assert polygon.is_closed(inv.lengths, inv.angles)
    np.testing.assert_allclose(polygon.closure_residual(s), 0.0, atol=1e-12)


def test_clockwise_polygon_is_minus_identity_and_figure_eight_plus_identity():
    z = CURVES["blob"][::-1]
    inv = polygon.invariants(z)
    np.testing.assert_allclose(polygon.closure_matrix(inv.lengths, inv.angles), -np.eye(2), atol=1e-12)
    s = np.linspace(0, 2 * np.pi, 240, endpoint=False)
    eight = 0.5 * np.sin(s) + 0.3j * np.sin(2 * s) + 0.05  # turning number 0
    inv = polygon.invariants(eight)
    np.testing.assert_allclose(polygon.closure_matrix(inv.lengths, inv.angles), np.eye(2), atol=1e-12)


def test_open_polygon_is_not_closed():
    inv = polygon.invariants(CURVES["ellipse"])
    angles = inv.angles.copy()
    angles[5] += 1e-3
    assert not polygon.is_closed(inv.lengths, angles)
    assert np.max(np.abs(polygon.closure_residual(polygon.closure_matrix(inv.lengths, angles)))) > 1e-5


@pytest.mark.parametrize("name", sorted(CURVES))
def test_rebuild_returns_the_polygon(name):
    z = CURVES[name]
    inv = polygon.invariants(z)
    back = polygon.rebuild(z[0], polygon.start_direction(z), inv.lengths, inv.angles)
    assert np.max(np.abs(back - z)) <= 1e-10


def test_rebuild_with_the_wrong_angle_sign_comes_out_mirrored():
    """S(−δ) = conj S(δ) still closes, so only the rebuild can catch a wrong sign."""
    z = CURVES["heart"]
    inv = polygon.invariants(z)
    assert polygon.is_closed(inv.lengths, -inv.angles)
    back = polygon.rebuild(z[0], polygon.start_direction(z), inv.lengths, -inv.angles)
    assert np.max(np.abs(back - z)) > 0.1


def test_rebuild_of_a_polygon_at_the_boundary_stays_inside_without_nan():
    """Vertices up to |z| = 1 − 1e−9: no NaN, none past the circle, errors within the conditioning.

    An angle error η at z_j moves z_k by ~η sinh d(z_j, z_k): the walk amplifies the rounding of
    the input by up to ``c = max_k |P_k|²`` (~e^{diameter}); the bound is stated in units of one
    ulp × the conformal factor (docs/solver.md §1) times that c.
    """
    z = examples.blob(200, radius=0.3)
    far = (z + 0.9) / (1 + 0.9 * z)  # push toward +1
    far = far * (1 - 1e-9) / np.max(np.abs(far))
    inv = polygon.invariants(far)
    assert np.all(np.isfinite(inv.angles)) and np.all(inv.lengths > 0)
    back = polygon.rebuild(far[0], polygon.start_direction(far), inv.lengths, inv.angles)
    assert np.all(np.isfinite(back)) and np.all(np.abs(back) < 1)
    pa, pb = polygon.prefix_products(inv.angles, inv.lengths)
    c = np.max(np.abs(pa) ** 2 + np.abs(pb) ** 2)
    ulps = disc.dist(back, far) / (2.2e-16 * disc.conformal_factor(far))
    assert np.max(ulps) < 100 * c


def test_closure_residual_of_a_stack_is_each_matrix_s():
    """A stack of closure matrices (random walks, so none closes) gives each one's three equations."""
    rng = np.random.default_rng(5)
    mats = np.stack([polygon.closure_matrix(rng.uniform(0.1, 1.0, 7), rng.uniform(-2.0, 2.0, 7)) for _ in range(6)])
    stacked = polygon.closure_residual(mats.reshape(2, 3, 2, 2))
    assert stacked.shape == (2, 3, 3)
    for k, m in enumerate(mats):
        np.testing.assert_array_equal(stacked.reshape(6, 3)[k], [m[0, 1].real, m[0, 1].imag, m[0, 0].imag])


def test_place_keeps_vertices_beyond_complex128s_reach_inside_by_every_abs():
    """Vertices 36–45 (hyperbolic) from a start vertex anywhere in the disc lie nearer the circle than
    complex128 can tell: ``place`` holds them 4 ulps inside (``1 − 2⁻⁵¹``), where numpy's ``|z|``,
    Python's and ``core.polygon``'s own checks all read them as inside; at one ulp (the code before)
    numpy read some 18 % of them as on the circle. Each stays within rounding of the exact vertex
    (``T(start) R(φ) P_1 · 0`` at 50 digits); nearer ones are left as they are."""
    import mpmath

    rng = np.random.default_rng(0)
    for _ in range(500):
        far = rng.uniform(36.0, 45.0)
        pa = np.array([1.0, math.cosh(0.5 * far) * np.exp(1j * rng.uniform(0, 2 * math.pi)), 1.0], dtype=np.complex128)
        pb = np.array([0.0, math.sinh(0.5 * far) * np.exp(1j * rng.uniform(0, 2 * math.pi)), 0.0], dtype=np.complex128)
        start, phi = complex(rng.uniform(-0.9, 0.9), rng.uniform(-0.4, 0.4)), rng.uniform(0, 2 * math.pi)
        z, finite = polygon.place(pa, pb, start, phi)
        assert finite and np.all(np.abs(z) < 1.0) and all(abs(complex(v)) < 1.0 for v in z)
        with mpmath.workdps(50):
            w = mpmath.mpc(pb[1]) / mpmath.conj(mpmath.mpc(pa[1]))
            a, rot = mpmath.mpc(start), mpmath.expj(phi)
            exact = complex((rot * w + a) / (mpmath.conj(a) * rot * w + 1))
        assert abs(z[1] - exact) < 5e-15 and abs(z[0] - start) < 1e-15  # a few ulps of products ~1e9
    pa, pb = np.array([1.0, math.cosh(5.0), 1.0], dtype=np.complex128), np.array([0.0, math.sinh(5.0), 0.0], dtype=np.complex128)
    z, _ = polygon.place(pa, pb, 0j, 0.0)
    assert z[1] == pytest.approx(math.tanh(5.0), rel=1e-15)

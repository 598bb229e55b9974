"""Poincaré disc geometry against closed forms and invariants (paper §3)."""

from __future__ import annotations

import numpy as np
import pytest

from core import disc


def test_distance_from_origin_closed_form():
    r = np.array([0.0, 0.1, 0.5, 0.9, 0.999])
    # d(0, r) = 2 artanh(r) = log((1 + r)/(1 − r)), safe away from the boundary
    np.testing.assert_allclose(disc.dist(0, r), np.log((1 + r) / (1 - r)), rtol=1e-14, atol=1e-300)


def test_distance_near_boundary_finite_and_accurate():
    for eps in (1e-9, 1e-12):
        z = 1 - eps
        d = disc.dist(z, -z)
        assert np.isfinite(d)
        # exact: d(z, −z) = 4 artanh(z) = 2 log((1+z)/(1−z)), with 1 − z = eps exactly representable-ish
        expected = 2 * np.log((2 - eps) / eps)
        # float64 ulp at |z| ≈ 1 − eps is ~eps·1e-16 relative in 1−|z|: tolerance from the conformal factor
        assert abs(d - expected) <= 4 * np.finfo(float).eps * disc.conformal_factor(z)


def test_tiny_distance_no_cancellation():
    a = 0.3 + 0.1j
    b = a + 1e-10
    assert disc.dist(a, b) == pytest.approx(1e-10 * disc.conformal_factor(a), rel=1e-6)


def test_exp_log_roundtrip_and_norm():
    rng = np.random.default_rng(1)
    p = 0.8 * rng.random(50) * np.exp(2j * np.pi * rng.random(50))
    q = 0.95 * rng.random(50) * np.exp(2j * np.pi * rng.random(50))
    v = disc.log(q, p)
    np.testing.assert_allclose(disc.exp(v, p), q, atol=1e-12)
    np.testing.assert_allclose(np.abs(v) * disc.conformal_factor(p), disc.dist(p, q), rtol=1e-12)


def test_geodesic_midpoint_equidistant_and_on_path():
    a, b = 0.5 + 0.3j, -0.2 + 0.6j
    t = np.linspace(0, 1, 11)
    pts = disc.geodesic(a, b, t)
    np.testing.assert_allclose(disc.dist(a, pts), t * disc.dist(a, b), atol=1e-13)
    np.testing.assert_allclose(disc.dist(pts, b), (1 - t) * disc.dist(a, b), atol=1e-13)


def test_su11_maps_are_isometries():
    rng = np.random.default_rng(2)
    z = 0.9 * rng.random(20) * np.exp(2j * np.pi * rng.random(20))
    w = 0.9 * rng.random(20) * np.exp(2j * np.pi * rng.random(20))
    maps = [disc.translation(0.4 - 0.7j), disc.involution(0.3 + 0.2j), disc.rotation_matrix(1.3), disc.translation_matrix(2.5)]
    for m in maps:
        a, b = m[0, 0], m[0, 1]
        assert abs(abs(a) ** 2 - abs(b) ** 2 - 1) < 1e-13
        np.testing.assert_allclose(disc.dist(disc.mobius(m, z), disc.mobius(m, w)), disc.dist(z, w), rtol=1e-11)


def test_involution_swaps_zero_and_z_and_squares_to_identity():
    z = 0.6 - 0.2j
    A = disc.involution(z)
    assert abs(disc.mobius(A, 0) - z) < 1e-15
    assert abs(disc.mobius(A, z)) < 1e-15
    w = np.array([0.1, -0.5j, 0.7 + 0.1j])
    np.testing.assert_allclose(disc.mobius(disc.compose(A, A), w), w, atol=1e-14)


def test_rotation_and_translation_matrices():
    np.testing.assert_allclose(disc.mobius(disc.rotation_matrix(0.7), 0.5), 0.5 * np.exp(0.7j), atol=1e-15)
    # L(d) moves 0 to tanh(d/2), at hyperbolic distance d
    assert disc.dist(0, disc.mobius(disc.translation_matrix(3.0), 0)) == pytest.approx(3.0, rel=1e-14)
    # R(2π) is −I (the half angle): the lift of a full turn
    np.testing.assert_allclose(disc.rotation_matrix(2 * np.pi), -np.eye(2), atol=1e-15)


def test_renormalize_removes_drift():
    m = disc.compose(disc.translation(0.5 + 0.1j), disc.rotation_matrix(0.3))
    noisy = m * (1 + 1e-6) + 1e-7
    r = disc.renormalize(noisy)
    a, b = r[0, 0], r[0, 1]
    assert abs(abs(a) ** 2 - abs(b) ** 2 - 1) < 1e-14
    assert r[1, 1] == np.conj(a) and r[1, 0] == np.conj(b)


def test_enclosing_centre_against_known_discs_and_a_brute_force_search():
    """Two points: the midpoint of their geodesic. A regular polygon about p: p. Random points:
    the max distance at the centre is no more than at any point of a fine grid around it (a
    second method), and the centre moves with the points under an isometry."""
    a, b = 0.7 - 0.2j, -0.4 + 0.6j
    mid = disc.geodesic(a, b, 0.5)
    assert abs(disc.enclosing_centre([a, b]) - mid) < 1e-10
    p = 0.35 + 0.5j
    ring = disc.mobius(disc.translation(p), 0.8 * np.exp(2j * np.pi * np.arange(7) / 7))
    assert abs(disc.enclosing_centre(np.append(ring, p)) - p) < 1e-10
    rng = np.random.default_rng(4)
    for _ in range(3):
        z = disc.mobius(disc.translation(0.6 * rng.uniform(-1, 1) + 0.6j * rng.uniform(-1, 1)),
                        0.95 * np.sqrt(rng.uniform(0, 1, 40)) * np.exp(2j * np.pi * rng.uniform(0, 1, 40)))
        c = disc.enclosing_centre(z)
        best = float(np.max(disc.dist(c, z)))
        grid = disc.mobius(disc.translation(c), 0.05 * (np.linspace(-1, 1, 41)[:, None] + 1j * np.linspace(-1, 1, 41)))
        others = np.max(disc.dist(grid[..., None], z), axis=-1)
        assert best <= others.min() + 1e-9
        m = disc.compose(disc.translation(0.4 - 0.5j), disc.rotation_matrix(2.0))
        assert abs(disc.enclosing_centre(disc.mobius(m, z)) - disc.mobius(m, c)) < 1e-10

"""Fitting drawings into the disc and the {p,q} motif radii (triangle inradius checked numerically)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from core import disc, fit_to_disc, motif_placement, regular, triangle_inradius


def _dist_to_geodesic(z: complex, a: complex, b: complex) -> float:
    """Hyperbolic distance from z to the full geodesic through a and b (independent of core.fit)."""
    w, bb = disc.to_origin(z, a), disc.to_origin(b, a)
    w = complex(w * np.exp(-1j * np.angle(bb)))  # geodesic now the real axis
    return math.asinh(2 * abs(w.imag) / (1 - abs(w) ** 2))


def _inradius_numeric(a: complex, b: complex, c: complex) -> tuple[complex, float]:
    """The point maximizing the smallest distance to the three sides, found by an optimizer."""
    def neg(x):
        z = complex(x[0], x[1])
        if abs(z) >= 1:
            return 10.0
        return -min(_dist_to_geodesic(z, a, b), _dist_to_geodesic(z, b, c), _dist_to_geodesic(z, c, a))

    g = (a + b + c) / 3
    res = minimize(neg, [g.real, g.imag], method="Nelder-Mead", options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 4000})
    return complex(*res.x), -res.fun


@pytest.mark.parametrize("p, q", [(7, 3), (4, 5), (6, 4), (3, 8), (8, 8)])
@pytest.mark.parametrize("symmetry", ["rotation", "kaleidoscope"])
def test_fundamental_region_incircle_matches_optimizer(p, q, symmetry):
    o, v0 = 0j, regular.vertex(p, q, 0)
    third = regular.vertex(p, q, 1) if symmetry == "rotation" else regular.edge_midpoint(p, q, 0)
    centre, r = motif_placement(p, q, symmetry)
    c_num, r_num = _inradius_numeric(o, v0, third)
    assert r == pytest.approx(r_num, rel=1e-7)
    assert abs(centre - c_num) < 1e-6
    # equidistant from the three sides at distance r
    for a, b in ((o, v0), (v0, third), (third, o)):
        assert _dist_to_geodesic(centre, a, b) == pytest.approx(r, rel=1e-10)


def test_tile_incircle_is_the_tile_inradius():
    centre, r = motif_placement(7, 3, "tile")
    assert centre == 0 and r == regular.inradius(7, 3)
    assert disc.dist(0, regular.edge_midpoint(7, 3, 2)) == pytest.approx(r, rel=1e-12)


def test_triangle_inradius_limits():
    # equilateral triangle with angles -> 0 (ideal triangle): inradius ln(3)/2
    assert triangle_inradius(1e-9, 1e-9, 1e-9) == pytest.approx(0.5 * math.log(3), rel=1e-9)
    with pytest.raises(ValueError, match="sum to"):
        triangle_inradius(1.0, 1.0, 1.2)
    with pytest.raises(ValueError, match="unknown symmetry"):
        motif_placement(7, 3, "mirror")


def test_fit_keeps_aspect_and_radius():
    rect = np.array([0, 40, 40 + 10j, 10j]) + (100 + 50j)
    (z,) = fit_to_disc([rect], 1.0)
    r = disc.dist(0, z)
    assert np.allclose(r, 1.0, atol=1e-12)  # all four corners are the farthest points
    assert abs(z[1] - z[0]) / abs(z[2] - z[1]) == pytest.approx(4.0, rel=1e-12)
    assert np.allclose(z.sum(), 0, atol=1e-12)  # box centre at 0


def test_fit_by_box_and_extent():
    """A diamond touches its bounding box only at the sides' midpoints: by extent its vertices
    land on the circle of radius 1.5, by box the corners do, and the vertices, at 1/√2 of the
    corners' Euclidean distance from the centre, lie at 2 atanh(tanh(0.75)/√2)."""
    diamond = np.array([1, 2 + 1j, 1 + 2j, 1j])
    ext = fit_to_disc(diamond, 1.5)
    box = fit_to_disc(diamond, 1.5, by="box")
    assert disc.dist(0, ext) == pytest.approx(np.full(4, 1.5), rel=1e-12)
    assert disc.dist(0, box) == pytest.approx(np.full(4, 2 * np.arctanh(np.tanh(0.75) / np.sqrt(2))), rel=1e-12)


def test_fit_network_moved_by_isometry():
    a = np.array([0, 1, 1j])
    b = np.array([3, 4, 3 + 1j])
    fa, fb = fit_to_disc([a, b], 0.8, centre=0.5 + 0.2j, angle=0.3)
    ga, gb = fit_to_disc([a, b], 0.8, angle=0.3)
    move = disc.translation(0.5 + 0.2j)
    assert np.allclose(fa, disc.mobius(move, ga), atol=1e-14)
    # an isometry: distances within the drawing are kept
    assert np.allclose(disc.dist(fa[:, None], fb[None, :]), disc.dist(ga[:, None], gb[None, :]), rtol=1e-11)


def test_fit_errors():
    with pytest.raises(ValueError, match="touches or leaves the unit disc after fitting"):
        fit_to_disc([np.array([0, 1, 1j])], 80.0, label="big.svg")
    with pytest.raises(ValueError, match="path 1: touches"):
        fit_to_disc([np.array([-10, -9, -9 + 1j]), np.array([9, 10, 9 + 1j])], 6.0, centre=1 - 1e-13, label="x")
    with pytest.raises(ValueError, match="not inside the unit disc"):
        fit_to_disc([np.array([0, 1, 1j])], 1.0, centre=1.0)
    with pytest.raises(ValueError, match="all points equal"):
        fit_to_disc([np.full(4, 2.0 + 1j)], 1.0)
    with pytest.raises(ValueError, match="positive"):
        fit_to_disc([np.array([0, 1, 1j])], -1.0)

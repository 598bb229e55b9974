"""Resampling by hyperbolic arc length: equal arc spacing on the given curve, bad curves rejected."""

from __future__ import annotations

import numpy as np
import pytest

from core import disc, resample


def _arc_position(poly: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Arc length from poly[0] along the closed geodesic polygon to each point (which must lie on it)."""
    d = disc.dist(poly, np.roll(poly, -1))
    cum = np.concatenate(([0.0], np.cumsum(d)))
    out = np.empty(pts.size)
    nxt = np.roll(poly, -1)
    for j, p in enumerate(pts):
        # the edge the point lies on: triangle equality d(a,p) + d(p,b) = d(a,b)
        gap = disc.dist(poly, p) + disc.dist(p, nxt) - d
        k = int(np.argmin(gap))
        assert gap[k] < 1e-9
        out[j] = cum[k] + disc.dist(poly[k], p)
    return out


def _wobbly(m: int, centre: complex = 0.3 - 0.2j) -> np.ndarray:
    """A curve sampled very unevenly in arc length (bunched samples), off centre."""
    s = np.linspace(0, 2 * np.pi, m, endpoint=False)
    t = s + 0.8 * np.sin(s)  # uneven parameter
    return centre + (0.35 + 0.08 * np.cos(3 * t)) * np.exp(1j * t)


def test_spacing_equal_in_arc_length_on_the_input():
    poly = _wobbly(400)
    n = 97
    z = resample(poly, n)
    pos = _arc_position(poly, z)
    total = disc.dist(poly, np.roll(poly, -1)).sum()
    steps = np.diff(np.concatenate((pos, [total])))
    assert np.allclose(steps, total / n, rtol=1e-9)
    assert z[0] == poly[0]


def test_chords_uniform_on_a_fine_hyperbolic_circle():
    # a Euclidean circle off centre is a hyperbolic circle; its Euclidean-angle samples are uneven in
    # hyperbolic arc length, but chords of equal arcs of a circle are equal
    c, rho = 0.5 + 0.1j, 0.3
    s = np.linspace(0, 2 * np.pi, 200_000, endpoint=False)
    z = resample(c + rho * np.exp(1j * s), 64)
    d = disc.dist(z, np.roll(z, -1))
    assert np.ptp(d) / d.mean() < 1e-6
    # versus equal chords in parameter: far from uniform, so the test can tell
    naive = (c + rho * np.exp(1j * s))[::3125]
    dn = disc.dist(naive, np.roll(naive, -1))
    assert np.ptp(dn) / dn.mean() > 0.1


def test_closing_duplicate_dropped():
    poly = _wobbly(50)
    a = resample(poly, 30)
    b = resample(np.append(poly, poly[0]), 30)
    assert np.allclose(a, b, atol=1e-15)


def test_equal_sided_polygon_is_a_fixed_point():
    # equally spaced points of a hyperbolic circle about 0, moved by an isometry: all sides equal
    z = disc.mobius(disc.translation(0.4 + 0.3j), 0.5 * np.exp(2j * np.pi * np.arange(40) / 40))
    assert np.allclose(resample(z, 40), z, atol=1e-12)
    assert abs(resample(z, 41)[1] - z[1]) > 1e-4


def test_near_boundary_curve_stays_inside():
    s = np.linspace(0, 2 * np.pi, 3000, endpoint=False)
    # a small Euclidean circle touching |z| = 1 - 1e-9 from inside
    r = 1e-3
    poly = (1 - 1e-9 - r) + r * np.exp(1j * s)
    z = resample(poly, 128)
    assert np.all(np.isfinite(z)) and np.all(np.abs(z) < 1)
    # a chord is never longer than the arc of the input it spans; one ulp of a coordinate here is
    # ~1e-7 in hyperbolic distance (conformal factor ~1e9), hence the absolute slack
    total = disc.dist(poly, np.roll(poly, -1)).sum()
    assert np.all(disc.dist(z, np.roll(z, -1)) <= total / 128 + 1e-6)


@pytest.mark.parametrize(
    "curve, message",
    [
        (np.full(5, 0.1 + 0.1j), "fewer than 3 distinct"),
        (np.array([0.1, 0.2, 0.1, 0.2]), "fewer than 3 distinct"),
        (np.array([0.0, 0.5, 1.0j]), "touches or leaves the unit disc at point 2"),
        (np.array([0.0, 0.5, np.nan]), "non-finite"),
    ],
)
def test_bad_curves(curve, message):
    with pytest.raises(ValueError, match=message):
        resample(curve, 10, label="mycurve")


def test_bad_n():
    with pytest.raises(ValueError, match="n >= 3"):
        resample(_wobbly(10), 2)

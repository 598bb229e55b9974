"""Self-intersection counts of closed geodesic polygons."""

from __future__ import annotations

import numpy as np

from core import disc, self_intersections, shapes


def test_simple_polygons_have_none():
    assert self_intersections(0.5 * np.exp(2j * np.pi * np.arange(50) / 50)) == 0
    assert self_intersections(shapes.get("star", 300)) == 0


def test_figure_eight_and_pentagram():
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    eight = 0.5 * np.sin(t) + 0.3j * np.sin(2 * t)
    assert self_intersections(eight) == 1
    # pentagram drawn through every second vertex: five crossings
    pent = 0.6 * np.exp(2j * np.pi * 2 * np.arange(5) / 5)
    assert self_intersections(pent) == 5


def test_invariant_under_isometries():
    t = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    curve = 0.4 * np.exp(1j * t) * (1 + 0.3 * np.cos(3 * t)) + 0.1 * np.exp(4j * t)
    base = self_intersections(curve)
    moved = disc.mobius(disc.translation(0.9 + 0.3j), curve)
    assert self_intersections(moved) == base


def _euclidean_cross(p1, p2, p3, p4) -> bool:
    o = lambda a, b, c: np.sign(((b - a).conjugate() * (c - a)).imag)
    return o(p3, p4, p1) * o(p3, p4, p2) < 0 and o(p1, p2, p3) * o(p1, p2, p4) < 0


def test_geodesic_not_euclidean_edges():
    # near the boundary the geodesic a-b bows toward 0, well inside the Euclidean chord; a point
    # between the two is outside the arc, so the edge from it to -0.5 crosses the geodesic a-b
    # although the straight segments do not cross
    r = 0.999
    a, b = r + 0j, r * np.exp(1j * 1.0)
    g = disc.geodesic(a, b, 0.5)
    between = 0.5 * (g + 0.5 * (a + b))
    quad = np.array([a, b, between, -0.5 + 0j])
    assert not _euclidean_cross(a, b, between, -0.5 + 0j)
    assert self_intersections(quad) == 1
    # moved by an isometry the crossing stays
    assert self_intersections(disc.mobius(disc.translation(-0.3j), quad)) == 1


def _brute(z: np.ndarray) -> int:
    """Every pair of non-adjacent edges tested directly (Klein chords), O(n²) Python loop."""
    n = z.size
    k = 2 * z / (1 + np.abs(z) ** 2)
    a, b = k, np.roll(k, -1)
    count = 0
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            count += _euclidean_cross(a[i], b[i], a[j], b[j])
    return count


def test_sweep_matches_all_pairs_on_random_polygons():
    rng = np.random.default_rng(7)
    for m in (5, 17, 60):
        z = 0.9 * (rng.random(m) - 0.5 + 1j * (rng.random(m) - 0.5))
        assert self_intersections(z) == _brute(z)

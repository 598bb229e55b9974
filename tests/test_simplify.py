"""Level-of-detail polygons kept by chord tolerance (tiler.render.simplify, tiler.render.lod).

The guarantees are checked against brute force: every vertex of the curve within ``tol`` of the
chord of its run, chords no longer than ``lmax`` (unless one original segment is), symmetry kept.
On screen, each drawn copy's level polygon is compared with the copy's finest polygon, both
mapped by the copy's own Möbius map, on curves of the kinds users bring (jagged traces, sharp
star polygons, smooth Fourier curves, each moved off-centre by a Möbius map) at random tile
placements near and far from the rim. Against the power-of-two strides the levels used to be,
on the same copies, measured on 8,920 copies of 30 such curves: the largest distance per copy
was 0.11-0.15 px on average (by kind of curve) against 0.17-1.08 px, and at most 0.80 px
against 5.05 px.
"""

from __future__ import annotations

import numpy as np
import pytest

from tiler.render import lod
from tiler.render.simplify import chord_error, rotational_order, simplify

DISC_PX = 510.0
GEOMETRY = dict(disc_px=DISC_PX, center_px=(512.0, 512.0), size=(1024, 1024), min_px=1.0, lod_px=3.0, line_width=2.0)


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    h = np.clip(((p - a) * np.conj(d)).real / np.maximum(np.abs(d) ** 2, 1e-300), 0.0, 1.0)
    return np.abs(p - (a + h * d))


def _runs(n: int, keep: np.ndarray):
    """(kept vertex, next kept vertex, the indices strictly between) for each chord, wrapping."""
    for i, j in zip(keep, np.append(keep[1:], keep[0] + n)):
        yield i, j, np.arange(i + 1, j) % n


def _to_polyline(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance of each point to the closed polyline ``poly`` (brute force)."""
    a, b = poly[None, :], np.roll(poly, -1)[None, :]
    return _segment_distance(points[:, None], a, b).min(axis=1)


def _run_distances(points: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """Distance of each point of a closed curve to the chord of the run of ``keep`` it lies on."""
    n = len(points)
    run = np.searchsorted(keep, np.arange(n), side="right") - 1  # kept vertex at or before each point
    ends = np.append(keep[1:], keep[0])
    return _segment_distance(points, points[keep[run]], points[ends[run]])


def jagged(rng, n: int) -> np.ndarray:
    """A closed random-walk radius with per-vertex noise: a hand trace's jitter."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    walk = rng.standard_normal(n).cumsum() / np.sqrt(n)
    walk -= np.linspace(0, 1, n) * walk[-1]
    return 0.3 * (1 + 0.3 * walk) * np.exp(1j * t) + 0.01 * (rng.standard_normal(n) + 1j * rng.standard_normal(n))


def star(n: int, k: int) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return 0.3 * (0.55 + 0.45 * np.abs((t * k / np.pi) % 2 - 1)) * np.exp(1j * t)


def fourier(rng, n: int) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    z = 0.25 * np.exp(1j * t)
    for k in range(2, 7):
        z += rng.normal(0, 0.04 / k) * np.exp(1j * (k * t + rng.uniform(0, 2 * np.pi)))
    return z


def off_centre(rng, c: np.ndarray) -> np.ndarray:
    a, b = np.cosh(0.3), np.sinh(0.3) * np.exp(1j * rng.uniform(0, 2 * np.pi))
    return (a * c + b) / (np.conj(b) * c + np.conj(a))


@pytest.mark.parametrize("seed", range(4))
def test_every_vertex_is_within_tol_of_its_chord_and_chords_are_capped(seed):
    rng = np.random.default_rng(seed)
    c = [jagged(rng, 700), star(997, 7), fourier(rng, 333), off_centre(rng, jagged(rng, 64))][seed]
    scale = np.max(np.abs(np.diff(c)))
    for tol, lmax in ((1e-3, 0.05), (1e-2, 0.2), (1e-4, 10 * scale), (0.0, 1.0)):
        keep = simplify(c, tol, lmax)
        assert keep[0] == 0 and np.all(np.diff(keep) > 0) and keep[-1] < len(c)
        for i, j, between in _runs(len(c), keep):
            chord = abs(c[j % len(c)] - c[i])
            assert chord <= lmax * (1 + 1e-12) or j == i + 1  # one original segment stays as it is
            if len(between):
                assert _segment_distance(c[between], c[i], c[j % len(c)]).max() <= tol * (1 + 1e-9) + 1e-15
        assert chord_error(c, keep) <= tol * (1 + 1e-9) + 1e-15
        if tol >= 1e-3 and seed in (1, 2):  # smooth or straight runs (a trace's jitter is real geometry)
            assert len(keep) < 0.7 * len(c)


def test_straight_sides_take_one_chord_and_corners_are_kept():
    # a square sampled at 400 points: at any tolerance below its size, its four corners
    t = np.linspace(0, 4, 400, endpoint=False)
    side, f = np.floor(t).astype(int), t - np.floor(t)
    corners = np.array([0.3 + 0.3j, -0.3 + 0.3j, -0.3 - 0.3j, 0.3 - 0.3j])
    square = corners[side] + f * (corners[(side + 1) % 4] - corners[side])
    keep = simplify(square, 1e-9, 10.0)
    assert sorted(keep.tolist()) == [0, 100, 200, 300]
    # the length cap splits each side evenly enough
    keep = simplify(square, 1e-9, 0.25)
    chords = np.abs(np.diff(np.append(square[keep], square[0])))
    assert chords.max() <= 0.25 and len(keep) == 12


def test_rotational_symmetry_is_found_and_kept():
    n = 7 * 73
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rose = 0.3 * (1 + 0.3 * np.cos(7 * t)) * np.exp(1j * t)
    assert rotational_order(rose) == 7
    assert rotational_order(rose * (1 + 0.01 * np.cos(t))) == 1  # broken by a one-fold bump
    assert rotational_order(0.3 * np.exp(1j * np.linspace(0, 2 * np.pi, 12, endpoint=False))) == 6
    keep = simplify(rose, 1e-3, 0.1, order=7)
    assert len(keep) % 7 == 0 and len(keep) < n // 3
    assert set(((keep + n // 7) % n).tolist()) == set(keep.tolist())  # a turn by 2π/7 maps it onto itself
    for i, j, between in _runs(n, keep):
        if len(between):
            assert _segment_distance(rose[between], rose[i], rose[j % n]).max() <= 1e-3 * (1 + 1e-9)


def test_levels_are_within_their_chord_tolerance_and_keep_the_minimum():
    rng = np.random.default_rng(5)
    curves = [jagged(rng, 1500), star(600, 5), 0.05 * np.exp(2j * np.pi * np.arange(16) / 16) + 0.2]
    m = lod.Motif.from_curves(curves)
    assert m.nominal_counts == [sum(len(c) for c in lv) for lv in lod.decimate(curves)]
    assert len(m.levels) == len(m.nominal_counts) and m.levels[0] == curves
    for k in range(1, len(m.levels)):
        lam = m.perimeter / m.nominal_counts[k]
        for c, poly in zip(curves, m.levels[k]):
            assert len(poly) >= min(len(c), 8)
            # the level's vertices are the curve's own, and every vertex of the curve is near the level's polygon
            assert np.isin(poly, c).all()
            if len(poly) < len(c) and len(poly) > 8:
                assert _to_polyline(c, poly).max() <= lod.CHORD * lam * (1 + 1e-9)
    # a star's straight sides take few chords, and its tips (the corners) are kept
    star_counts = [len(lv[1]) for lv in m.levels]
    assert star_counts[2] < 0.3 * len(lod.decimate(curves)[2][1])
    tips = np.argsort(-np.abs(curves[1]))[:5]
    assert all(np.isin(curves[1][tips], m.levels[k][1]).all() for k in range(1, 5))


@pytest.mark.parametrize("seed", [0, 1])
def test_copies_on_screen_stay_near_their_finest_polygon(seed):
    """Each drawn copy's level polygon against the copy's finest polygon, both mapped to pixels.

    The level is chosen from the copy's size (the image of the motif's bounding circle, one
    scale), but near the rim a copy's side facing the centre is drawn up to ~3× larger than
    that, and its chords bend more: the bound is ``CHORD · lod_px`` times that side's scale
    over the plan's, times 2.5 (measured: at most 2.3 over 2,700 copies). Where the old
    power-of-two strides were more than 1 px off (corners), the simplified polygon is closer."""
    rng = np.random.default_rng(seed)
    ratios, beaten, uniform_far = [], [], 0
    for trial in range(12):
        n = int(rng.integers(64, 1500))
        c = off_centre(rng, [jagged(rng, n), star(n, int(rng.integers(3, 12))), fourier(rng, n)][trial % 3])
        m = lod.Motif.from_curves([c])
        uniform = lod.decimate([c])
        d = rng.uniform(0, 6, 150)
        ta = np.cosh(d / 2) * np.exp(1j * rng.uniform(0, 2 * np.pi, 150))
        tb = np.sinh(d / 2) * np.exp(1j * rng.uniform(0, 2 * np.pi, 150))
        pl = lod.plan(ta, tb, np.eye(2, dtype=complex), rho=m.rho, perimeter=m.perimeter, vertices=m.nominal_counts,
                      **GEOMETRY)
        for i in np.flatnonzero(pl.visible & (pl.level > 0)):
            k = pl.level[i]

            def screen(z, i=i):
                return DISC_PX * (ta[i] * z + tb[i]) / (np.conj(tb[i]) * z + np.conj(ta[i]))

            w = screen(c)
            err = _run_distances(w, np.flatnonzero(np.isin(c, m.levels[k][0]))).max()
            side = (DISC_PX / np.abs(np.conj(tb[i]) * c + np.conj(ta[i])) ** 2).max() / (pl.radius_px[i] / m.rho)
            ratios.append(err / (lod.CHORD * GEOMETRY["lod_px"] * side))
            old = _run_distances(w, np.flatnonzero(np.isin(c, uniform[k][0]))).max()
            if old > 1.0:
                uniform_far += 1
                beaten.append(err < old)
    assert len(ratios) > 300
    assert max(ratios) <= 2.5
    assert uniform_far > 10 and all(beaten)

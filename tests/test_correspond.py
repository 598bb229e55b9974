"""Automatic correspondence: common n, counterclockwise, start vertex by curvature cross-correlation."""

from __future__ import annotations

import numpy as np
import pytest

from core import correspond, disc, shapes, translate_along
from core.network import centroid
from core.correspond import (
    CRITERIA,
    best_shift,
    centred,
    counterclockwise,
    curvature_profile,
    distortion,
    signed_area,
    turning_function,
)



def _spacing(z: np.ndarray) -> float:
    return float(disc.dist(z, np.roll(z, -1)).max())


@pytest.mark.parametrize("criterion", CRITERIA)
@pytest.mark.parametrize("name, shift", [("heart", 17), ("bat", 101), ("fish", 1)])
def test_recovers_a_known_shift(name, shift, criterion):
    src = shapes.get(name, 160)
    tgt = np.roll(src, -shift)  # the same polygon starting 'shift' vertices later
    assert best_shift(src, tgt, criterion) == (-shift) % 160
    s, t = correspond(src, tgt, criterion=criterion)
    assert s.size == t.size == 160
    # correspond resamples both again, and the rolled polygon's arc positions differ from the
    # original's by less than an edge: matched vertices agree to within one spacing
    assert np.all(disc.dist(s, t) < _spacing(s))
    assert disc.dist(s[0], np.roll(t, 3)[0]) > _spacing(s)  # a wrong shift would not pass


def test_recovers_a_shift_of_a_dense_curve():
    dense = shapes.get("butterfly", 4000)
    m = 1234
    s, t = correspond(dense, np.roll(dense, -m), n=200)
    assert np.all(disc.dist(s, t) < _spacing(s))


def test_recovers_a_reversed_orientation_and_shift():
    src = shapes.get("bird", 128)
    tgt = np.roll(src[::-1], 40)  # clockwise and shifted
    assert signed_area(tgt) < 0
    s, t = correspond(src, tgt)
    assert signed_area(s) > 0 and signed_area(t) > 0
    assert np.all(disc.dist(s, t) < _spacing(s))


def _brute(a: np.ndarray, b: np.ndarray, criterion: str) -> np.ndarray:
    """D(s) by direct sums over every shift (no FFT)."""
    if criterion == "position":
        fa, fb = centred(a), centred(b)
        return np.array([np.sum(np.abs(fa - np.roll(fb, -s)) ** 2) for s in range(a.size)])
    fa, fb = (turning_function(a), turning_function(b)) if criterion == "turning" else (curvature_profile(a), curvature_profile(b))
    out = []
    for s in range(a.size):
        diff = fa - np.roll(fb, -s)
        if criterion == "turning":
            diff = diff - diff.mean()  # the best constant c is the mean difference
        out.append(np.sum(diff**2))
    return np.array(out)


@pytest.mark.parametrize("criterion", CRITERIA)
def test_shift_minimizes_the_stated_distortion_brute_force(criterion):
    a, b = correspond(shapes.get("star", 90), shapes.get("wolf", 90), criterion=criterion)
    brute = _brute(a, b, criterion)
    assert np.allclose(distortion(a, b, criterion), brute, rtol=1e-9, atol=1e-9)
    assert np.argmin(brute) == 0  # b already starts at the best shift


def test_centring_makes_position_matching_isometry_invariant():
    a = shapes.get("heart", 100)
    b = shapes.get("bird", 100)
    # the target moved far out along the diameter through its centroid: centring undoes the move
    # exactly (a move along another geodesic would leave a rotation, the holonomy of the two moves)
    c = centroid(b)
    far = translate_along(b, np.angle(c), 4.0)
    assert abs(centroid(far)) > 0.95
    assert np.allclose(centred(far), centred(b), atol=1e-9)
    assert best_shift(a, far) == best_shift(a, b)
    assert np.allclose(distortion(a, far), distortion(a, b), atol=1e-8)


def test_turning_function_is_periodic_and_exact_under_shifts():
    z = shapes.get("fish", 120)
    th = turning_function(z)
    shifted = turning_function(np.roll(z, -30))
    # a shift only re-bases the profile by a constant
    diff = np.roll(th, -30) - shifted
    assert np.ptp(diff) < 1e-9
    assert abs(th[-1]) < 1e-9  # periodic: back to 0 after the full turn


def test_layout_aligned_head_to_head():
    # both silhouettes start on their axis of symmetry at the top (bat's head, butterfly's head):
    # position matching keeps that start; the shape-only criteria do not (module docstring)
    a, b = correspond(shapes.get("bat", 256), shapes.get("butterfly", 256))
    assert b[0].imag > 0 and abs(b[0].real) < 0.05
    assert best_shift(a, b, "curvature") not in (0, 1, 255)


def test_common_n_and_default_n():
    a = shapes.outline("heart")[0] * 0.02  # dense (2048 points), Euclidean scale into the disc
    b = shapes.get("circle", 50)
    s, t = correspond(a, b, n=77)
    assert s.shape == t.shape == (77,)
    s, t = correspond(a, b)
    assert s.size == t.size == 2048


def test_symmetric_target_ties_go_to_the_nearest_start():
    src = shapes.get("heart", 64)
    circle = 0.5 * np.exp(2j * np.pi * np.arange(64) / 64)
    s, t = correspond(src, circle, criterion="turning")
    # every shift of a circle has the same turning function: the start nearest the source's wins
    assert disc.dist(s[0], t[0]) == pytest.approx(np.min(disc.dist(s[0], circle)), abs=1e-12)


def test_counterclockwise_keeps_start():
    z = shapes.get("fish", 50)[::-1]
    c = counterclockwise(z)
    assert c[0] == z[0] and signed_area(c) > 0


def test_bad_input_named():
    with pytest.raises(ValueError, match="target: degenerate"):
        correspond(shapes.get("heart", 20), np.zeros(5))


def test_orientation_is_right_for_a_tiny_curve_at_the_rim():
    # a counterclockwise circle of Euclidean radius 1e-10 near the rim, off the axes: the shoelace about the
    # origin cancels to rounding noise there; about the first vertex it is exact
    from core.correspond import counterclockwise, signed_area

    k = np.arange(200)
    z = (1 - 1e-9 - 2e-10) * np.exp(0.25j * np.pi) + 1e-10 * np.exp(2j * np.pi * k / 200)
    area = np.pi * 1e-20
    assert signed_area(z) == pytest.approx(area, rel=1e-3)
    assert signed_area(z[::-1]) == pytest.approx(-area, rel=1e-3)
    assert np.array_equal(counterclockwise(z), z)

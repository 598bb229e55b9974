"""Views: recentring keeps the picture and the colours; a million compositions do not drift."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from core import disc
from tiler.group.tiles import tiles
from tiler.group.view import View, recenter


def test_recenter_splits_the_view_into_a_symmetry_and_a_small_residual():
    p, q = 7, 3
    V = disc.inverse(disc.translation(0.97 + 0.1j)) @ disc.rotation_matrix(1.0)
    G, W = recenter(V, p, q)
    # view = residual · tile⁻¹, the residual's centre lies in the central tile
    assert np.allclose(W @ disc.inverse(G), V, atol=1e-9 * np.abs(V).max()) or np.allclose(
        -W @ disc.inverse(G), V, atol=1e-9 * np.abs(V).max()
    )
    centre = -W[0, 1] / W[0, 0]
    assert abs(centre) < math.tanh(0.5 * 2.0)
    # G is a symmetry: the picture (tile centres seen through the view) is the same
    r = 3.0
    seen_v = disc.mobius(V, tiles(p, q, radius=r, view=V).centers)
    seen_w = disc.mobius(W, tiles(p, q, radius=r, view=W).centers)
    key = lambda zs: set(zip(np.round(zs.real * 1e6).astype(int), np.round(zs.imag * 1e6).astype(int)))  # noqa: E731
    assert key(seen_v) == key(seen_w)


def test_view_colours_survive_recentring():
    p, q = 7, 3
    v = View(p, q)
    step = 0.04 + 0.02j
    T = disc.translation(step)

    def picture(view):
        t = tiles(p, q, radius=3.0, view=view)
        return disc.mobius(view.matrix, t.centers), t.colors

    seen, col = picture(v)
    changed = 0
    for _ in range(60):
        n = v.recentrings
        v.pan(step)
        seen2, col2 = picture(v)
        changed += v.recentrings != n
        # every tile near the screen centre moved by the pan keeps its colour
        moved = disc.mobius(T, seen)
        near = np.abs(moved) < 0.75
        assert near.sum() >= 5
        j = np.argmin(np.abs(moved[near][:, None] - seen2[None, :]), axis=1)
        assert np.allclose(seen2[j], moved[near], atol=1e-9)
        assert np.array_equal(col2[j], col[near])
        seen, col = seen2, col2
    assert changed >= 3  # the walk crossed several tiles and recentred each time


def test_million_compositions_do_not_drift():
    v = View(7, 3)
    n = 1_000_000
    theta = 2 * math.pi / n
    rot = (cmath.exp(0.5j * theta), 0j)
    for _ in range(n):
        v.compose(rot)
    a, b = v.matrix[0, 0], v.matrix[0, 1]
    assert abs(abs(a) ** 2 - abs(b) ** 2 - 1) < 1e-12
    # a full turn is −I in SU(1,1); the phase error is only what rounding of the step allows
    assert abs(abs(a) - 1) < 1e-12 and abs(b) < 1e-12
    assert abs(a + 1) < 1e-9


def test_million_mixed_pans_and_rotations_do_not_drift():
    # pairs "pan by z, then rotate by θ after panning back": each pair is exactly R(θ)
    v = View(5, 4)
    z = 0.1 + 0.05j
    s = 1 / math.sqrt(1 - abs(z) ** 2)
    forward, back = (s + 0j, s * z), (s + 0j, -s * z)
    e = cmath.exp(0.5j * 1e-5)
    back_rot = (e * back[0], e * back[1])  # R(θ)·T(−z)
    pairs = 500_000
    for _ in range(pairs):
        v.compose(forward)
        v.compose(back_rot)
    assert v.recentrings == 0
    a, b = v.matrix[0, 0], v.matrix[0, 1]
    assert abs(abs(a) ** 2 - abs(b) ** 2 - 1) < 1e-12
    want = cmath.exp(0.5j * 1e-5 * pairs)
    assert min(abs(a - want), abs(a + want)) < 1e-9 and abs(b) < 1e-9


def test_long_pan_keeps_the_view_bounded():
    v = View(5, 4)
    for _ in range(20000):
        v.pan(0.02)
        v.rotate(1e-3)
    a, b = v.matrix[0, 0], v.matrix[0, 1]
    assert abs(abs(a) ** 2 - abs(b) ** 2 - 1) < 1e-12
    assert abs(v.center) < 0.6 and v.recentrings > 50
    with pytest.raises(ValueError, match="unit disc"):
        v.pan(1.5)

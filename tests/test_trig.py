"""core.trig: branch-free sin/cos against libm, and the rotations the prefix products use."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core import trig
from core.polygon import prefix_into


def _ulps(x: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.abs(x - ref) / np.spacing(np.maximum(np.abs(ref), np.finfo(float).tiny))


def _rotations(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = theta.size
    ch, sh = np.full(n, 1.0), np.full(n, 1.0)
    ma, mb = np.empty(n, np.complex128), np.empty(n, np.complex128)
    trig.half_angle_rotations(theta, ch, sh, ma, mb)
    return ma.real, ma.imag  # cos(θ/2), sin(θ/2)


def test_within_one_ulp_of_libm_on_random_tiny_and_quadrant_angles():
    rng = np.random.default_rng(7)
    half = np.concatenate([
        rng.uniform(-1.75, 1.75, 100_000),            # the closing problem's angles, halved
        rng.uniform(-2000.0, 2000.0, 20_000),         # many turns
        10.0 ** rng.uniform(-300, -5, 2_000) * rng.choice([-1, 1], 2_000),
        np.arange(-64, 65) * (math.pi / 4),            # quadrant boundaries, where the reduction switches
        np.nextafter(np.arange(-8, 9) * (math.pi / 2), np.inf),
        [0.0, -0.0, 5e-324],
    ])
    c, s = _rotations(2.0 * half)
    ref_c = np.array([math.cos(x) for x in half])
    ref_s = np.array([math.sin(x) for x in half])
    assert _ulps(c, ref_c).max() <= 1.0
    assert _ulps(s, ref_s).max() <= 1.0


def test_huge_and_non_finite_angles_fall_back_to_libm():
    half = np.array([1e6, -3e7, 1e300, np.inf, -np.inf, np.nan, 0.25])
    c, s = _rotations(2.0 * half)
    with np.errstate(invalid="ignore"):
        np.testing.assert_array_equal(c, np.cos(half))
        np.testing.assert_array_equal(s, np.sin(half))


@pytest.mark.parametrize("n", [3, 17, 1000])
def test_prefix_products_match_the_matrix_product(n):
    """``P_k`` from the vectorized rotations against the 2×2 complex matrices multiplied out."""
    rng = np.random.default_rng(n)
    theta = rng.uniform(-math.pi, math.pi, n)
    d = rng.uniform(0.0, 0.5, n)
    ch, sh = np.cosh(0.5 * d), np.sinh(0.5 * d)
    pa, pb = np.empty(n + 1, np.complex128), np.empty(n + 1, np.complex128)
    prefix_into(theta, ch, sh, pa, pb, np.empty(n, np.complex128), np.empty(n, np.complex128))
    p = np.eye(2, dtype=np.complex128)
    for k in range(n):
        r = np.diag([np.exp(0.5j * theta[k]), np.exp(-0.5j * theta[k])])
        l = np.array([[ch[k], sh[k]], [sh[k], ch[k]]], dtype=np.complex128)
        p = p @ r @ l
        scale = np.abs(p).max()
        assert abs(pa[k + 1] - p[0, 0]) <= 1e-13 * scale * (k + 1)
        assert abs(pb[k + 1] - p[0, 1]) <= 1e-13 * scale * (k + 1)

"""Parametric test curves of core's own (benchmarks and tests): all counterclockwise, closed
implicitly, vertex 0 at the top of the curve (polar angle π/2 about its centre) so that pairs are
aligned by angle, and sampled uniformly by hyperbolic arc length.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from core import disc

__all__ = ["star", "heart", "blob", "ellipse", "sample_by_arc_length", "PAIRS", "pair"]

Complex = NDArray[np.complex128]


def sample_by_arc_length(dense: Complex, n: int) -> Complex:
    """``n`` points of the closed polyline ``dense`` evenly spaced in hyperbolic arc length, from ``dense[0]``."""
    z = np.asarray(dense, dtype=np.complex128)
    seg = disc.dist(z, np.roll(z, -1))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    targets = np.arange(n) * (s[-1] / n)
    k = np.clip(np.searchsorted(s, targets, side="right") - 1, 0, z.size - 1)
    frac = (targets - s[k]) / seg[k]
    return disc.geodesic(z[k], np.roll(z, -1)[k], frac)


def _polar_outline(r, n_dense: int = 20000) -> Complex:
    phi = np.pi / 2 + np.linspace(0.0, 2 * np.pi, n_dense, endpoint=False)
    return r(phi) * np.exp(1j * phi)


def star(n: int, points: int = 5, outer: float = 0.7, inner: float = 0.3, center: complex = 0j) -> Complex:
    """A sharp star: straight Euclidean sides between ``points`` tips and as many inner corners."""
    k = np.arange(2 * points)
    corners = np.where(k % 2 == 0, outer, inner) * np.exp(1j * (np.pi / 2 + np.pi * k / points))
    m = 4000 // (2 * points)
    f = np.arange(m) / m
    dense = (corners[:, None] * (1 - f) + np.roll(corners, -1)[:, None] * f).ravel()
    return sample_by_arc_length(dense + center, n)


def heart(n: int, scale: float = 0.04, center: complex = -0.05j) -> Complex:
    """The classic heart ``(16 sin³ s, 13 cos s − 5 cos 2s − 2 cos 3s − cos 4s)``, cusp at the bottom."""
    s = np.linspace(0.0, 2 * np.pi, 20000, endpoint=False)
    x = -16 * np.sin(s) ** 3  # minus: counterclockwise from the top
    y = 13 * np.cos(s) - 5 * np.cos(2 * s) - 2 * np.cos(3 * s) - np.cos(4 * s)
    return sample_by_arc_length(scale * (x + 1j * y) + center, n)


def blob(n: int, radius: float = 0.5, wobble: float = 0.25, lobes: int = 3, center: complex = 0j) -> Complex:
    """A smooth star-shaped blob ``r = radius (1 + wobble cos(lobes (φ − π/2)))``."""
    dense = _polar_outline(lambda phi: radius * (1 + wobble * np.cos(lobes * (phi - np.pi / 2))))
    return sample_by_arc_length(dense + center, n)


def ellipse(n: int, a: float = 0.6, b: float = 0.35, center: complex = 0j) -> Complex:
    """An ellipse with semi-axes ``a`` (x) and ``b`` (y)."""
    phi = np.pi / 2 + np.linspace(0.0, 2 * np.pi, 20000, endpoint=False)
    return sample_by_arc_length(a * np.cos(phi) + 1j * b * np.sin(phi) + center, n)


#: Benchmark pairs: a smooth one and a sharp one (docs/maths.md §5: the hard case for Alg. 2).
PAIRS = {
    "ellipse-blob": (ellipse, blob),
    "star-heart": (star, heart),
}


def pair(name: str, n: int) -> tuple[Complex, Complex]:
    """Source and target of the benchmark pair ``name`` with ``n`` vertices each."""
    a, b = PAIRS[name]
    return a(n), b(n)

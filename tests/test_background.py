"""The outside of the disc: flat rectangles that stay clear of the circle, a ring that covers
what they leave, and the picture they paint against the disc shader's formula."""

from __future__ import annotations

import numpy as np
import pytest

from tiler.render import background
from tiler.render.renderer import Renderer
from tiler.render.style import Style

CASES = [
    (510.0, (512.0, 512.0), (1024, 1024)),  # the default frame
    (178.0, (320.0, 180.0), (640, 360)),  # wide: rows above and below the disc
    (22.0, (32.0, 24.0), (64, 48)),
    (3.5, (8.0, 8.0), (16, 16)),  # tiny
    (2000.0, (-300.0, 2100.0), (700, 500)),  # a window of a larger image, its centre outside
    (997.3, (1001.7, -40.2), (512, 300)),  # a window on the disc's edge
]


def _covered(tris: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Pixels whose centre lies inside (or on the edge of) any of the triangles ``(3 N, 2)``."""
    w, h = size
    y, x = np.mgrid[0:h, 0:w] + 0.5
    out = np.zeros((h, w), bool)
    for a, b, c in tris.astype(np.float64).reshape(-1, 3, 2):
        lo = np.floor(np.minimum(np.minimum(a, b), c)).astype(int)
        hi = np.ceil(np.maximum(np.maximum(a, b), c)).astype(int)
        x0, y0 = max(lo[0], 0), max(lo[1], 0)
        x1, y1 = min(hi[0], w), min(hi[1], h)
        if x1 <= x0 or y1 <= y0:
            continue
        px, py = x[y0:y1, x0:x1], y[y0:y1, x0:x1]

        def side(p, q):
            return (q[0] - p[0]) * (py - p[1]) - (q[1] - p[1]) * (px - p[0])

        s1, s2, s3 = side(a, b), side(b, c), side(c, a)
        inside = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))
        out[y0:y1, x0:x1] |= inside
    return out


@pytest.mark.parametrize("radius, center, size", CASES)
def test_rectangles_stay_outside_and_with_the_ring_cover_the_outside(radius, center, size):
    rects, ring = background.outside_disc(radius, center, size)
    w, h = size
    y, x = np.mgrid[0:h, 0:w] + 0.5
    r = np.hypot(x - center[0], y - center[1])
    flat = _covered(rects, size)
    both = flat | _covered(ring, size)
    # every pixel a rectangle paints is the background under the disc shader (r >= R + 1/2)
    assert not np.any(flat & (r < radius + 0.5 + 0.25))
    # every pixel the disc shader would not leave in the disc's colour is painted
    assert np.all(both[r > radius - 0.5 - 0.25])
    # and the ring stays thin: the rectangles paint all but a band a few pixels wide
    assert np.all(flat[r > radius + 1.0 + background.RING + 1.0])


def _disc_formula(size, radius, center, bg, disc) -> np.ndarray:
    w, h = size
    y, x = np.mgrid[0:h, 0:w] + 0.5
    inside = np.clip(radius - np.hypot(x - center[0], y - center[1]) + 0.5, 0.0, 1.0)[..., None]
    return (np.asarray(bg) * (1.0 - inside) + np.asarray(disc) * inside) * 255.0


@pytest.mark.gl
@pytest.mark.parametrize("size, margin", [((640, 360), 2.0), ((301, 299), 25.0), ((40, 90), 3.0)])
def test_background_is_the_disc_shaders_formula_everywhere(size, margin):
    style = Style(fill=False, outlines=False, boundary=False, margin_px=margin,
                  background=(0.8, 0.1, 0.3, 1.0), disc_color=(0.1, 0.7, 0.9, 1.0))
    with Renderer(size, style=style) as r:
        img = r.frame(np.array([0.01, 0.01j, -0.01]), _one_tile()).astype(float)
        radius, center = r.geometry()
    want = _disc_formula(size, radius, center, style.background, style.disc_color)[::-1]  # top row first
    assert np.max(np.abs(img - want)) <= 1.0


def _one_tile():
    from types import SimpleNamespace

    return SimpleNamespace(a=np.array([1.0 + 0j]), b=np.array([0j]), reflected=np.zeros(1, bool), colors=np.zeros(1, int))

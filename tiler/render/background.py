"""The geometry that paints the background outside the disc: flat rectangles and a thin ring.

The renderer clears the framebuffer to the disc's colour and then paints only the outside of the
disc, with blending off. Only a ring a few pixels wide about the circle needs the disc shader
(``shaders/disc.glsl``, which anti-aliases the circle by each pixel's distance from the centre);
everything further out is the background colour, which the same file compiled with ``OUTSIDE``
writes without any arithmetic. On llvmpipe that matters: the disc shader costs about 3.5 times a
constant colour per pixel (23 against 6.5 ns at 1024², measured), and the outside of a 1024²
disc is 230,000 pixels.

:func:`outside_disc` covers the outside with axis-aligned rectangles that never reach the circle
of radius ``R + 1`` (so each of their pixels is the background exactly), in bands: horizontal
bands on the left and right of the disc, vertical ones above and below it, and the four corners.
What the rectangles leave out lies between that circle and one :data:`RING` pixels further out,
and the ring polygon, from 2 px inside the circle to beyond it, covers it (each band is made thin
enough for that: ``d1² − d0² <= (R + 1 + RING)² − (R + 1)²`` for its distances ``d0 < d1`` from the
centre line). Rectangles and ring may overlap: both write the same colour there.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["RING", "outside_disc"]

#: Width in pixels of the ring beyond the circle of radius R + 1 that the disc shader draws.
RING = 12.0


def _bands(lo: float, hi: float, room: float) -> NDArray[np.float64]:
    """Band edges ``lo = d_0 < d_1 < … = hi`` with ``d_{k+1}² − d_k² <= room`` (at least 1 px each)."""
    edges = [lo]
    while edges[-1] < hi:
        d = edges[-1]
        edges.append(min(d + max(math.sqrt(d * d + room) - d, 1.0), hi))
    return np.asarray(edges)


def _triangles(rects: NDArray[np.float64]) -> NDArray[np.float32]:
    """Two triangles per rectangle ``(x0, y0, x1, y1)``, as (6 N, 2) float32 vertices."""
    x0, y0, x1, y1 = rects.T
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)]
    return np.stack([np.stack(c, axis=-1) for c in corners], axis=1).reshape(-1, 2).astype(np.float32)


def outside_disc(radius: float, center: tuple[float, float], size: tuple[int, int]) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """Triangles that paint the outside of the disc in a framebuffer (module docstring).

    Parameters
    ----------
    radius : float
        The disc's radius in pixels.
    center : (float, float)
        Its centre in the framebuffer's pixels (it may lie outside the framebuffer: a window of
        a larger image).
    size : (int, int)
        The framebuffer's width and height in pixels.

    Returns
    -------
    rects : (6 N, 2) float32
        Rectangles in framebuffer pixels, clipped to it, that stay outside the circle of radius
        ``radius + 1``: to be drawn in the background colour.
    ring : (6 M, 2) float32
        The ring from ``radius − 2`` (a polygon inside that circle) to beyond
        ``radius + 1 + RING`` (a polygon outside it): to be drawn by the disc shader.
    """
    cx, cy = float(center[0]), float(center[1])
    w, h = float(size[0]), float(size[1])
    flat = float(radius) + 1.0  # the disc shader gives the background from radius + 1/2 out
    outer = flat + RING
    lim = flat / math.sqrt(2.0)
    big = 2.0 * (w + h + abs(cx) + abs(cy)) + 4.0 * outer  # beyond the framebuffer on every side
    edges = _bands(0.0, lim, outer * outer - flat * flat)
    d0, d1 = edges[:-1], edges[1:]
    reach = np.sqrt(np.maximum(flat * flat - d0 * d0, 0.0))  # the circle's extent at the band's inner edge
    rects = []
    for s in (-1.0, 1.0):
        lo_y, hi_y = (cy + d0, cy + d1) if s > 0 else (cy - d1, cy - d0)
        lo_x, hi_x = (cx + d0, cx + d1) if s > 0 else (cx - d1, cx - d0)
        rects += [np.column_stack([np.full_like(lo_y, -big), lo_y, cx - reach, hi_y]),  # left
                  np.column_stack([cx + reach, lo_y, np.full_like(lo_y, big), hi_y]),  # right
                  np.column_stack([lo_x, np.full_like(lo_x, -big), hi_x, cy - reach]),  # below
                  np.column_stack([lo_x, cy + reach, hi_x, np.full_like(lo_x, big)])]  # above
    rects.append(np.array([[-big, -big, cx - lim, cy - lim], [cx + lim, -big, big, cy - lim],
                           [-big, cy + lim, cx - lim, big], [cx + lim, cy + lim, big, big]]))
    r = np.concatenate(rects)
    r[:, [0, 2]] = np.clip(r[:, [0, 2]], 0.0, w)
    r[:, [1, 3]] = np.clip(r[:, [1, 3]], 0.0, h)
    r = r[(r[:, 2] > r[:, 0]) & (r[:, 3] > r[:, 1])]
    # the ring: chords of at most ~1 px sagitta on its outer polygon
    n = max(32, int(math.ceil(math.pi / math.acos(max(1.0 - 1.0 / outer, -1.0)))))
    n = min(n, 4096)
    ang = 2.0 * np.pi * np.arange(n + 1) / n
    e = np.exp(1j * ang)
    inner = max(float(radius) - 1.0, 0.0) * e
    out = outer / math.cos(math.pi / n) * e
    quad = np.stack([inner[:-1], out[:-1], out[1:], inner[:-1], out[1:], inner[1:]], axis=1).ravel() + complex(cx, cy)
    ring = np.column_stack([quad.real, quad.imag]).astype(np.float32)
    return _triangles(r), ring

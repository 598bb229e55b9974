"""Curves in the Poincaré disc as plain SVG text, for notebooks (``_repr_svg_``) and quick looks.

Core draws no pixels and imports no imaging library: the picture is the unit circle and each
curve as a closed polyline, in a square viewBox where the disc is centred, y pointing up as in
the disc (the SVG's y axis is flipped).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["curves_svg"]

#: Curve strokes, cycled for a network (Okabe–Ito, legible for colour-blind readers).
COLORS = ("#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9")


def curves_svg(curves: ArrayLike | Sequence[ArrayLike], *, size: int = 320, stroke_width: float = 1.5) -> str:
    """SVG text of closed curves in the disc.

    Parameters
    ----------
    curves : complex array (n,) or a sequence of them
        Closed implicitly (the last vertex joins the first).
    size : int
        Width and height of the picture in pixels.
    stroke_width : float
        Curve stroke width in pixels.

    Returns
    -------
    str
        A complete ``<svg>`` document: the unit circle, then one ``<path>`` per curve.
    """
    arr = np.asarray(curves) if not isinstance(curves, (list, tuple)) else None
    if arr is not None and arr.ndim == 1:
        items = [arr]
    else:
        items = [np.asarray(c) for c in curves]
    size = int(size)
    if size <= 0:
        raise ValueError(f"size must be a positive number of pixels, got {size}")
    half = 0.5 * size
    radius = half - 4.0  # room for the circle's stroke
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" viewBox="0 0 {size} {size}">',
        f'<circle cx="{half:g}" cy="{half:g}" r="{radius:g}" fill="#ffffff" stroke="#444444" stroke-width="1"/>',
    ]
    for k, c in enumerate(items):
        z = np.asarray(c, dtype=np.complex128).ravel()
        if len(z) < 2 or not np.all(np.isfinite(z)):
            raise ValueError(f"curve {k} needs at least 2 finite vertices, got {len(z)}")
        x = half + radius * z.real
        y = half - radius * z.imag
        d = "M" + " L".join(f"{a:.3f} {b:.3f}" for a, b in zip(x, y)) + " Z"
        out.append(
            f'<path d="{d}" fill="none" stroke="{COLORS[k % len(COLORS)]}" '
            f'stroke-width="{stroke_width:g}" stroke-linejoin="round"/>'
        )
    out.append("</svg>")
    return "\n".join(out) + "\n"

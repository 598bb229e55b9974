"""Print-size stills: images larger than the GL's framebuffer, supersampling, transparency.

A still larger than the renderer's largest framebuffer is drawn as a grid of windows of one
:class:`~tiler.render.renderer.Renderer`: each window is the same W×H image seen through an
offset (:attr:`Renderer.window`), with culling and level of detail decided for the whole image,
so the windows meet without a seam and the stitched image is the one a large enough framebuffer
would have drawn. Supersampling draws at ``N`` times the size with every pixel measure of the
style (line widths, margin, culling and level-of-detail thresholds) times ``N`` and averages
each N×N block, window by window, so memory stays the final image's. The size limit itself is
:data:`tiler.defaults.MAX_SIDE`, checked against the memory the image needs by
:func:`tiler.defaults.check_still_memory`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from tiler.defaults import check_still_memory
from tiler.render.style import Style

__all__ = ["TRANSPARENCY", "render_large", "supersampled_style", "transparent_style", "max_window"]

#: What a transparent still leaves out: the outside of the disc, or also the disc's own colour.
TRANSPARENCY = ("outside", "all")

#: Side of the windows a large still is drawn in (smaller where the GL allows less).
WINDOW = 4096

#: Style fields measured in pixels, scaled with the supersampling factor.
PIXEL_FIELDS = ("line_width", "edge_width", "boundary_width", "margin_px", "min_tile_px", "lod_px")


def supersampled_style(style: Style, factor: int) -> Style:
    """The style that draws at ``factor`` times the size what ``style`` draws at 1×."""
    return style.with_(**{name: getattr(style, name) * factor for name in PIXEL_FIELDS})


def transparent_style(style: Style, disc: bool = False) -> Style:
    """``style`` with a transparent background outside the disc (and inside it if ``disc``)."""
    changes: dict[str, Any] = {"background": (*style.background[:3], 0.0)}
    if disc:
        changes["disc_color"] = (*style.disc_color[:3], 0.0)
    return style.with_(**changes)


def max_window(ctx: Any) -> int:
    """The largest square window the context's framebuffers hold, capped at :data:`WINDOW`."""
    limits = [WINDOW]
    info = getattr(ctx, "info", {}) or {}
    for key in ("GL_MAX_TEXTURE_SIZE", "GL_MAX_RENDERBUFFER_SIZE", "GL_MAX_VIEWPORT_DIMS"):
        value = info.get(key)
        if value:
            limits.append(int(min(value)) if isinstance(value, (tuple, list)) else int(value))
    return min(limits)


def render_large(
    motifs: Any,
    tiles: Any,
    size: tuple[int, int],
    *,
    view: Any = None,
    style: Style | None = None,
    supersample: int = 1,
    window: int | None = None,
    ctx: Any = None,
    model: Any = None,
) -> NDArray[np.uint8]:
    """Render a still of any size up to :data:`tiler.defaults.MAX_SIDE`, in windows, stitched.

    Parameters
    ----------
    motifs, tiles, view : as :meth:`Renderer.frame`
    size : (int, int)
        Width and height of the final image.
    style : Style, optional
        Appearance at the final size (supersampling scales its pixel measures itself).
    supersample : int
        Draw at this many times the size and average each block (1 = off).
    window : int, optional
        Side of the windows drawn (default: the GL's limit, at most :data:`WINDOW`); the result
        does not depend on it beyond float rounding.
    ctx : moderngl context, optional
    model : projection model, optional
        As :meth:`Renderer.frame` (default: the disc).

    Returns
    -------
    (h, w, 4) uint8 RGBA array, top row first.
    """
    from tiler.render.renderer import Renderer

    w, h = (int(v) for v in size)
    n = int(supersample)
    if n < 1 or n != supersample:
        raise ValueError(f"supersample must be a whole number >= 1, got {supersample!r}")
    check_still_memory((w, h), supersample=n)
    style = style or Style()
    drawn_style = supersampled_style(style, n) if n > 1 else style
    big_w, big_h = w * n, h * n
    out = np.empty((h, w, 4), np.uint8)
    renderer = Renderer((1, 1), style=drawn_style, ctx=ctx)
    try:
        side = max_window(renderer.ctx) if window is None else int(window)
        side -= side % n  # whole output pixels per window
        if side < n:
            raise ValueError(f"window must hold at least one {n}x{n} block, got {window}")
        tw, th = min(side, big_w), min(side, big_h)
        renderer.resize((tw, th))
        for y in range(0, big_h, th):
            for x in range(0, big_w, tw):
                renderer.window = ((big_w, big_h), (x, y))
                part = renderer.frame(motifs, tiles, view=view, style=drawn_style, model=model)
                part = part[: big_h - y, : big_w - x]
                if n > 1:
                    part = _box_average(part, n)
                out[y // n : y // n + part.shape[0], x // n : x // n + part.shape[1]] = part
    finally:
        renderer.release()
    return out


def _box_average(image: NDArray[np.uint8], n: int) -> NDArray[np.uint8]:
    """Each n×n block's mean, rounded (colour weighted by alpha, so that a transparent
    background's colour does not bleed into the edge of the disc)."""
    h, w = image.shape[0] // n, image.shape[1] // n
    blocks = image[: h * n, : w * n].reshape(h, n, w, n, 4).astype(np.float32)
    alpha = blocks[..., 3:4]
    a_sum = alpha.sum(axis=(1, 3))
    rgb = np.where(a_sum > 0, (blocks[..., :3] * alpha).sum(axis=(1, 3)) / np.maximum(a_sum, 1e-6), blocks[..., :3].mean(axis=(1, 3)))
    out = np.empty((h, w, 4), np.uint8)
    out[..., :3] = np.clip(np.rint(rgb), 0, 255)
    out[..., 3] = np.clip(np.rint(a_sum[..., 0] / (n * n)), 0, 255)
    return out

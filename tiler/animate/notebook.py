"""Notebook display: scenes, tiles and images as PNG bytes, rendered offscreen (EGL, no display).

Jupyter shows an object through its ``_repr_png_`` / ``_repr_svg_``: :class:`tiler.Scene` as
its still at its own ``t``, :class:`tiler.Tiles` as the coloured tiling with its edges, and
:class:`core.Blend` as the polygon in the disc (SVG). Those methods delegate here lazily, so
nothing touches GL before a picture is asked for. :func:`show` wraps anything of the kind in
a :class:`Picture` (for a cell's last line, or ``IPython.display.display``).

One offscreen renderer is kept for the kernel's lifetime and resized per picture: making a GL
context for each of a notebook's pictures would cost more than drawing them.
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tiler.animate.animation import Animation, as_scene
from tiler.animate.scene import Scene
from tiler.defaults import STILL_SIZE

__all__ = ["TILES_SIZE", "Picture", "draw", "png", "png_bytes", "show", "still", "tiles_image"]

#: Size of a displayed :class:`tiler.Tiles` (it carries no image size of its own).
TILES_SIZE = (512, 512)

_shared: dict[str, Any] = {}


def _renderer(size: tuple[int, int]) -> Any:
    """The kernel's offscreen renderer, resized to ``size``."""
    from tiler.render.renderer import Renderer

    r = _shared.get("renderer")
    if r is None:
        r = _shared["renderer"] = Renderer(size)
    elif tuple(r.size) != tuple(size):
        with r.ctx:  # its buffers are released in its own context
            r.resize(size)
    return r


def draw(size: tuple[int, int], motifs: Any, tiles: Any, view: Any = None, style: Any = None,
         model: Any = None) -> NDArray[np.uint8]:
    """:meth:`tiler.Renderer.frame` on the kernel's renderer, its context made current first (a
    still written meanwhile by another renderer leaves its own context current)."""
    r = _renderer(size)
    with r.ctx:
        return r.frame(motifs, tiles, view=view, style=style, model=model)


def png_bytes(image: NDArray[np.uint8]) -> bytes:
    """An (h, w, 3|4) uint8 image encoded as PNG."""
    import imageio.v3 as iio

    arr = np.ascontiguousarray(image)
    if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise ValueError(f"an image is (height, width, 3 or 4) uint8, got {arr.dtype} {arr.shape}")
    buf = io.BytesIO()
    iio.imwrite(buf, arr, extension=".png")
    return buf.getvalue()


def still(
    scene: Scene | str | os.PathLike | Mapping[str, Any] | None = None,
    *,
    t: float | None = None,
    size: tuple[int, int] | None = None,
) -> NDArray[np.uint8]:
    """The scene's still at ``t`` (default: its own ``t``) as an (h, w, 4) image, as ``tiler still``."""
    scene = as_scene(scene)
    size = tuple(size or scene.size or STILL_SIZE)
    anim = Animation(scene, size, strict=True)
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    return draw(size, anim.still(scene.t if t is None else t, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)


def tile_polygon(p: int, q: int, per_side: int = 16) -> NDArray[np.complex128]:
    """The central tile's boundary: its p geodesic sides, ``per_side`` points each (closed implicitly)."""
    from core import disc, regular

    s = np.arange(per_side) / per_side
    return np.concatenate([disc.geodesic(regular.vertex(p, q, k), regular.vertex(p, q, k + 1), s) for k in range(p)])


def tiles_image(tiles: Any, *, size: tuple[int, int] = TILES_SIZE, style: Any = None) -> NDArray[np.uint8]:
    """Tiles drawn as the coloured tiling with its edges (the tile polygon is the motif), (h, w, 4)."""
    from tiler.render.style import Style

    style = style or Style(outlines=False, edges=True)
    return draw(tuple(size), tile_polygon(tiles.p, tiles.q), tiles, view=tiles.view, style=style)


@dataclass(frozen=True)
class Picture:
    """An image (and optionally its SVG) that Jupyter displays; ``image`` is (h, w, 4) uint8 or None."""

    image: NDArray[np.uint8] | None = None
    svg: str | None = None

    @property
    def size(self) -> tuple[int, int] | None:
        """(width, height) of the raster image, or None."""
        return None if self.image is None else (self.image.shape[1], self.image.shape[0])

    def _repr_png_(self) -> bytes | None:
        return None if self.image is None else png_bytes(self.image)

    def _repr_svg_(self) -> str | None:
        return self.svg


def show(obj: Any = None, *, t: float | None = None, size: tuple[int, int] | None = None) -> Picture:
    """A displayable :class:`Picture` of a scene (or .toml path, mapping, None = defaults), tiles,
    a blend, curves, or an image array; works without a display server.

    ``t`` and ``size`` apply to scenes (``size`` to tiles too).
    """
    if obj is not None and hasattr(obj, "_repr_svg_") and hasattr(obj, "vertices"):  # core.Blend
        return Picture(svg=obj._repr_svg_())
    if isinstance(obj, np.ndarray) and obj.dtype == np.uint8 and obj.ndim == 3:
        return Picture(image=obj)
    curves = (isinstance(obj, np.ndarray) and np.iscomplexobj(obj)) or (
        isinstance(obj, list) and bool(obj) and np.iscomplexobj(obj[0]))
    if curves:
        from core.display import curves_svg

        return Picture(svg=curves_svg(obj))
    if hasattr(obj, "a") and hasattr(obj, "p") and hasattr(obj, "view"):  # tiler.Tiles
        return Picture(image=tiles_image(obj, size=size or TILES_SIZE))
    return Picture(image=still(obj, t=t, size=size))


def png(obj: Any, **options: Any) -> bytes:
    """PNG bytes of what :func:`show` draws (the ``_repr_png_`` of scenes and tiles)."""
    picture = show(obj, **options)
    if picture.image is None:
        raise ValueError(f"{type(obj).__name__} is drawn as SVG, not PNG")
    return png_bytes(picture.image)

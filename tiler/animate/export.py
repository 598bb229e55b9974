"""The Python API: a scene in, a video or a still out, in a few lines.

>>> import tiler                                                        # doctest: +SKIP
>>> scene = tiler.Scene(source="bat", target="butterfly", p=7, q=3)     # doctest: +SKIP
>>> tiler.render_video(scene, "bat-butterfly.mp4")                      # doctest: +SKIP
>>> tiler.render_still(scene, "half-way.png", t=0.5)                    # doctest: +SKIP
>>> tiler.render_video("my-scene.toml", "frames/")                      # doctest: +SKIP
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from tiler.animate.animation import Animation, as_scene
from tiler.animate.scene import Scene
from tiler.atomic import atomic_path
from tiler.defaults import STILL_SIZE, VIDEO_SIZE
from tiler.paths import check_output_file

__all__ = ["RenderReport", "render_video", "render_still", "save_png", "VIDEO_SIZE", "STILL_SIZE"]


@dataclass
class RenderReport:
    """What :func:`render_video` did."""

    path: Path
    frames: int
    seconds: float
    size: tuple[int, int]
    fps: float
    failures: list[float] = field(default_factory=list)
    summary: str | None = None

    @property
    def encoded_fps(self) -> float:
        return self.frames / self.seconds if self.seconds > 0 else float("inf")


def render_video(
    scene: Scene | str | os.PathLike | Mapping[str, Any] | None,
    path: str | os.PathLike,
    *,
    strict: bool = False,
    progress: bool | None = None,
    warn: Callable[[str], None] | None = None,
    renderer: Any = None,
    quality: str = "medium",
    crf: int | None = None,
    colors: int | None = None,
    backend: str = "av",
) -> RenderReport:
    """Render one loop of the scene's timeline to a video file (``.mp4``, ``.webm``, ``.webp``,
    ``.apng``, ``.mov``, ``.gif``; see :data:`tiler.animate.video.FORMATS`) or ``DIR/`` (PNGs).

    The output is checked for writability before anything is rendered; it is written under a
    temporary name and renamed onto ``path`` only when complete.

    Parameters
    ----------
    scene : Scene, path to a .toml scene file, mapping, or None for the defaults
    path : output file or folder
    strict : stop with an error naming t at a frame that cannot be closed
    progress : show a tqdm progress bar (default: when stderr is a terminal)
    warn : receives a message per frame that could not be closed (default: printed to stderr)
    renderer : an existing :class:`tiler.Renderer` of the right size to draw with (optional)
    quality : "low", "medium" or "high": preset of the lossy codecs
    crf : H.264 (0..51) or VP9 (0..63) constant rate factor, overriding ``quality``
    colors : GIF palette size (2..256)
    backend : "av" (PyAV, in this process) or "pipe" (the ffmpeg program; MP4 only, a baseline)

    Returns
    -------
    RenderReport
    """
    from tiler.animate.video import VideoWriter, check_output

    scene = as_scene(scene)
    size = scene.size or VIDEO_SIZE
    options = {"quality": quality, "crf": crf, "colors": colors}
    check_output(path, size, **options)  # before any solving or rendering
    timeline = scene.timeline
    n = timeline.n_frames
    from tqdm import tqdm

    bar = tqdm(
        total=n,
        unit="frame",
        desc="rendering",
        disable=(not sys.stderr.isatty()) if progress is None else not progress,
        leave=False,
        dynamic_ncols=True,
    )
    if warn is None:
        warn = lambda msg: bar.write(f"tiler: warning: {msg}", file=sys.stderr)  # noqa: E731
    anim = Animation(scene, size, strict=strict, warn=warn)
    own = renderer is None
    if own:
        from tiler.render.renderer import Renderer

        renderer = Renderer(size, style=anim.style)
    start = time.perf_counter()
    try:
        ts = timeline.frame_t()
        seconds = timeline.frame_seconds(np.arange(n))
        static = scene.view.is_static
        view0 = anim.view(0.0)
        tiles0 = anim.tiles(view0)
        with VideoWriter(path, size, timeline.fps, backend=backend, **options) as video:
            for k in range(n):
                view = view0 if static else anim.view(seconds[k])
                tiles = tiles0 if static else anim.tiles(view)
                motif = anim.motif(ts[k]) if anim.ripple is None else anim.picture(seconds[k], tiles, view.matrix)
                frame = renderer.frame(motif, tiles, view=view.matrix, style=anim.style, model=anim.model(seconds[k]))
                video.write(frame)
                bar.update(1)
        elapsed = time.perf_counter() - start
    finally:
        bar.close()
        if own:
            renderer.release()
    return RenderReport(
        path=Path(path),
        frames=n,
        seconds=elapsed,
        size=size,
        fps=timeline.fps,
        failures=list(anim.track.failures),
        summary=anim.track.summary(total=n),
    )


def render_still(
    scene: Scene | str | os.PathLike | Mapping[str, Any] | None,
    path: str | os.PathLike,
    *,
    t: float | None = None,
    renderer: Any = None,
    supersample: int = 1,
    transparent: bool | str = False,
) -> Path:
    """Render the motif at ``t`` (default: the scene's ``t``) over the tiling into a PNG file.

    Without a ``renderer``, any size up to :data:`tiler.defaults.MAX_SIDE` that fits in memory
    is drawn (in windows beyond the GL's framebuffer, :mod:`tiler.render.tiled`);
    ``supersample`` = N draws at N× and averages; ``transparent`` (True or ``"outside"``) leaves
    the outside of the disc transparent (alpha 0), ``"all"`` the disc's own colour too, so that
    only the motifs, edges and rim are opaque.
    """
    from tiler.defaults import check_still_memory

    scene = as_scene(scene)
    size = scene.size or STILL_SIZE
    path = Path(path)
    check_output_file(path, (".png",), what="a still is written as PNG: the file")
    check_still_memory(size, supersample=supersample)
    anim = Animation(scene, size, strict=True)
    style = anim.style
    if transparent:
        from tiler.render.style import Style
        from tiler.render.tiled import TRANSPARENCY, transparent_style

        if transparent is not True and transparent not in TRANSPARENCY:
            raise ValueError(f"transparent must be True, False or one of {', '.join(TRANSPARENCY)}, got {transparent!r}")
        style = transparent_style(style or Style(), disc=transparent == "all")
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    motif = anim.still(scene.t if t is None else t, tiles, view.matrix)
    if renderer is None:
        from tiler.render.tiled import render_large

        image = render_large(motif, tiles, size, view=view.matrix, style=style, supersample=supersample,
                             model=anim.model(0.0))
    else:
        if supersample != 1:
            raise ValueError("supersample needs the tiled renderer: leave renderer out")
        image = renderer.frame(motif, tiles, view=view.matrix, style=style, model=anim.model(0.0))
    return save_png(image, path)


def save_png(image: np.ndarray, path: str | os.PathLike) -> Path:
    """Write an RGBA/RGB uint8 image as PNG atomically (temporary file beside it, then rename)."""
    import imageio.v3 as iio

    with atomic_path(path) as tmp:
        iio.imwrite(tmp, np.ascontiguousarray(image), extension=".png")
    return Path(path)

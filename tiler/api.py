"""The Python API: a scene in, a video or a still out, in a few lines.

>>> import tiler                                                        # doctest: +SKIP
>>> scene = tiler.Scene(source="bat", target="butterfly", p=7, q=3)     # doctest: +SKIP
>>> tiler.render_video(scene, "bat-butterfly.mp4")                      # doctest: +SKIP
>>> tiler.render_still(scene, "half-way.png", t=0.5)                    # doctest: +SKIP
>>> tiler.render_video("my-scene.toml", "frames/")                      # doctest: +SKIP

:class:`Animation` is the piece the command line, the window and these functions share: the
motif pair of the scene, its :class:`~tiler.timeline.BlendTrack` and the tiles.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from tiler.atomic import atomic_path
from tiler.scene import Scene, load_scene
from tiler.timeline import BlendTrack

__all__ = ["Animation", "RenderReport", "as_scene", "render_video", "render_still", "save_png", "VIDEO_SIZE", "STILL_SIZE"]

#: Default sizes when the scene gives none.
VIDEO_SIZE = (1280, 720)
STILL_SIZE = (1024, 1024)


def as_scene(scene: Scene | str | os.PathLike | Mapping[str, Any] | None) -> Scene:
    """A :class:`Scene` from a scene, a TOML file path, a mapping of scene keys, or None (defaults)."""
    if scene is None:
        return Scene()
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, os.PathLike)):
        return load_scene(scene)
    if isinstance(scene, Mapping):
        return Scene.from_dict(scene)
    raise TypeError(f"scene must be a Scene, a .toml path or a mapping, got {type(scene).__name__}")


class Animation:
    """A scene made ready to draw: motif pair, blend track (warm-started per frame) and tiles.

    Parameters
    ----------
    scene : Scene
    size : (int, int)
        Image size the tiles are generated for (smaller tiles than a pixel are left out).
    strict : bool
        Stop with an error naming t at a frame that cannot be closed (see :class:`BlendTrack`).
    warn : callable, optional
        Receives one message per frame that could not be closed.
    """

    def __init__(
        self,
        scene: Scene,
        size: tuple[int, int],
        *,
        strict: bool = False,
        warn: Callable[[str], None] | None = None,
    ) -> None:
        from tiler.motifs import motif_pair

        self.scene = scene
        self.size = size
        self.style = scene.make_style()
        source, target = motif_pair(
            scene.source, scene.target, n=scene.n, p=scene.p, q=scene.q, symmetry=scene.symmetry
        )
        self.source_curves, self.target_curves = source, target
        self.track = BlendTrack(source, target, scene.method, strict=strict, warn=warn)
        self._tiles_cache: dict[Any, Any] = {}

    @property
    def timeline(self):
        return self.scene.timeline

    def motif(self, t: float) -> list[np.ndarray]:
        """The closed in-between motif at t (or the last closed one, see :class:`BlendTrack`)."""
        return self.track.at(t)

    def view(self, seconds: float, pan: np.ndarray | None = None) -> Any:
        """The camera at a time of the loop (after ``pan``, if given), as a recentred :class:`tiler.view.View`.

        Draw with ``view.matrix``; pass the View itself to :meth:`tiles` so that tile colours stay
        attached to the tiles however far the camera travels.
        """
        from core import disc
        from tiler.view import View

        m = self.scene.view.at(float(self.timeline.phase(seconds)))
        if pan is not None:
            m = disc.compose(pan, m)
        return View(self.scene.p, self.scene.q, m)

    def tiles(self, view: Any = None) -> Any:
        """Tiles to draw under ``view`` (a View or a matrix; generated once per distinct view and size)."""
        from tiler import tiles as make_tiles

        matrix = getattr(view, "matrix", view)
        key = (
            self.size,
            None if view is None else np.round(np.asarray(matrix), 12).tobytes(),
            getattr(view, "offset", None),
        )
        tiles = self._tiles_cache.get(key)
        if tiles is None:
            if len(self._tiles_cache) > 64:
                self._tiles_cache.clear()
            tiles = make_tiles(
                self.scene.p,
                self.scene.q,
                min_size=tile_min_size(self.size),
                view=view,
                symmetry=self.scene.symmetry,
            )
            self._tiles_cache[key] = tiles
        return tiles


def tile_min_size(size: tuple[int, int]) -> float:
    """Smallest tile worth generating for an image: about one pixel of the disc's radius."""
    return 1.0 / max(1.0, 0.5 * min(size))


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
) -> RenderReport:
    """Render one loop of the scene's timeline to ``FILE.mp4``, ``FILE.gif`` or ``DIR/`` (PNGs).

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

    Returns
    -------
    RenderReport
    """
    from tiler.video import VideoWriter, check_output

    scene = as_scene(scene)
    size = scene.size or VIDEO_SIZE
    check_output(path, size)  # before any solving or rendering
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
        from tiler import Renderer

        renderer = Renderer(size, style=anim.style)
    start = time.perf_counter()
    try:
        ts = timeline.frame_t()
        seconds = timeline.frame_seconds(np.arange(n))
        static = scene.view.is_static
        view0 = anim.view(0.0)
        tiles0 = anim.tiles(view0)
        with VideoWriter(path, size, timeline.fps) as video:
            for k in range(n):
                view = view0 if static else anim.view(seconds[k])
                tiles = tiles0 if static else anim.tiles(view)
                frame = renderer.frame(anim.motif(ts[k]), tiles, view=view.matrix, style=anim.style)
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
) -> Path:
    """Render the motif at ``t`` (default: the scene's ``t``) over the tiling into a PNG file."""
    scene = as_scene(scene)
    size = scene.size or STILL_SIZE
    path = Path(path)
    _check_png(path)
    anim = Animation(scene, size, strict=True)
    own = renderer is None
    if own:
        from tiler import Renderer

        renderer = Renderer(size, style=anim.style)
    try:
        view = anim.view(0.0)
        image = renderer.frame(anim.motif(scene.t if t is None else t), anim.tiles(view), view=view.matrix, style=anim.style)
    finally:
        if own:
            renderer.release()
    return save_png(image, path)


def _check_png(path: Path) -> None:
    from tiler.video import check_output

    if path.suffix.lower() != ".png":
        raise ValueError(f"a still is written as PNG: {str(path)!r} should end in .png")
    # check_output's folder checks apply to any file; probe it as if it were a GIF.
    check_output(path.with_suffix(".gif"))


def save_png(image: np.ndarray, path: str | os.PathLike) -> Path:
    """Write an RGBA/RGB uint8 image as PNG atomically (temporary file beside it, then rename)."""
    import imageio.v3 as iio

    with atomic_path(path) as tmp:
        iio.imwrite(tmp, np.ascontiguousarray(image), extension=".png")
    return Path(path)

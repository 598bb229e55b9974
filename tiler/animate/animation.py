"""A scene made ready to draw: its motif pair, blend track, camera and tiles.

:class:`Animation` is the piece the command line, the window, the video writer and
:mod:`tiler.animate.export` share: the motif pair of the scene, its
:class:`~tiler.animate.track.BlendTrack` and the tiles for each view.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Mapping

import numpy as np

from tiler.animate.scene import Scene, load_scene
from tiler.animate.track import BlendTrack

__all__ = ["Animation", "as_scene", "tile_min_size"]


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
        from tiler.animate.motifs import motif_pair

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
        """The camera at a time of the loop (after ``pan``, if given), as a recentred :class:`tiler.group.view.View`.

        Draw with ``view.matrix``; pass the View itself to :meth:`tiles` so that tile colours stay
        attached to the tiles however far the camera travels.
        """
        from core import disc
        from tiler.group.view import View

        m = self.scene.view.at(float(self.timeline.phase(seconds)))
        if pan is not None:
            m = disc.compose(pan, m)
        return View(self.scene.p, self.scene.q, m)

    def model(self, seconds: float = 0.0) -> Any:
        """The projection model (:class:`tiler.render.models.Model`) at a time of the loop."""
        return self.model_path.at(float(self.timeline.phase(seconds)))

    @property
    def model_path(self) -> Any:
        """The scene's :class:`tiler.animate.projection.ModelPath` (built once)."""
        if getattr(self, "_model_path", None) is None:
            self._model_path = self.scene.model_path
        return self._model_path

    def tiles(self, view: Any = None) -> Any:
        """Tiles to draw under ``view`` (a View or a matrix; generated once per distinct view and size)."""
        from tiler.group.tiles import tiles as make_tiles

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

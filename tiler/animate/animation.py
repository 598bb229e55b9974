"""A scene made ready to draw: its motif pair (or sequence), blend track, camera and tiles.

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
        self.p, self.q = scene.p, scene.q
        self.face_kind = None  # uniform tilings: the FaceKind carrying the motif
        if scene.tiling:
            from tiler.group.wythoff import parse_tiling, tiling
            from tiler.render.uniform import select_kind

            _, self.p, self.q, _ = parse_tiling(scene.tiling)
            probe = tiling(scene.tiling, radius=0)
            self.face_kind = probe.kinds[select_kind(probe, scene.motif_on or 0)]
        if scene.motifs or scene.timeline.mode == "cycle" or scene.target == "infinity":
            if scene.tiling:
                raise ValueError("scene: a sequence of motifs, a cycle or blending to infinity "
                                 "cannot be combined with a uniform tiling yet; use p and q")
            from tiler.animate.sequence import Sequence

            # a sequence of motifs, a cycle A -> B -> A or blending to infinity: one track per segment
            self.track = Sequence.from_scene(scene, strict=strict, warn=warn)
            self.source_curves, self.target_curves = self.track.keyframes[0], self.track.keyframes[1]
        else:
            source, target = motif_pair(
                scene.source, scene.target, n=scene.n, p=self.p, q=self.q, symmetry=scene.symmetry,
                pairing=scene.pairing, align=scene.align,
            )
            self.source_curves, self.target_curves = source, target
            self.track = BlendTrack(source, target, scene.method, strict=strict, warn=warn)
        self._tiles_cache: dict[Any, Any] = {}

    @property
    def timeline(self):
        return self.scene.timeline

    def motif(self, t: float) -> list[np.ndarray]:
        """The closed in-between motif at t (or the last closed one, see :class:`BlendTrack`)."""
        if self.face_kind is not None:
            from tiler.render.uniform import fit_motif

            return fit_motif(self.track.at(t), self.p, self.q, self.face_kind)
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
        return View(self.p, self.q, m)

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
            if self.face_kind is not None:
                from tiler.group.wythoff import tiling
                from tiler.render.uniform import face_instances

                t = tiling(self.scene.tiling, min_size=tile_min_size(self.size), view=view)
                tiles = face_instances(t, self.face_kind.name)
                self._tiles_cache[key] = tiles
                return tiles
            from tiler.group.rings import MAX_GENERATED, TooManyTiles

            try:
                tiles = make_tiles(
                    self.scene.p,
                    self.scene.q,
                    min_size=tile_min_size(self.size),
                    view=view,
                    symmetry=self.scene.symmetry,
                )
            except TooManyTiles as exc:
                # tiles are generated down to one pixel: the image size is the knob users have
                w, h = self.size
                raise TooManyTiles(
                    f"{{{self.scene.p},{self.scene.q}}} at {w}x{h} needs more tiles than the "
                    f"{MAX_GENERATED:,} drawn at most (tiles are drawn down to one pixel); "
                    "choose a smaller image size (--size, scene key size) or other p and q"
                ) from exc
            self._tiles_cache[key] = tiles
        return tiles


def tile_min_size(size: tuple[int, int]) -> float:
    """Smallest tile worth generating for an image: about one pixel of the disc's radius."""
    return 1.0 / max(1.0, 0.5 * min(size))

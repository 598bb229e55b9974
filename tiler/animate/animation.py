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
        self.face_kind = None  # uniform tilings: the FaceKind carrying the motif (the first, for 'all')
        self.face_kinds: list = []  # ... and every kind carrying one
        if scene.tiling:
            from tiler.group.wythoff import parse_tiling, tiling
            from tiler.render.uniform import select_kind

            _, self.p, self.q, _ = parse_tiling(scene.tiling)
            probe = tiling(scene.tiling, radius=0)
            if scene.motif_on == "all":
                self.face_kinds = list(probe.kinds)
            else:
                self.face_kinds = [probe.kinds[select_kind(probe, scene.motif_on or 0)]]
            self.face_kind = self.face_kinds[0]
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
        # a motif pair of its own for the face kinds named in the scene's [faces.KIND] tables
        self.kind_tracks: dict[str, BlendTrack] = {}
        for kd in self.face_kinds:
            pair = scene.faces.get(kd.name)
            if pair:
                src, tgt = motif_pair(
                    pair.get("source", scene.source), pair.get("target", scene.target), n=scene.n, p=self.p,
                    q=self.q, symmetry=scene.symmetry, pairing=scene.pairing,
                )
                self.kind_tracks[kd.name] = BlendTrack(src, tgt, scene.method, strict=strict, warn=warn)
        self._tiles_cache: dict[Any, Any] = {}
        from tiler.animate.ripple import as_ripple

        #: the scene's ripple (tiler.animate.ripple.Ripple), or None: every tile at the same t
        self.ripple = as_ripple(scene.ripple, scene.ripple_wavelength, scene.ripple_arms, scene.ripple_steps or None)
        self._loop: Any = None
        self._lags: dict[Any, Any] = {}

    @property
    def timeline(self):
        return self.scene.timeline

    @property
    def steps(self) -> int:
        """Distinct phases of the ripple's loop: ``ripple_steps``, else the timeline's frames per loop."""
        return (self.ripple.steps if self.ripple is not None and self.ripple.steps else None) or self.timeline.n_frames

    def loop(self) -> Any:
        """The ripple's :class:`tiler.render.loop_layer.MotifLoop`: the motif at each of :attr:`steps`
        evenly spaced times of one loop, solved once (in timeline order, warm-started)."""
        if self._loop is None:
            from tiler.render.loop_layer import MotifLoop

            from tiler.limits import check_loop_work

            tl = self.timeline
            seconds = np.arange(self.steps) * (tl.duration / self.steps)
            check_loop_work(self.steps, sum(len(c) for c in self.source_curves))  # before any solving
            self._loop = MotifLoop([self.motif(t) for t in tl.t_at(seconds)])
        return self._loop

    def step(self, seconds: float) -> int:
        """The loop step shown at a time (the nearest; frame k of a video is step k when steps = frames)."""
        return int(round(float(seconds) * self.steps / self.timeline.duration)) % self.steps

    def lags(self, tiles: Any, view: Any = None) -> np.ndarray:
        """Each tile's lag in loop steps under ``view`` (computed once per tiles and view)."""
        from tiler.animate.ripple import phases, tile_lags

        matrix = None if view is None else np.asarray(getattr(view, "matrix", view))
        key = (id(tiles), None if matrix is None else matrix.tobytes())
        hit = self._lags.get(key)
        if hit is None or hit[0] is not tiles:
            if len(self._lags) > 64:
                self._lags.clear()
            hit = self._lags[key] = (tiles, tile_lags(phases(self.ripple, tiles, matrix), self.steps))
        return hit[1]

    def picture(self, seconds: float, tiles: Any, view: Any = None) -> Any:
        """What the renderer draws at a time of the loop: the motif at that t, or with a ripple the
        loop at its step, each tile lagging by its phase (a :class:`tiler.render.loop_layer.LoopFrame`)."""
        if self.ripple is None:
            return self.motif(float(self.timeline.t_at(seconds)))
        return self.loop().at(self.step(seconds), self.lags(tiles, view))

    def still(self, t: float, tiles: Any, view: Any = None) -> Any:
        """What a still at ``t`` draws: the motif at t, or with a ripple the loop where the
        view-centre tile shows t (:meth:`still_seconds`), the other tiles at their phases."""
        if self.ripple is None:
            return self.motif(t)
        return self.picture(self.still_seconds(t), tiles, view)

    def still_seconds(self, t: float) -> float:
        """A time of the loop at which the view-centre tile shows ``t`` (a ripple's still):
        the first loop step whose t is nearest."""
        tl = self.timeline
        ts = tl.t_at(np.arange(self.steps) * (tl.duration / self.steps))
        return float(np.argmin(np.abs(ts - t)) * tl.duration / self.steps)

    def motif(self, t: float) -> list[np.ndarray]:
        """The closed in-between motif at t (or the last closed one, see :class:`BlendTrack`)."""
        if self.face_kind is not None:
            from tiler.render.uniform import MotifGroups, fit_motif

            fitted = [fit_motif(self.kind_tracks.get(kd.name, self.track).at(t), self.p, self.q, kd)
                      for kd in self.face_kinds]
            # several kinds: one motif per face group (tiler.render.uniform.FaceGroups)
            return fitted[0] if len(fitted) == 1 else MotifGroups(tuple(fitted))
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
        return self.model_path.at(float(self.timeline.phase(seconds)), wrap=self.timeline.mode != "once")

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
                from tiler.render.uniform import face_groups, face_instances

                t = tiling(self.scene.tiling, min_size=tile_min_size(self.size), view=view)
                names = [kd.name for kd in self.face_kinds]
                coloring = self.scene.coloring
                if len(names) == 1:
                    tiles = face_instances(t, names[0], colors=coloring)
                else:  # (proper: each kind's colour range after the previous kind's, face_groups' default)
                    tiles = face_groups(t, names, colors=None if coloring == "proper" else coloring)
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
            from tiler.group.colorings import colored

            tiles = colored(tiles, self.scene.coloring)
            self._tiles_cache[key] = tiles
        return tiles

    def recolor(self, scene: Scene) -> None:
        """Take ``scene``'s colouring and style (the same scene otherwise): tiles are coloured anew,
        the motif and its blend track are kept."""
        self.scene = scene
        self.style = scene.make_style()
        self._tiles_cache.clear()


def tile_min_size(size: tuple[int, int]) -> float:
    """Smallest tile worth generating for an image: about one pixel of the disc's radius."""
    return 1.0 / max(1.0, 0.5 * min(size))

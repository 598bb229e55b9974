"""A loop of K motifs on the GPU, each tile showing its own frame of it: ripples through the tiling.

A :class:`MotifLoop` is the motif at K evenly spaced steps of one loop of an animation (frame k
at step k, and step K is step 0 again). Drawing it at step ``s`` with a per-tile ``lag``
(:meth:`MotifLoop.at`) shows tile i the frame ``(s − lag[i]) mod K``: a tile lagging m steps
shows now what an unlagged tile showed m steps ago, so a lag that grows outward makes the morph
travel outward as a wave, and the picture is periodic in ``s`` with period K (a seamless loop).

How it is drawn (:class:`LoopLayer`): every level of detail holds the K frames' strips (and,
when first drawn, their fill triangles: one triangulation per frame and level, kept for the
loop) one after another in one vertex and one index buffer. The instances of a level are sorted
once by lag when the tiles change, so the tiles of one lag are a contiguous range of the
instance buffer. Each frame then writes one small buffer of indirect draw commands, one per lag
present at that level (its frame's index range, its instance range as ``baseInstance``), and
draws each level's K lags with one ``glMultiDrawElementsIndirect``
(``VertexArray.render_indirect``, OpenGL 4.3). Nothing is done per tile on the CPU per frame,
and the shaders are the plain ones: ``baseInstance`` selects the instances, the index range the frame.
Contexts older than 4.3 (macOS has 4.1) get the same commands issued one by one, each with the
instance attributes re-bound at its first instance (the same picture, one draw call per command).

The level of detail is planned once for the whole loop, with the largest bounding radius and
perimeter of the K frames (never culling a tile that some frame needs) and, per level, the
smallest vertex count.

Small copies are sprites, as on the plain path (:mod:`tiler.render.coverage`), when the layer is
given the ``LOOP`` variant of the sprite program: one point each, carrying its tile's lag, that
samples its frame's layer of a texture array of the K frames' coverages, over its frame's own
enclosing circle (:class:`tiler.render.coverage.LoopCoverage`); the step is a uniform, so here too nothing is done
per tile per frame. Sprites with a visible outline stay in their level's instance buffer, last
in their lag's range, for the outline commands; the fill commands end before them.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tiler.render import lod
from tiler.render.context import flush
from tiler.render.coverage import fine_level
from tiler.render.fill import triangulate
from tiler.render.inputs import as_curves
from tiler.render.layers import _INSTANCE, _LINE, Layer, line_arrays, render, write

__all__ = ["LoopFrame", "LoopLayer", "MotifLoop", "REQUIRED_GL"]

#: The OpenGL version the loop's indirect draws need (``glMultiDrawElementsIndirect``, baseInstance);
#: below it the commands are issued one by one.
REQUIRED_GL = 430

_COMMAND = 5  # count, instanceCount, firstIndex, baseVertex, baseInstance (uint32 each)


class MotifLoop:
    """The motif at K evenly spaced steps of one loop (module docstring).

    Parameters
    ----------
    frames : sequence of motifs
        Frame k: the motif (one curve, a list of curves, or objects with ``vertices``; as
        :meth:`tiler.render.renderer.Renderer.frame` takes them) at step k of the loop. Frames
        may differ in their number of curves and vertices.
    """

    def __init__(self, frames: Any) -> None:
        self.frames = [as_curves(f) for f in frames]
        if not self.frames:
            raise ValueError("a motif loop needs at least one frame")
        h = hashlib.blake2b(digest_size=16)
        for f in self.frames:
            h.update(np.int64(len(f)).tobytes())
            for c in f:
                h.update(np.int64(len(c)).tobytes())
                h.update(c.tobytes())
        #: identifies the frames (the GPU buffers are rebuilt only when it changes)
        self.key = h.digest()

    def __len__(self) -> int:
        return len(self.frames)

    def at(self, step: int, lag: Any) -> "LoopFrame":
        """What to draw at ``step``: tile i shows frame ``(step − lag[i]) mod K``."""
        lag = np.asarray(lag)
        if lag.ndim != 1 or not np.issubdtype(lag.dtype, np.integer):
            raise ValueError(f"lag must be a 1-D integer array (one lag per tile, in steps), got {lag.dtype} {lag.shape}")
        return LoopFrame(self, int(step), np.mod(lag, len(self)).astype(np.int64))


@dataclass(frozen=True, eq=False)
class LoopFrame:
    """One picture of a :class:`MotifLoop`: its step and each tile's lag (pass it as the renderer's motif)."""

    loop: MotifLoop
    step: int
    lag: NDArray[np.int64]

    def frame_of(self) -> NDArray[np.int64]:
        """The frame each tile shows, ``(step − lag) mod K``."""
        return np.mod(self.step - self.lag, len(self.loop))


class LoopLayer(Layer):
    """The motif's :class:`~tiler.render.layers.Layer` for a :class:`MotifLoop` (module docstring)."""

    #: (the rimmed outlined copies sit in the level's own instance buffer, in their lags' ranges)
    _rimmed_buffers = False

    def __init__(self, ctx: Any, line_prog: Any, fill_prog: Any, *, indirect: bool | None = None,
                 sprite_program: Any = None, rim_line_program: Any = None) -> None:
        super().__init__(ctx, line_prog, fill_prog, rim_line_prog=rim_line_program)
        #: the sprite program compiled with ``LOOP`` (None: small copies are triangles too)
        self.sprite_program = sprite_program
        self._sprite_vbo = ctx.buffer(reserve=16) if sprite_program is not None else None
        self._sprite_vaos: dict[int, Any] = {}
        self._fills: list[tuple[NDArray[np.float32], NDArray[np.uint32]]] | None = None
        self._frame_info: list[tuple[float, list[int]]] = []  # per frame: perimeter, nominal vertex counts
        self.circles: list[tuple[complex, float]] = []  # per frame: its smallest enclosing circle
        #: the step drawn (reduced mod K), for the sprites' uniform
        self.step = 0
        #: one glMultiDrawElementsIndirect per level and kind (else one draw per command)
        self.use_indirect = int(ctx.version_code) >= REQUIRED_GL if indirect is None else bool(indirect)
        self.indirect = ctx.buffer(reserve=4 * _COMMAND)
        self.n_frames = 0
        self._line_cmd: list[NDArray[np.int64]] = []  # per level: (K, 2) index count, first index of each frame
        self._line_segments: list[NDArray[np.int64]] = []  # per level: (K,) each frame's segments
        self._fill_cmd: list[NDArray[np.int64] | None] = []
        self._frame_curves: list[list[list[NDArray[np.complex128]]]] = []  # per level, per frame
        self._buckets: list[dict] = []  # per level: instance ranges of each lag
        self._draws: dict[str, list[tuple[int, int, int, int]]] = {}  # kind -> (level, first, count, drawn)
        self._commands = np.zeros((0, _COMMAND), np.uint32)  # what the indirect buffer holds
        self._coarser = False
        self._step_key: Any = None
        #: the commands of every step drawn since the instances last changed: a loop repeats its steps
        self._step_cache: dict[Any, tuple[NDArray[np.uint32], dict]] = {}

    def set_loop(self, loop: MotifLoop) -> bool:
        """Upload every frame's strips at every level unless the loop is unchanged; True if uploaded."""
        if loop.key == self.key:
            return False
        motifs = [lod.Motif.from_curves(f) for f in loop.frames]
        self._frame_info = [(m.perimeter, m.nominal_counts) for m in motifs]
        #: per frame, the smallest circle holding its vertices (its sprites' bound)
        self.circles = [m.circle for m in motifs]
        self._fills = None
        k = len(motifs)
        n_levels = max(len(m.levels) for m in motifs)
        self._frame_curves = [[m.levels[min(lv, len(m.levels) - 1)] for m in motifs] for lv in range(n_levels)]
        self.nominal_counts = [min(m.nominal_counts[min(lv, len(m.levels) - 1)] for m in motifs) for lv in range(n_levels)]
        self.rho = max(m.rho for m in motifs)
        # the longest frame's perimeter: no frame is drawn coarser than its plain picture (on
        # bat -> butterfly this draws ~25% more segments than the loop's mean perimeter would)
        self.perimeter = max(m.perimeter for m in motifs)
        self._build_lines()
        self._fill_cmd = [None] * n_levels
        self.n_levels = n_levels
        self.n_frames = k
        for lv_index in range(n_levels):
            j = min(lv_index + 1, n_levels - 1)
            lv = self.levels[lv_index]
            if self.rim_line_prog is not None and "line_rim" not in lv["bindings"]:
                lv["bindings"]["line_rim"] = ("rim_line", [(lv["line_vbo"], *_LINE), (lv["inst"], *_INSTANCE)], lv["line_ibo"])
            if lv.get("coarse_of") != j:
                src = self.levels[j]
                self._bind(lv, "coarse", ("fill", [(src["fill_vbo"], "2f", "in_pos"), (lv["inst"], *_INSTANCE)], src["fill_ibo"]))
                self._bind(lv, "rim", ("line", [(src["line_vbo"], *_LINE), (lv["rim_inst"], *_INSTANCE)], src["line_ibo"]))
                lv["coarse_of"] = j
        self.key = loop.key
        self.instance_key = None
        self._step_key = None
        self._step_cache = {}
        return True

    def _build_lines(self) -> None:
        """Every level's strips of every frame, one after another, with quads of up to
        :attr:`chunk` segments (tiler.render.layers.line_arrays)."""
        k = len(self._frame_info)
        self._line_cmd = []
        self._line_segments = []
        for lv_index, frames in enumerate(self._frame_curves):
            lv = self._level(lv_index)
            verts, idx = [], []
            cmd = np.empty((k, 2), np.int64)
            segments = np.empty(k, np.int64)
            base = first = 0
            for f, curves in enumerate(frames):
                v, i, segments[f] = line_arrays(curves, chunk=self.chunk)
                verts.append(v)
                idx.append(i + np.uint32(base))  # global indices: baseVertex stays 0
                cmd[f] = (len(i), first)
                base += len(v)
                first += len(i)
            write(lv["line_vbo"], np.concatenate(verts))
            write(lv["line_ibo"], np.concatenate(idx))
            lv["segments"] = int(segments.max())
            self._line_cmd.append(cmd)
            self._line_segments.append(segments)

    def _chunk_changed(self) -> None:
        """The strips' quads changed size: rebuild them now, and the indirect commands that index them."""
        if self._frame_curves:
            self._build_lines()
        self._step_key = None
        self._step_cache = {}

    def set_instances(self, a, b, reflected, colors, view, geometry: dict, key: Any, *, lag: NDArray[np.int64],
                      with_rims: bool = True) -> bool:
        """Cull, choose levels and upload each level's instances sorted by lag, unless ``key`` is
        unchanged (``with_rims`` as :meth:`Layer.set_instances`)."""
        if key == self.instance_key:
            return False
        if len(lag) != len(a):
            raise ValueError(f"the loop's lag has {len(lag)} entries for {len(a)} tiles (one per tile)")
        if len(lag) and (lag.min() < 0 or lag.max() >= self.n_frames):
            raise ValueError(f"lags must lie in 0..{self.n_frames - 1} (steps of the loop); MotifLoop.at reduces them")
        pl = lod.plan(a, b, view, rho=self.rho, perimeter=self.perimeter, vertices=self.nominal_counts, **geometry)
        data = np.empty((len(a), 6), dtype=np.float32)
        data[:, 0], data[:, 1] = a.real, a.imag
        data[:, 2], data[:, 3] = b.real, b.imag
        data[:, 4], data[:, 5] = reflected, colors
        k = self.n_frames
        lanes = np.arange(k)
        counts, rims, buckets, rimmed_counts = [], [], [], []
        sprites = pl.sprites if self.sprite_program is not None else np.zeros(len(a), bool)
        rimmed = self._rimmed(pl, sprites, with_rims)
        for lv_index in range(self.n_levels):
            # the level's tiles filled with triangles, and the outlined sprites (their outlines
            # are drawn per lag from this buffer too): by lag, and within a lag first the rimmed
            # outlined tiles, then the tiles without an outline, then the other outlined tiles,
            # then the outlined sprites, so that each kind of draw takes one range of a lag (the
            # fills the first three, the rimmed outlines the first, the other outlines the last two)
            sel = np.flatnonzero((pl.level == lv_index) & (~sprites | pl.lines))
            group = np.where(rimmed[sel], 0, np.where(~pl.lines[sel], 1, np.where(~sprites[sel], 2, 3)))
            sel = sel[np.lexsort((group, lag[sel]))]
            lv = self.levels[lv_index]
            write(lv["inst"], data[sel])
            m = lag[sel]
            filled = sel[~sprites[sel]]
            rim = filled[~pl.covered[filled] & ~rimmed[filled]]
            write(lv["rim_inst"], data[rim])
            rm = lag[rim]
            buckets.append({
                "start": np.searchsorted(m, lanes),
                "count": np.bincount(m, minlength=k),
                "rimmed": np.bincount(m[rimmed[sel]], minlength=k),
                "lines": np.bincount(m[pl.lines[sel] & ~rimmed[sel]], minlength=k),
                "sprites": np.bincount(m[sprites[sel]], minlength=k),  # the outlined sprites: no fill
                "rim_start": np.searchsorted(rm, lanes),
                "rim_count": np.bincount(rm, minlength=k),
            })
            counts.append((len(filled), int(np.count_nonzero(pl.lines[sel]))))
            rims.append(len(rim))
            rimmed_counts.append(int(np.count_nonzero(rimmed[sel])))
        spr = np.flatnonzero(sprites)
        if self._sprite_vbo is not None:
            rows = np.empty((len(spr), 7), dtype=np.float32)
            rows[:, :6] = data[spr]
            rows[:, 6] = lag[spr]
            write(self._sprite_vbo, rows)
        per_level = np.bincount(pl.level[spr], minlength=self.n_levels)
        # (sprites, outlined sprites): one buffer for all levels; the outlines come from the levels'
        self.sprite_counts = [(len(spr), int(np.count_nonzero(pl.lines[spr])))]
        self._buckets = buckets
        self.rimmed_counts = rimmed_counts
        self.counts = counts
        self.drawn = [n + int(m) for (n, _), m in zip(counts, per_level)]
        self.rim_counts = rims
        self.plan = pl
        self.instance_key = key
        self._step_key = None
        self._step_cache = {}
        return True

    def _fill_commands(self, lv_index: int) -> NDArray[np.int64]:
        """(K, 2) index count and first index of each frame's fill triangles at a level (triangulated on first use)."""
        cmd = self._fill_cmd[lv_index]
        if cmd is None:
            pts, tris = [], []
            cmd = np.empty((self.n_frames, 2), np.int64)
            base = first = 0
            for f, curves in enumerate(self._frame_curves[lv_index]):
                p, t = triangulate(curves)
                pts.append(p.astype(np.float32))
                tris.append(t + np.uint32(base))
                cmd[f] = (len(t), first)
                base += len(p)
                first += len(t)
            lv = self.levels[lv_index]
            write(lv["fill_vbo"], np.concatenate(pts))
            write(lv["fill_ibo"], np.concatenate(tris))
            self._fill_cmd[lv_index] = cmd
        return cmd

    def set_step(self, step: int, coarser: bool, fill: bool) -> None:
        """Write the indirect commands of every draw of the picture at ``step`` (one buffer write)."""
        key = (int(step) % max(self.n_frames, 1), coarser, fill)
        self.step = key[0]
        if key == self._step_key:
            return
        if key not in self._step_cache:
            self._step_cache[key] = self._step_commands(key[0], coarser, fill)
        data, draws = self._step_cache[key]
        write(self.indirect, data)
        self._commands, self._draws, self._coarser, self._step_key = data, draws, coarser, key

    def _step_commands(self, step: int, coarser: bool, fill: bool) -> tuple[NDArray[np.uint32], dict]:
        """The indirect commands of the picture at ``step`` and, per kind of draw, its ranges of
        them: ``(level, first, count, drawn)`` (drawn: triangles or segments, for the stats)."""
        k = self.n_frames
        frame = np.mod(step - np.arange(k), k)  # the frame each lag shows
        blocks: list[NDArray[np.int64]] = []
        draws: dict[str, list[tuple[int, int, int, int]]] = {"fill": [], "rim": [], "line": [],
                                                         "line_rimmed": []}
        used = 0

        def add(kind: str, lv_index: int, geom: NDArray[np.int64], per_frame: NDArray[np.int64], counts, starts) -> None:
            # per_frame: what one copy of each frame draws (triangles, or segments), for the stats
            nonlocal used
            live = np.flatnonzero(counts)
            if not len(live):
                return
            g = geom[frame[live]]
            block = np.zeros((len(live), _COMMAND), np.int64)
            block[:, 0], block[:, 1], block[:, 2], block[:, 4] = g[:, 0], counts[live], g[:, 1], starts[live]
            blocks.append(block)
            draws[kind].append((lv_index, used, len(live), int(np.sum(per_frame[frame[live]] * block[:, 1]))))
            used += len(live)

        for lv_index, bk in enumerate(self._buckets):
            if not (self.counts[lv_index][0] or self.counts[lv_index][1]):
                continue
            src = self.levels[lv_index]["coarse_of"] if coarser else lv_index
            # a lag's range: rimmed outlined, not outlined, other outlined, outlined sprites
            if fill:
                # (the rimmed outlined ones coarser too, under their rim: Layer.draw_fill)
                fills = self._fill_commands(src)
                add("fill", lv_index, fills, fills[:, 0] // 3, bk["count"] - bk["sprites"], bk["start"])
                add("rim", lv_index, self._line_cmd[src], self._line_segments[src], bk["rim_count"], bk["rim_start"])
            lines, segments = self._line_cmd[lv_index], self._line_segments[lv_index]
            add("line", lv_index, lines, segments, bk["lines"], bk["start"] + bk["count"] - bk["lines"])
            add("line_rimmed", lv_index, lines, segments, bk["rimmed"], bk["start"])
        data = np.concatenate(blocks).astype(np.uint32) if blocks else np.zeros((0, _COMMAND), np.uint32)
        return data, draws

    def _render(self, kind: str, vao_name: str) -> int:
        """Issue the ``kind`` commands of :meth:`set_step`; returns the triangles (fills) or segments
        (lines) drawn."""
        total = 0
        for lv_index, first, count, drawn in self._draws.get(kind, ()):
            lv = self.levels[lv_index]
            vao = self._vao(lv, vao_name)
            if self.use_indirect:
                vao.render_indirect(self.indirect, count=count, first=first)
            else:
                prog = {"fill": self.fill_prog, "line_rimmed": self.rim_line_prog}
                self._render_each(vao, lv["rim_inst"] if vao_name.startswith("rim") else lv["inst"],
                                  prog.get(kind, self.line_prog), self._commands[first:first + count].astype(np.int64))
            flush()  # (as tiler.render.layers.render: rasterized while the next level is binned)
            total += drawn
        return total

    @staticmethod
    def _render_each(vao: Any, inst: Any, prog: Any, cmds: NDArray[np.int64]) -> None:
        """The commands one by one, without baseInstance: the instance attributes re-bound at each
        command's first instance (rows of 6 floats: ``in_ab``, then ``in_flags``)."""
        ab, flags = prog["in_ab"].location, prog["in_flags"].location
        for count, instances, first_index, _, base in cmds.tolist():
            vao.bind(ab, "f", inst, "4f", offset=24 * base, stride=24, divisor=1)
            vao.bind(flags, "f", inst, "2f", offset=24 * base + 16, stride=24, divisor=1)
            vao.render(vertices=count, first=first_index, instances=instances)

    # The draws of Layer's interface; ``coarser`` was fixed by :meth:`set_step`, and outlines are
    # always those of the outlined tiles.
    def draw_fill(self, coarser: bool = False) -> int:
        """Fill every visible tile with its frame's triangles (with ``coarser``, fixed by
        :meth:`set_step`, the next level's, as :meth:`Layer.draw_fill`); returns triangles drawn."""
        return self._render("fill", "coarse" if self._coarser else "fill")

    def draw_rims(self, coarser: bool = False) -> int:
        """The anti-aliasing rims of the tiles that need one; returns segments drawn."""
        return self._render("rim", "rim" if self._coarser else "rim_fine")

    def draw_lines(self, outlined_only: bool = True) -> int:
        """Outlines of the tiles whose outline is visible (but for the rimmed ones); returns segments drawn."""
        return self._render("line", "line")

    def draw_rimmed_lines(self) -> int:
        """The rimmed outlined tiles' outlines with their rims (the RIM line program); returns segments drawn."""
        return self._render("line_rimmed", "line_rim")

    def frames_for_coverage(self) -> list[tuple[NDArray[np.float32], NDArray[np.uint32]]]:
        """Each frame's fill triangles ``(points, indices)`` at the level its coverage texture is
        drawn from (:func:`tiler.render.coverage.fine_level`, with the loop's common ρ)."""
        if self._fills is None:
            self._fills = []
            levels = self._frame_curves
            for f, (perimeter, nominal) in enumerate(self._frame_info):
                lv = fine_level(nominal, perimeter, self.rho)
                p, t = triangulate(levels[min(lv, len(levels) - 1)][f])
                self._fills.append((p.astype(np.float32), t))
        return self._fills

    def draw_sprites(self) -> int:
        """The sprites, one point each at its frame (the caller binds the coverage texture array and
        sets the LOOP sprite program's uniforms, ``u_step`` = :attr:`step` among them)."""
        n = self.sprite_counts[0][0] if self.sprite_counts else 0
        if not n:
            return 0
        prog = self.sprite_program
        vao = self._sprite_vaos.get(prog.glo)
        if vao is None:
            vao = self._sprite_vaos[prog.glo] = self.ctx.vertex_array(
                prog, [(self._sprite_vbo, "4f 2f 1f", "in_ab", "in_flags", "in_lag")])
        render(vao, mode=self.ctx.POINTS, vertices=n)
        return n

    def release(self) -> None:
        """Free every buffer and vertex array, and the indirect command buffer."""
        super().release()
        self.indirect.release()
        for vao in self._sprite_vaos.values():
            vao.release()
        self._sprite_vaos = {}
        if self._sprite_vbo is not None:
            self._sprite_vbo.release()

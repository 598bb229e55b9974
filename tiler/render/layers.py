"""GPU buffers of one instanced geometry (the motif, the tiling's edge arc, the disc's circle).

A :class:`Layer` holds each level of detail of its closed curves (or open polylines) as a line strip (vertex and
index buffers) and, for the motif, as filled triangles; plus per level one instance buffer of
the tiles drawn at that level (and, for the motif, one of the small copies drawn as sprites,
:mod:`tiler.render.coverage`). Uploads happen only when the curves (``set_curves``) or the
tiles, view and size (``set_instances``) change (a level's strip and fill triangles when it is
first drawn after its curves changed); buffers are resized in place (same GL name),
so the vertex arrays built on them once stay valid.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from tiler.render import lod
from tiler.render.context import flush
from tiler.render.fill import NOTICE, triangulate

__all__ = ["Layer", "line_arrays", "render", "write"]

_LINE = ("4f 2f 4f 4f 1f", "in_prev_cur", "in_next", "in_quad01", "in_quad23", "in_side")
_INSTANCE = ("4f 2f/i", "in_ab", "in_flags")

#: Points a quad of a strip carries (``shaders/line.glsl`` reads them from ``in_quad01`` and
#: ``in_quad23``): a quad draws up to one segment fewer.
QUAD_POINTS = 4
#: Segments of a curve one quad of its strip draws at most, by default (:meth:`Layer.use`).
CHUNK = QUAD_POINTS - 1
#: A quad's segments turn by at most this much in all (radians), so that its sides stay close to
#: its chord.
CHUNK_TURN = 1.0
#: A segment at a joint that turns by more than this (radians) is a quad of its own.
SHARP_TURN = 1.0


def _quads(d: NDArray[np.complex128], closed: bool, chunk: int = CHUNK) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """First segment and segment count of each quad, for segments ``d`` (differences of a curve's
    points): greedy, at most ``chunk`` segments turning by at most :data:`CHUNK_TURN` in all,
    and a segment at a joint sharper than :data:`SHARP_TURN` alone in its quad. (At a sharp joint
    the miter is limited, and a quad's side, straight from its far corner to the limited one,
    would cut the band of every segment of the quad, not only of the one beside the joint.)"""
    turn = np.abs(np.angle(d * np.conj(np.roll(d, 1))))  # turn[j]: at the joint before segment j
    return _runs(turn, bool(closed), max(1, min(int(chunk), QUAD_POINTS - 1)), CHUNK_TURN, SHARP_TURN)


@njit(cache=True)
def _runs(turn: NDArray[np.float64], closed: bool, chunk: int, most: float,
          sharp: float) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """:func:`_quads`' greedy pass (numba: one step a segment; an open polyline has no joint
    before its first segment or after its last)."""
    n = len(turn)
    alone = np.zeros(n, np.bool_)
    for j in range(n):
        before = turn[j] > sharp and (closed or j > 0)
        after = turn[j + 1] > sharp if j + 1 < n else (closed and turn[0] > sharp)
        alone[j] = before or after
    first = np.empty(n, np.int64)
    count = np.empty(n, np.int64)
    q = j = 0
    while j < n:
        k, bent = 1, 0.0
        if not alone[j]:
            while k < chunk and j + k < n and not alone[j + k]:
                bent += turn[j + k]
                if bent > most:
                    break
                k += 1
        first[q], count[q] = j, k
        q += 1
        j += k
    return first[:q], count[:q]


@njit(cache=True)
def _vertices(ext: NDArray[np.complex128], first: NDArray[np.int64], count: NDArray[np.int64],
              out: NDArray[np.float32]) -> None:
    """Fill ``out`` (Q, 4, 15): per quad, two vertices at each end (sides −1, +1), each with its
    corner's previous point, the corner and the next point, then the quad's QUAD_POINTS points
    (the last repeated), then the side. ``ext``: the points with one before the first (index + 1)."""
    for i in range(len(first)):
        for end in range(2):
            at = first[i] + end * count[i]  # the corner, at ext[at + 1]
            for s in range(2):
                row = out[i, 2 * end + s]
                for k in range(3):
                    z = ext[at + k]
                    row[2 * k] = z.real
                    row[2 * k + 1] = z.imag
                for k in range(QUAD_POINTS):
                    z = ext[first[i] + 1 + min(k, count[i])]
                    row[6 + 2 * k] = z.real
                    row[7 + 2 * k] = z.imag
                row[14] = 2.0 * s - 1.0


def line_arrays(curves: list[NDArray[np.complex128]], closed: bool = True,
                chunk: int = CHUNK) -> tuple[NDArray[np.float32], NDArray[np.uint32], int]:
    """Strip vertices and indices for closed curves (or open polylines): one quad of four
    vertices per run of up to ``chunk`` (at most ``QUAD_POINTS − 1``) segments, two triangles each.

    Each vertex is a corner of its quad: the quad's first or last point with its two neighbours
    on the curve (``prev.xy, cur.xy, next.xy``, for the miter), the quad's :data:`QUAD_POINTS` points
    (the last one repeated where it has fewer segments) and its side ``±1``. The shader measures
    a pixel's distance to the nearest of the quad's segments, and pushes the corners out by the
    half width and ramp plus the points' deviation from the quad's chord, so that a quad covers
    its segments' band. Consecutive quads meet on the miter line at their joint: no gap, no overlap. An open
    polyline's end points get a neighbour continuing the end segment straight on, so the strip
    ends square there.

    Returns
    -------
    vertices : (4 Q, 15) float32
    indices : (6 Q,) uint32
    segments : int
        The curves' segments (what the quads draw).
    """
    NOTICE()  # (this module's two kernels are the renderer's, compiled with the fill's)
    verts, idx, base, segments = [], [], 0, 0
    for c in curves:
        c = np.asarray(c, dtype=np.complex128)
        m = len(c)
        if m < (1 if closed else 2):
            continue
        # the points with a neighbour before the first and after the last (index + 1)
        if closed:
            ext = np.concatenate([c[-1:], c, c[np.arange(2) % m]])  # (point m is point 0 again)
            d = np.roll(c, -1) - c
        else:
            ext = np.concatenate([[2 * c[0] - c[1]], c, [2 * c[-1] - c[-2]]])
            d = np.diff(c)
        first, count = _quads(d, closed, chunk)
        q = len(first)
        v = np.empty((q, 4, 15), dtype=np.float32)
        _vertices(ext, first, count, v)
        verts.append(v.reshape(-1, 15))
        quad = 4 * np.arange(q, dtype=np.uint32)[:, None] + np.array([0, 1, 2, 2, 1, 3], dtype=np.uint32) + base
        idx.append(quad.ravel())
        base += 4 * q
        segments += len(d)
    if not verts:
        return np.zeros((0, 15), np.float32), np.zeros(0, np.uint32), 0
    return np.concatenate(verts), np.concatenate(idx), segments


def render(vao: Any, **kwargs: Any) -> None:
    """``vao.render(**kwargs)``, then the command handed to the driver at once (:func:`~tiler.render.context.flush`).

    A frame is many instanced draws; flushed one by one, llvmpipe's worker threads rasterize
    each draw while the calling thread bins the next (1.3-1.4x the filled frame on 2 cores)
    instead of all of them after the last. A GPU driver takes the flush as a hint.
    """
    vao.render(**kwargs)
    flush()


def set_uniforms(prog: Any, values: dict[str, Any]) -> None:
    """Set those of ``values`` that ``prog`` declares; the others are skipped (one dict of a
    frame's common uniforms serves every program). Looked up with ``Program.get``: ``name in
    prog`` has no ``__contains__`` and walks every member, hundreds of times a frame."""
    for name, value in values.items():
        member = prog.get(name, None)
        if member is not None:
            member.value = value


def write(buffer: Any, data: NDArray) -> None:
    """Write ``data`` into ``buffer``, reallocating (same GL name, so VAOs stay valid) if needed."""
    data = np.ascontiguousarray(data)
    nbytes = max(data.nbytes, 16)
    if buffer.size != nbytes:
        buffer.orphan(nbytes)
    if data.nbytes:
        buffer.write(data)


class Layer:
    """One instanced geometry (motif, tiling edge, disc circle): its LOD levels in GPU buffers, with VAOs.

    ``rim_line_prog``: the line program compiled with ``RIM`` (outlines with the fill's rim under
    them, :meth:`draw_rimmed_lines`); without it those copies' rims are drawn with the others.

    ``closed=False``: the curves are open polylines (drawn as lines only, no fill).
    ``sprite_prog``: the program that fills the copies the plan marks as sprites (``shaders/sprite.glsl``).
    """

    #: the rimmed outlined copies get instance buffers of their own (no baseInstance here)
    _rimmed_buffers = True

    def __init__(self, ctx: Any, line_prog: Any, fill_prog: Any | None, closed: bool = True,
                 sprite_prog: Any | None = None, rim_line_prog: Any | None = None) -> None:
        if fill_prog is not None and not closed:
            raise ValueError("open polylines have no interior to fill")
        if sprite_prog is not None and fill_prog is None:
            raise ValueError("sprites fill copies: a layer with sprites needs a fill program")
        self.ctx = ctx
        self.closed = closed
        self.key: Any = None
        self.instance_key: Any = None
        self.levels: list[dict] = []
        self.line_prog = line_prog
        self.fill_prog = fill_prog
        self.sprite_prog = sprite_prog
        #: segments a quad of the strips at most (:meth:`use`)
        self.chunk = CHUNK
        #: the line program compiled with RIM: outlines with the fill's rim under them, one pass
        #: (None: those copies' rims are drawn with the others, their fill coarser)
        self.rim_line_prog = rim_line_prog
        self.rho = 0.0
        self.perimeter = 0.0
        self.nominal_counts: list[int] = []  # per level: its nominal vertex count (the plan's, lod.Motif)
        self.motif: lod.Motif | None = None
        self.n_levels = 0
        self.counts: list[tuple[int, int]] = []  # per level: (instances, instances with outlines)
        self.rim_counts: list[int] = []  # per level: instances that get an anti-aliasing rim
        self.rimmed_counts: list[int] = []  # per level: outlined instances with the rim in their outline pass
        self.sprite_counts: list[tuple[int, int]] = []  # per level: (sprites, sprites with outlines)
        self.drawn: list[int] = []  # per level: instances drawn (triangles and sprites)
        self.plan: lod.Plan | None = None

    def use(self, line_prog: Any, fill_prog: Any | None = None, rim_line_prog: Any | None = None,
            chunk: int = CHUNK) -> None:
        """Draw with these programs from now on (variants of the ones given at construction, with
        the same inputs: the renderer's plain-disc and projection-model programs), with strips of
        up to ``chunk`` segments a quad (:func:`line_arrays`; the strips are rebuilt when it changes).

        A projection model other than the disc wants ``chunk=1``: its map is not conformal (the
        Klein model squeezes a copy at the rim radially to nothing), so a run of segments that
        turns gently on the disc may fold on the screen, where a quad over it would cut its band.
        """
        if chunk != self.chunk:
            self.chunk = chunk
            self._chunk_changed()
        self.line_prog = line_prog
        if self.fill_prog is not None and fill_prog is not None:
            self.fill_prog = fill_prog
        if self.rim_line_prog is not None and rim_line_prog is not None:
            self.rim_line_prog = rim_line_prog

    def _level(self, k: int) -> dict:
        while len(self.levels) <= k:
            ctx = self.ctx
            lv: dict = {
                "line_vbo": ctx.buffer(reserve=16),
                "line_ibo": ctx.buffer(reserve=16),
                "inst": ctx.buffer(reserve=16),
                "bindings": {},  # vertex array name -> (program kind, content, index buffer)
                "vaos": {},      # (name, program) -> vertex array, built when first drawn
            }
            inst = (lv["inst"], *_INSTANCE)
            lv["bindings"]["line"] = ("line", [(lv["line_vbo"], *_LINE), inst], lv["line_ibo"])
            if self.fill_prog is not None:
                lv["rim_inst"] = ctx.buffer(reserve=16)
                lv["bindings"]["rim_fine"] = (
                    "line", [(lv["line_vbo"], *_LINE), (lv["rim_inst"], *_INSTANCE)], lv["line_ibo"])
                lv["fill_vbo"] = ctx.buffer(reserve=16)
                lv["fill_ibo"] = ctx.buffer(reserve=16)
                lv["bindings"]["fill"] = ("fill", [(lv["fill_vbo"], "2f", "in_pos"), inst], lv["fill_ibo"])
                if self.rim_line_prog is not None and self._rimmed_buffers:
                    lv["rimmed_inst"] = ctx.buffer(reserve=16)
                    rimmed = (lv["rimmed_inst"], *_INSTANCE)
                    lv["bindings"]["fill_rimmed"] = ("fill", [(lv["fill_vbo"], "2f", "in_pos"), rimmed], lv["fill_ibo"])
                    lv["bindings"]["line_rimmed"] = ("rim_line", [(lv["line_vbo"], *_LINE), rimmed], lv["line_ibo"])
            if self.sprite_prog is not None:
                lv["sprite_inst"] = ctx.buffer(reserve=16)
                # one point per sprite: the instance data read per vertex
                lv["bindings"]["sprite"] = ("sprite", [(lv["sprite_inst"], "4f 2f", "in_ab", "in_flags")], None)
                lv["bindings"]["line_sprite"] = (
                    "line", [(lv["line_vbo"], *_LINE), (lv["sprite_inst"], *_INSTANCE)], lv["line_ibo"])
            self.levels.append(lv)
        return self.levels[k]

    def _vao(self, lv: dict, name: str) -> Any:
        """Level ``lv``'s vertex array ``name`` for the current program of its kind."""
        kind, content, index = lv["bindings"][name]
        prog = {"line": self.line_prog, "fill": self.fill_prog, "sprite": self.sprite_prog,
                "rim_line": self.rim_line_prog}[kind]
        key = (name, prog.glo)
        vao = lv["vaos"].get(key)
        if vao is None:
            vao = lv["vaos"][key] = self.ctx.vertex_array(prog, content, index_buffer=index)
        return vao

    def _bind(self, lv: dict, name: str, binding: tuple) -> None:
        """Set (or change) level ``lv``'s vertex array ``name``, releasing what was built for the old one."""
        for key in [key for key in lv["vaos"] if key[0] == name]:
            lv["vaos"].pop(key).release()
        lv["bindings"][name] = binding

    def set_curves(self, curves: list[NDArray[np.complex128]], key: Any) -> bool:
        """Take new curves unless ``key`` is unchanged; True if taken. A level's strip is built and
        uploaded when a plan first draws at it (:meth:`_upload`; its fill triangles when first filled)."""
        if key == self.key:
            return False
        motif = lod.Motif.from_curves(curves, closed=self.closed)
        self.motif = motif
        self.nominal_counts = motif.nominal_counts
        self.rho = motif.rho
        self.perimeter = motif.perimeter
        for k in range(motif.n_levels):
            self._level(k)["stale"] = True
        self.n_levels = motif.n_levels
        if self.fill_prog is not None:
            # fills one level coarser than the outlines drawn over them: the chord error of
            # segments twice as long stays under the outline, at half the triangles
            for k in range(self.n_levels):
                j = min(k + 1, self.n_levels - 1)
                lv = self.levels[k]
                if lv.get("coarse_of") != j:
                    src = self.levels[j]
                    self._bind(lv, "coarse", (
                        "fill", [(src["fill_vbo"], "2f", "in_pos"), (lv["inst"], *_INSTANCE)], src["fill_ibo"]))
                    # rims trace the edge of the coarse fill they anti-alias
                    self._bind(lv, "rim", (
                        "line", [(src["line_vbo"], *_LINE), (lv["rim_inst"], *_INSTANCE)], src["line_ibo"]))
                    if "rimmed_inst" in lv:
                        self._bind(lv, "fill_rimmed_coarse", (
                            "fill", [(src["fill_vbo"], "2f", "in_pos"), (lv["rimmed_inst"], *_INSTANCE)], src["fill_ibo"]))
                    lv["coarse_of"] = j
        self.key = key
        self.instance_key = None  # level structure changed: re-plan instances
        return True

    @property
    def circle(self) -> tuple[complex, float]:
        """The smallest circle holding the motif's vertices, ``(centre, radius)`` (its sprites' bound)."""
        return self.motif.circle if self.motif is not None else (0j, 0.0)

    def _chunk_changed(self) -> None:
        """The strips' quads changed size. Nothing to do here: :meth:`_upload` rebuilds a level's
        strip when it was built for another :attr:`chunk` (a loop layer rebuilds its own now)."""

    def _upload(self, k: int) -> dict:
        """Level ``k``'s buffers, its strip built and uploaded first if its curves (or the
        segments a quad, :attr:`chunk`) changed since."""
        lv = self.levels[k]
        if lv.get("stale", False) or lv.get("line_chunk") != self.chunk:
            lv_curves = self.motif.level(k)
            verts, idx, segments = line_arrays(lv_curves, closed=self.closed, chunk=self.chunk)
            write(lv["line_vbo"], verts)
            write(lv["line_ibo"], idx)
            lv["segments"] = segments  # (what the stats count)
            lv["line_indices"] = len(idx)
            lv["line_chunk"] = self.chunk
            if self.fill_prog is not None and lv.get("stale", False):
                # triangulated when first drawn (:meth:`_fill_level`)
                lv["fill_curves"] = lv_curves
                lv["fill_indices"] = None
            lv["stale"] = False
        return lv

    def set_instances(self, a, b, reflected, colors, view, geometry: dict, key: Any, with_rims: bool = True) -> bool:
        """Cull, choose levels and upload per-level instance buffers unless ``key`` is unchanged.

        ``with_rims``: the frame fills the motif with its anti-aliasing rims (so the outlined copies
        that need one get it in their outline's pass, :meth:`draw_rimmed_lines`); the renderer
        puts it in ``key``."""
        if key == self.instance_key:
            return False
        pl = lod.plan(
            a,
            b,
            view,
            rho=self.rho,
            perimeter=self.perimeter,
            vertices=self.nominal_counts,
            **geometry,
        )
        data = np.empty((len(a), 6), dtype=np.float32)
        data[:, 0] = a.real
        data[:, 1] = a.imag
        data[:, 2] = b.real
        data[:, 3] = b.imag
        data[:, 4] = reflected
        data[:, 5] = colors
        counts = []
        rims = []
        rimmed_counts = []
        sprite_counts = []
        sprites = pl.sprites if self.sprite_prog is not None else np.zeros(len(a), bool)
        # their rim is drawn in their outline's pass (RIM), along the outline's polygon, so they
        # are filled with that polygon too
        rimmed = self._rimmed(pl, sprites, with_rims)
        for k in range(self.n_levels):
            # outlined tiles first: outlines are drawn for a prefix of the buffer; the tiles that
            # need an anti-aliasing rim, the rimmed outlined ones and those drawn as sprites are
            # copied to their own buffers (instanced draws here cannot start at an offset)
            at = pl.level == k
            sel = np.flatnonzero(at & ~sprites & ~rimmed)
            lin = pl.lines[sel]
            sel = np.concatenate([sel[lin], sel[~lin]])
            n_lines = int(np.count_nonzero(lin))
            write(self.levels[k]["inst"], data[sel])
            rim = sel[~pl.covered[sel]]
            if "rim_inst" in self.levels[k]:
                write(self.levels[k]["rim_inst"], data[rim])
            if "rimmed_inst" in self.levels[k]:
                rmd = np.flatnonzero(at & rimmed)
                write(self.levels[k]["rimmed_inst"], data[rmd])
                rimmed_counts.append(len(rmd))
            spr = np.flatnonzero(at & sprites)
            if "sprite_inst" in self.levels[k]:
                spr_lin = pl.lines[spr]
                write(self.levels[k]["sprite_inst"], data[np.concatenate([spr[spr_lin], spr[~spr_lin]])])
                sprite_counts.append((len(spr), int(np.count_nonzero(spr_lin))))
            rims.append(len(rim))
            counts.append((len(sel), n_lines))
        self.counts = counts
        self.rim_counts = rims
        self.rimmed_counts = rimmed_counts
        self.sprite_counts = sprite_counts
        self.drawn = [n + (sprite_counts[k][0] if sprite_counts else 0) + (rimmed_counts[k] if rimmed_counts else 0)
                      for k, (n, _) in enumerate(counts)]
        self.plan = pl
        self.instance_key = key
        return True

    def _rimmed(self, pl: lod.Plan, sprites: NDArray[np.bool_], with_rims: bool) -> NDArray[np.bool_]:
        """The copies whose rim is drawn in their outline's pass: outlined, but not by an outline
        that hides the fill's edge, and not sprites (none without the RIM program or rims)."""
        if self.rim_line_prog is None or not with_rims:
            return np.zeros(len(pl.level), bool)
        return pl.lines & ~pl.covered & ~sprites

    def _fill_level(self, k: int) -> int:
        """Index count of level k's fill triangles, triangulating and uploading them first if the
        curves changed since (one triangulation per level and motif, shared by all instances)."""
        lv = self._upload(k)
        if lv["fill_indices"] is None:
            pts, tri = triangulate(lv["fill_curves"])
            write(lv["fill_vbo"], pts.astype(np.float32))
            write(lv["fill_ibo"], tri)
            lv["fill_indices"] = len(tri)
        return lv["fill_indices"]

    def draw_fill(self, coarser: bool = False) -> int:
        """Fill every visible tile; ``coarser``: with the next level's triangles (under outlines).

        The copies under a thin outline and its rim (traced along the outline's own polygon) too:
        the coarser polygon's chord error (~1/4 px) stays under that rim (an 8x8 supersampled
        {7,3} frame measures no change in the error)."""
        tris = 0
        kinds = (([n for n, _ in self.counts], "fill", "coarse"), (self.rimmed_counts, "fill_rimmed", "fill_rimmed_coarse"))
        for counts, fine, coarse in kinds:
            for k, n in enumerate(counts):
                if n:
                    lv = self.levels[k]
                    count = self._fill_level(lv["coarse_of"] if coarser else k)
                    render(self._vao(lv, coarse if coarser else fine), vertices=count, instances=n)
                    tris += n * count // 3
        return tris

    def draw_rims(self, coarser: bool) -> int:
        """1 px rims in the fill colour for the tiles whose outline does not cover the fill's edge
        (``coarser``: along the next level's polygon, as :meth:`draw_fill` with ``coarser``)."""
        segs = 0
        for k, n in enumerate(self.rim_counts):
            if n:
                lv = self.levels[k]
                src = self._upload(lv["coarse_of"] if coarser else k)
                render(self._vao(lv, "rim" if coarser else "rim_fine"), vertices=src["line_indices"], instances=n)
                segs += n * src["segments"]
        return segs

    def draw_sprites(self) -> int:
        """Fill the tiles planned as sprites, one point each (the caller binds the coverage texture,
        sets the sprite program's uniforms and enables program point sizes); returns the count."""
        drawn = 0
        for k, (n, _) in enumerate(self.sprite_counts):
            if n:
                render(self._vao(self.levels[k], "sprite"), mode=self.ctx.POINTS, vertices=n)
                drawn += n
        return drawn

    def draw_lines(self, outlined_only: bool = True) -> int:
        """Outlines of the tiles whose outline is visible (or of all tiles); returns segments drawn."""
        segs = 0
        for counts, binding in ((self.counts, "line"), (self.sprite_counts, "line_sprite")):
            for k, (n, n_lines) in enumerate(counts):
                count = n_lines if outlined_only else n
                if count:
                    lv = self._upload(k)
                    render(self._vao(lv, binding), vertices=lv["line_indices"], instances=count)
                    segs += count * lv["segments"]
        return segs

    def draw_rimmed_lines(self) -> int:
        """Outlines with the fill's rim under them (the RIM line program, premultiplied: the
        caller sets its uniforms and the (ONE, ONE_MINUS_SRC_ALPHA) blend); returns segments drawn."""
        segs = 0
        for k, n in enumerate(self.rimmed_counts):
            if n:
                lv = self._upload(k)
                render(self._vao(lv, "line_rimmed"), vertices=lv["line_indices"], instances=n)
                segs += n * lv["segments"]
        return segs

    def release(self) -> None:
        """Free every buffer and vertex array of every level."""
        for lv in self.levels:
            for vao in lv.pop("vaos").values():
                vao.release()
            for obj in lv.values():
                if hasattr(obj, "release"):
                    obj.release()
        self.levels = []

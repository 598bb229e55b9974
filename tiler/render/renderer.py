"""The GPU renderer: one motif instanced across the tiles of a {p,q} tiling, with moderngl.

Per frame the renderer draws, in order: the disc (a clear) and the background outside it, the
motif's filled interiors (even–odd, one triangulation per frame shared by every copy,
:mod:`tiler.render.fill`) with anti-aliasing rims in the fill colour where no outline hides their
aliased edge (1 px; copies under 16 px, for which a rim is slower and less exact and under 2.5 px
fattens them visibly, are drawn as sprites anti-aliased by the motif's coverage texture instead,
:mod:`tiler.render.coverage`), the tiling's
edges, the motif's outlines (a thin outline, which does not hide the fill's edge, with that
rim under it in one pass: the line program compiled with ``RIM``) and
the disc's boundary circle. Motif and edges are drawn *instanced*: the curves of the current
frame sit once in a vertex buffer, and each instance carries one tile's SU(1,1) map (``a``,
``b`` as a vec4), a reflection flag and a colour index; the vertex shader applies the tile map
and then the view map. The tiling's edges are one arc instanced once per edge, not once per
tile: each edge shared by two tiles is drawn by one of them (:mod:`tiler.group.adjacency`), so
its anti-aliased rim is blended once. Lines are miter-joined strips anti-aliased by their
distance in the fragment shader (``shaders/line.glsl``). Per frame only what changed is uploaded: the motif's
buffers when the curves change, the instance buffers when the tiles, the view or the image
size change (culling and level of detail are decided per tile on the CPU, one instanced draw
per level, see :mod:`tiler.render.lod`). A loop of motifs with a lag per tile (ripples) is
drawn by :mod:`tiler.render.loop_layer` with the same programs, by indirect draws.

Precision: the shaders work in float32. A tile drawn at all covers at least ``min_tile_px``
pixels, which bounds ``|a|²`` by about ``ρ·R/min_tile_px`` (ρ the motif's radius, R the disc
radius in pixels); the float32 error of the mapped points is then about ``6e-8·|a|²·R`` pixels,
well below a hundredth of a pixel at 1024² (and the culled tiles, where it would grow, are
never drawn). The view is composed with the tiles in the shader only while it is near the
identity (|a| <= 2); a view that travels further (so that both it and the tiles selected for it
are large, and their product is not) is composed on the CPU in float64 first. Culling and the
SVG output use float64 throughout.
"""

from __future__ import annotations

import functools
import sys
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from core.disc import compose_rows
from numpy.typing import NDArray

import shaders
from tiler.group import adjacency
from tiler.render import background
from tiler.render import coverage as sprites
from tiler.render import edge_arc
from tiler.render import lod
from tiler.render import models as projection
from tiler.render import palettes
from tiler.render.inputs import IDENTITY, as_curves, as_view, plan_options, tile_fields
from tiler.render.layers import CHUNK, Layer, render, set_uniforms, write
from tiler.render.loop_layer import LoopFrame, LoopLayer
from tiler.render.style import Style

__all__ = ["Renderer", "Style", "as_curves"]

#: Pictures :meth:`Renderer.frame` keeps for reuse once their holders let go (the one a caller
#: keeps while asking for the next, and one more).
_PICTURES = 3

#: Views with |a| above this (a translation by more than ~2.6) are composed with the tiles on the CPU.
_FOLD_VIEW = 2.0
#: The texture unit of the motif's coverage texture (the sprites'), apart from the others.
_COVERAGE_UNIT = 7



def _made_current(method: Any) -> Any:
    """Run a renderer method with the renderer's own context current (and the previous one back after).

    A standalone context is current only from its creation until another one is made, so a
    renderer used after a second renderer (or a notebook widget) was created would otherwise draw
    into that one's context. A context handed in (a window's) is the caller's to make current.
    """

    @functools.wraps(method)
    def wrapper(self: "Renderer", *args: Any, **kwargs: Any) -> Any:
        if not self._own_ctx:
            return method(self, *args, **kwargs)
        with self.ctx:
            return method(self, *args, **kwargs)

    return wrapper

@dataclass
class FrameStats:
    """What the last frame drew and uploaded (for tests, benchmarks and the window's HUD).

    ``tiles``: given; ``drawn``: left after culling; ``segments``: line segments drawn (outlines,
    rims, edges, boundary); ``edges``: tiling edges drawn (each at most once); ``triangles``:
    fill triangles; ``sprites``: small copies filled as sprites (:mod:`tiler.render.coverage`);
    ``levels``: tiles drawn at each level of detail (finest first); the upload counters count
    since the renderer was made.
    """

    tiles: int = 0
    drawn: int = 0
    segments: int = 0
    edges: int = 0
    triangles: int = 0
    sprites: int = 0
    motif_uploads: int = 0
    instance_uploads: int = 0
    levels: list[int] = field(default_factory=list)


class Renderer:
    """Draw a motif instanced over the tiles of a tiling, offscreen or into a given framebuffer.

    Parameters
    ----------
    size : (int, int)
        Framebuffer size ``(width, height)`` in pixels.
    style : Style, optional
        Default appearance (each :meth:`frame` may pass another).
    ctx : moderngl.Context, optional
        An existing context (e.g. a glfw window's ``moderngl.create_context()``); by default the
        renderer makes its own standalone one (:func:`tiler.render.context.create_context`).
    framebuffer : moderngl.Framebuffer, optional
        Where :meth:`draw` renders by default (e.g. ``ctx.screen``); :meth:`frame` always renders
        offscreen and reads back.
    model : str or tiler.render.models.Model, optional
        Default projection model (``"disc"``; each :meth:`frame` may pass another), see
        :mod:`tiler.render.models`.

    Examples
    --------
    >>> r = Renderer((512, 512))                                # doctest: +SKIP
    >>> image = r.frame([curve], tiler.tiles(7, 3, min_size=1 / 256))  # (512, 512, 4) uint8  # doctest: +SKIP
    """

    def __init__(
        self,
        size: tuple[int, int] = (1024, 1024),
        *,
        style: Style | None = None,
        ctx: Any = None,
        framebuffer: Any = None,
        model: Any = None,
    ) -> None:
        w, h = (int(v) for v in size)
        if w <= 0 or h <= 0:
            raise ValueError(f"size must be positive (width, height), got {size!r}")
        self.size = (w, h)
        self.style = style if style is not None else Style()
        self.model = projection.as_model(model)
        if ctx is None:
            from tiler.render.context import create_context

            ctx = create_context()
            self._own_ctx = True
        else:
            self._own_ctx = False
        self.ctx = ctx
        self.target = framebuffer
        self.stats = FrameStats()
        self._progs = {name: self._program(name) for name in ("line", "fill", "disc", "sprite")}
        # outlines with the fill's anti-aliasing rim under them, in one pass (shaders/line.glsl)
        self._progs["rim_line"] = self._program("line", ("RIM",))
        # the line and fill programs with the projection models compiled in (MODELS defined),
        # built when a model other than the disc is first drawn: the disc's programs carry none
        # of that code (its branches and the hemisphere's discard cost llvmpipe ~14% of a frame)
        self._model_progs: dict[str, Any] = {}
        # the outside of the disc: a ring by the disc shader, flat rectangles beyond it (tiler.render.background)
        self._progs["outside"] = self._program("disc", ("OUTSIDE",))
        self._disc_vbo = ctx.buffer(reserve=16)
        self._disc_vao = ctx.vertex_array(self._progs["disc"], [(self._disc_vbo, "2f", "in_pos")])
        self._outside_vbo = ctx.buffer(reserve=16)
        self._outside_vao = ctx.vertex_array(self._progs["outside"], [(self._outside_vbo, "2f", "in_pos")])
        self._disc_key: Any = None
        self._disc_counts = (0, 0)
        self._motif = Layer(ctx, self._progs["line"], self._progs["fill"], sprite_prog=self._progs["sprite"],
                            rim_line_prog=self._progs["rim_line"])
        self._coverage = sprites.Coverage(ctx, self._progs["fill"])
        self._loop: LoopLayer | None = None  # the motif of a MotifLoop (ripples), made on first use
        self._loop_coverage: sprites.LoopCoverage | None = None  # its frames' coverage (sprites)
        self._edges = Layer(ctx, self._progs["line"], None, closed=False)
        # uniform tilings (tiler.render.uniform): a motif layer per further face group, an edge
        # layer per further edge length
        self._more_motifs: list[Layer] = []
        self._more_edges: list[Layer] = []
        self._owned_key: Any = None
        self._owned: adjacency.OwnedEdges | None = None
        self._ring = Layer(ctx, self._progs["line"], None)
        self._ring_radius = None
        self._fbos: dict = {}
        #: the read-back's landing buffer, kept across frames (a fresh 4 MB one each frame cost
        #: ~5 ms of page faults at 1024²; each frame still returns its own array)
        self._readback: NDArray[np.uint8] | None = None
        #: the pictures returned last (:meth:`_picture`): reused once nothing else holds them
        self._pictures: list[NDArray[np.uint8]] = []
        self._region_vbo = ctx.buffer(reserve=16)
        self._region_vao = ctx.vertex_array(self._progs["outside"], [(self._region_vbo, "2f", "in_pos")])
        self._region_key: Any = None
        self._bounds = (Layer(ctx, self._progs["line"], None), Layer(ctx, self._progs["line"], None, closed=False))
        self._bounds_key: Any = None
        self._warned_palette = False
        self._palette_tex: Any = None
        self._palette_key: Any = None
        self._palette_info = (1, True)
        self._motif_uploads = 0
        self._instance_uploads = 0
        #: ``((W, H), (x, y))``: draw the window of a larger W×H image whose top-left pixel is
        #: (x, y), at this renderer's size (culling and level of detail as for the whole image;
        #: :mod:`tiler.render.tiled` stitches such windows). None: the whole image.
        self.window: tuple[tuple[int, int], tuple[int, int]] | None = None

    # ----------------------------------------------------------------- set-up
    def _program(self, name: str, defines: tuple[str, ...] = ()) -> Any:
        src = shaders.stage_sources(name, defines=defines)
        return self.ctx.program(vertex_shader=src["VERTEX_SHADER"], fragment_shader=src["FRAGMENT_SHADER"])

    def _programs(self, model: projection.Model) -> tuple[Any, Any, Any]:
        """The line, fill and rimmed-line programs that draw ``model``: the plain ones for the
        disc, else their MODELS variants (compiled on first use)."""
        if model.is_disc:
            return self._progs["line"], self._progs["fill"], self._progs["rim_line"]
        if not self._model_progs:
            self._model_progs = {name: self._program(name, ("MODELS",)) for name in ("line", "fill")}
            self._model_progs["rim_line"] = self._program("line", ("MODELS", "RIM"))
        return self._model_progs["line"], self._model_progs["fill"], self._model_progs["rim_line"]

    def _loop_layer(self) -> LoopLayer:
        """The layer that draws a :class:`~tiler.render.loop_layer.MotifLoop` (indirect draws from GL 4.3)."""
        if self._loop is None:
            self._progs["sprite_loop"] = self._program("sprite", ("LOOP",))
            self._loop = LoopLayer(self.ctx, self._progs["line"], self._progs["fill"],
                                   sprite_program=self._progs["sprite_loop"], rim_line_program=self._progs["rim_line"])
        return self._loop

    def samples(self, style: Style | None = None) -> int:
        """The MSAA sample count actually used: ``style.msaa`` clamped to ``ctx.max_samples`` (0 = off)."""
        want = (style or self.style).msaa
        if want <= 1:
            return 0
        return int(min(want, max(int(self.ctx.max_samples), 1))) if self.ctx.max_samples > 1 else 0

    def _offscreen(self, samples: int) -> tuple[Any, Any]:
        """(draw framebuffer, read framebuffer) for the current size, cached per sample count."""
        key = (self.size, samples)
        if key not in self._fbos:
            ctx = self.ctx
            color = ctx.renderbuffer(self.size, 4)
            plain = ctx.framebuffer(color_attachments=[color])
            if samples:
                ms_color = ctx.renderbuffer(self.size, 4, samples=samples)
                drawn = ctx.framebuffer(color_attachments=[ms_color])
            else:
                drawn = plain
            self._fbos[key] = (drawn, plain)
        return self._fbos[key]

    @_made_current
    def resize(self, size: tuple[int, int]) -> None:
        """Change the framebuffer size (offscreen buffers are rebuilt lazily)."""
        w, h = (int(v) for v in size)
        if w <= 0 or h <= 0:
            raise ValueError(f"size must be positive (width, height), got {size!r}")
        if (w, h) != self.size:
            if self._fbos:
                # never leave a deleted framebuffer bound: moderngl re-binds the current one
                # after creating the next, which GL refuses (GL_INVALID_OPERATION)
                (self.ctx.screen or self.ctx.detect_framebuffer(0)).use()
            for first, second in self._fbos.values():
                for fb in {id(first): first, id(second): second}.values():
                    for att in fb.color_attachments:
                        att.release()
                    fb.release()
            self._fbos = {}
            self._readback = None
            self._pictures = []
            self.size = (w, h)

    def _outside(self, radius: float, center: tuple[float, float]) -> tuple[int, int]:
        """Upload (once per size) the outside of the disc (:func:`tiler.render.background.outside_disc`):
        flat rectangles and the ring about the circle; returns their vertex counts."""
        key = (self.size, radius, center, self.window)
        if key != self._disc_key:
            rects, ring = background.outside_disc(radius, center, self.size)
            write(self._outside_vbo, rects)
            write(self._disc_vbo, ring)
            self._disc_key = key
            self._disc_counts = (len(rects), len(ring))
        return self._disc_counts

    def geometry(self, style: Style | None = None) -> tuple[float, tuple[float, float]]:
        """Disc radius and centre in pixels for the current size and ``style.margin_px``
        (in a :attr:`window`: the whole image's disc, centre in the window's GL pixels)."""
        radius, center = lod.disc_geometry(self._image_size(), (style or self.style).margin_px)
        if self.window is not None:
            (_, full_h), (x, y) = self.window
            # GL counts rows bottom-up: the window's bottom row is full_h - y - h in the image.
            center = (center[0] - x, center[1] - (full_h - y - self.size[1]))
        return radius, center

    def _image_size(self) -> tuple[int, int]:
        return self.size if self.window is None else tuple(self.window[0])

    # ----------------------------------------------------------------- drawing
    @_made_current
    def frame(self, motifs: Any, tiles: Any, view: Any = None, style: Style | None = None, *,
              model: Any = None) -> NDArray[np.uint8]:
        """Render offscreen and read back.

        Parameters
        ----------
        motifs : complex array, list of complex arrays, object with ``vertices``, or LoopFrame
            The motif's closed curve(s) in the central tile's coordinates; or a
            :class:`tiler.render.loop_layer.LoopFrame` (``MotifLoop(frames).at(step, lag)``): each
            tile at its own frame of a loop of motifs (ripples).
        tiles : Tiles
            From the group generator (:func:`tiler.tiles`): the first rows ``a``, ``b`` of the
            SU(1,1) maps (or ``matrices``, (N, 2, 2)), optionally ``reflected`` (the copy is
            ``z ↦ g(conj z)``), ``colors`` (palette indices), ``p``/``q`` (for edges), ``tile``.
        view : (2, 2) complex or View, optional
            SU(1,1) view map applied after each tile's map (default: ``tiles.view``, the view
            the tiles were selected for, if they carry one; else the identity).
        style : Style, optional
            Appearance for this frame (default: the renderer's).
        model : str or Model, optional
            Projection model for this frame (default: the renderer's ``model``).

        Returns
        -------
        (h, w, 4) uint8 array, RGBA, top row first.
        """
        style = style or self.style
        samples = self.samples(style)
        drawn, plain = self._offscreen(samples)
        # Drawn in GL's own bottom-up orientation, exactly as into a window, and the rows turned
        # over on read-back: a mirrored projection would rasterize the anti-aliased lines
        # differently (pixel rules are not mirror-symmetric), so windows and stills would differ.
        self._draw(motifs, tiles, view, style, drawn, flip=False, model=model)
        if samples:
            self.ctx.copy_framebuffer(plain, drawn)
        w, h = self.size
        if self._readback is None or self._readback.shape != (h, w, 4):
            self._readback = np.empty((h, w, 4), dtype=np.uint8)
        plain.read_into(self._readback, components=4, alignment=1)
        picture = self._picture((h, w, 4))
        np.copyto(picture, self._readback[::-1])
        return picture

    def _picture(self, shape: tuple[int, int, int]) -> NDArray[np.uint8]:
        """The array a frame is returned in: one returned before that nothing holds any more (no
        name, no view: a view keeps its base alive), else a new one.

        A loop that keeps the last frame while it asks for the next (``img = r.frame(...)``, a
        video writer) frees each 4 MB picture only after the next is allocated; glibc then maps
        every one afresh and the kernel faults and zeroes its pages (75-241 page faults and 1.7-2.7 ms
        of system time a frame on a {7,3} ripple at 1024², on the thread that bins), where a reused one
        costs none. Up to :data:`_PICTURES` are kept.
        """
        for i in range(len(self._pictures)):
            # references: the list's and getrefcount's own argument (no loop variable holds it);
            # any other is a holder
            if self._pictures[i].shape == shape and sys.getrefcount(self._pictures[i]) == 2:
                picture = self._pictures.pop(i)
                self._pictures.append(picture)  # most recently returned last
                return picture
        picture = np.empty(shape, dtype=np.uint8)
        self._pictures = self._pictures[-(_PICTURES - 1):] + [picture]
        return picture

    @_made_current
    def draw(
        self,
        motifs: Any,
        tiles: Any,
        view: Any = None,
        style: Style | None = None,
        framebuffer: Any = None,
        flip: bool = False,
        model: Any = None,
    ) -> FrameStats:
        """Render into ``framebuffer`` (default: the one given at construction) without read-back.

        ``flip=True`` puts the disc's top at the framebuffer's first row (what :meth:`frame`
        reads back as the top row); windows want the default ``False``.
        """
        fb = framebuffer if framebuffer is not None else self.target
        own = fb is None
        if own:
            fb = self._offscreen(self.samples(style or self.style))[0]
            flip = True
        return self._draw(motifs, tiles, view, style or self.style, fb, flip=flip, model=model)

    def _draw(self, motifs, tiles, view, style: Style, fb, *, flip: bool, model: Any = None) -> FrameStats:
        ctx = self.ctx
        model = self.model if model is None else projection.as_model(model)
        view = as_view(view, tiles)
        if view.shape != (2, 2):
            raise ValueError(f"view must be a (2, 2) SU(1,1) matrix, got shape {view.shape}")
        parts = self._motif_parts(motifs, tiles)
        self._edge_view = view  # (edges given by the tiles themselves are composed with it when folded)
        if style.edges and (getattr(tiles, "p", None) is None or getattr(tiles, "q", None) is None):
            raise ValueError("style.edges needs tiles with p and q attributes (the {p,q} of the tiling)")
        raw = parts[0][2:4]  # the tiles' own maps (edge ownership is a property of the tiles alone)
        if abs(view[0, 0]) > _FOLD_VIEW:
            # The shader composes view·tile in float32. A view far from the identity and the
            # tiles selected for it are both large while their product (bounded for every tile
            # drawn) is not: float32 would cancel whole pixels away. Compose in float64 here.
            va, vb = view[0, 0], view[0, 1]
            parts = [(layer, curves, *compose_rows(va, vb, ta, tb), refl, cols) for layer, curves, ta, tb, refl, cols in parts]
            view = IDENTITY
        ta, tb = parts[0][2:4]
        n_colors = int(getattr(tiles, "n_colors", 0) or 0)
        # (a one-colour palette is a deliberate choice; a short one is probably not; a colormap
        # is sampled at n_colors)
        if (style.fill and not isinstance(style.palette, str) and n_colors > len(style.palette) > 1
                and not self._warned_palette):
            warnings.warn(
                f"the tiling uses {n_colors} colours but the palette has {len(style.palette)}: "
                "some neighbouring tiles will share a fill colour",
                stacklevel=3,
            )
            self._warned_palette = True
        w, h = self.size
        radius, center = self.geometry(style)

        fb.use()
        ctx.viewport = (0, 0, w, h)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)
        ctx.enable(ctx.BLEND)
        ctx.blend_equation = ctx.FUNC_ADD
        ctx.blend_func = ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA, ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA

        common = {
            "u_view": (view[0, 0].real, view[0, 0].imag, view[0, 1].real, view[0, 1].imag),
            "u_center": center,
            "u_radius": radius,
            "u_viewport": (float(w), float(h)),
            "u_flip": -1.0 if flip else 1.0,
        }
        if not model.is_disc:
            common.update(projection.uniforms(model))
        palette_size, opaque_fill = self._palette(style.palette, n_colors) if style.fill else (1, True)
        line, fill, rim_line = self._programs(model)
        disc_p = self._progs["disc"]
        # quads of several segments only where the map is conformal (Layer.use)
        chunk = CHUNK if model.is_disc else 1
        for layer in (self._edges, *self._more_edges):
            layer.use(line, chunk=chunk)
        self._uniforms(disc_p, u_center=center, u_radius=radius, u_viewport=(float(w), float(h)),
                       u_background=style.background, u_disc=style.disc_color)
        self._uniforms(self._progs["outside"], u_viewport=(float(w), float(h)), u_background=style.background)
        if model.is_disc:
            fb.clear(*style.disc_color)
            ctx.disable(ctx.BLEND)  # the background replaces what is there: no read of the old pixels
            n_rects, n_ring = self._outside(radius, center)
            if n_rects:
                render(self._outside_vao, vertices=n_rects)
            render(self._disc_vao, vertices=n_ring)
            ctx.enable(ctx.BLEND)
        else:
            self._draw_region(model, radius, center, flip, style, fb)

        stats = FrameStats(tiles=sum(len(part[2]) for part in parts))
        # ---- motif: upload curves when they change, instances when tiles/view/size change
        geom = plan_options(self._image_size(), style)
        if not model.is_disc:
            geom["model"] = model
        layers = []
        for layer, curves, ta_k, tb_k, refl_k, cols_k in parts:
            layer.use(line, fill, rim_line, chunk=chunk)
            tiles_key = (ta_k.tobytes(), tb_k.tobytes(), refl_k.tobytes(), cols_k.tobytes(), view.tobytes(), tuple(sorted(geom.items())))
            if isinstance(curves, LoopFrame):
                # a loop of motifs, each tile at its own frame (tiler.render.loop_layer)
                loop = curves
                if layer.set_loop(loop.loop):
                    self._motif_uploads += 1
                if len(loop.lag) != len(ta_k):
                    raise ValueError(f"the loop's lag has {len(loop.lag)} entries for {len(ta_k)} tiles (one per tile)")
                if layer.set_instances(ta_k, tb_k, refl_k, cols_k, view, geom, (tiles_key, loop.lag.tobytes(), style.fill),
                                       lag=loop.lag, with_rims=style.fill):
                    self._instance_uploads += 1
                layer.set_step(loop.step, coarser=style.outlines and style.line_width >= 1.0, fill=style.fill)
            else:
                key = tuple(c.tobytes() for c in curves)
                if layer.set_curves(curves, key):
                    self._motif_uploads += 1
                if layer.set_instances(ta_k, tb_k, refl_k, cols_k, view, geom, (tiles_key, style.fill), with_rims=style.fill):
                    self._instance_uploads += 1
            layers.append(layer)
        counts = [layer.drawn for layer in layers]  # per layer and level: copies drawn, as triangles or sprites
        stats.drawn = int(sum(n for c in counts for n in c))
        stats.levels = [sum(c[k] for c in counts if k < len(c)) for k in range(max(len(c) for c in counts))]

        if style.fill:
            self._uniforms(fill, **common, u_palette=0, u_palette_size=palette_size)
            if opaque_fill:
                ctx.disable(ctx.BLEND)  # opaque fills: skipping the blend saves a read per pixel
            coarser = style.outlines and style.line_width >= 1.0
            for layer in layers:
                stats.triangles += layer.draw_fill(coarser=coarser)
            ctx.enable(ctx.BLEND)
            # copies under lod.SPRITE_PX: sprites anti-aliased by the motif's coverage (no rim)
            source = None
            if self._motif in layers:  # (its plan has sprites on the disc only; not drawn: stale ones)
                source = (self._motif, self._coverage, self._progs["sprite"], {})
            elif self._loop is not None and self._loop in layers and self._loop.sprite_program is not None:
                # a ripple: each sprite samples its own frame's coverage
                if self._loop_coverage is None:
                    self._loop_coverage = sprites.LoopCoverage(ctx, self._progs["fill"])
                source = (self._loop, self._loop_coverage, self._loop.sprite_program,
                          {"u_step": self._loop.step, "u_frames": self._loop.n_frames})
            if source is not None:
                layer, coverage, program, extra = source
                stats.sprites = sprites.draw(layer, coverage, program, fb, (0, 0, w, h), _COVERAGE_UNIT,
                                             dict(common, u_palette=0, u_palette_size=palette_size, **extra),
                                             margin=self.window is not None)
            # a 1 px rim in each tile's own colour anti-aliases the fill's edge wherever no
            # outline of at least 1.2 px covers it (thin outlines near the boundary, or none)
            self._uniforms(line, **common, u_width=1.0, u_hyperbolic=0, u_color_mode=1,
                           u_palette=0, u_palette_size=palette_size)
            for layer in layers:
                stats.segments += layer.draw_rims(coarser=coarser)
        # line layers, each in one pass with ordinary blending (the strips do not overlap themselves)
        if style.edges and style.edge_width > 0:
            self._uniforms(line, u_color=style.edge_color)
            stats.segments += self._draw_edges(tiles, raw, ta, tb, view, style, common, geom)
            stats.edges = int(sum(n for layer in (self._edges, *self._more_edges) if layer.instance_key is not None
                                  for _, n in layer.counts))
        if style.outlines and style.line_width > 0:
            self._uniforms(line, **common, u_width=style.line_width, u_hyperbolic=1, u_color_mode=0, u_color=style.line_color)
            for layer in layers:
                stats.segments += layer.draw_lines(outlined_only=True)
            if any(n for layer in layers for n in layer.rimmed_counts):
                # thin outlines with the fill's rim under them, one premultiplied pass (the rim
                # is then drawn after the tiling's edges: they meet only where a motif touches them)
                self._uniforms(rim_line, **common, u_width=style.line_width, u_hyperbolic=1, u_color=style.line_color,
                               u_palette=0, u_palette_size=palette_size)
                ctx.blend_func = ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA, ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA
                for layer in layers:
                    stats.segments += layer.draw_rimmed_lines()
                ctx.blend_func = ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA, ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA
        if style.boundary and style.boundary_width > 0:
            self._uniforms(line, u_color=style.boundary_color)
            if model.is_disc:
                stats.segments += self._draw_ring(radius, style, common)
            else:
                stats.segments += self._draw_bounds(model, radius, style, common)
        stats.motif_uploads = self._motif_uploads
        stats.instance_uploads = self._instance_uploads
        self.stats = stats
        return stats

    def _motif_parts(self, motifs: Any, tiles: Any) -> list[tuple]:
        """``(layer, curves, a, b, reflected, colors)`` per motif drawn: one, or one per face group
        of a uniform tiling's :class:`tiler.render.uniform.FaceGroups` (``motifs`` then a
        :class:`tiler.render.uniform.MotifGroups`, one motif per group)."""
        groups = getattr(tiles, "groups", None)
        if isinstance(motifs, LoopFrame):  # a ripple: tiler.render.loop_layer
            if groups is not None:
                raise ValueError("a ripple draws one motif loop: it cannot be combined with motifs on several face kinds")
            return [(self._loop_layer(), motifs, *tile_fields(tiles))]
        if groups is None:
            return [(self._motif, as_curves(motifs), *tile_fields(tiles))]
        per = getattr(motifs, "groups", None)
        if per is None or len(per) != len(groups):
            raise ValueError(f"tiles in {len(groups)} face groups need one motif per group "
                             "(a tiler.render.uniform.MotifGroups)")
        while len(self._more_motifs) < len(groups) - 1:
            self._more_motifs.append(Layer(self.ctx, self._progs["line"], self._progs["fill"]))
        layers = (self._motif, *self._more_motifs)
        return [(layer, as_curves(m), *tile_fields(g)) for layer, m, g in zip(layers, per, groups)]

    def _draw_edges(self, tiles, raw, ta, tb, view, style, common, geom) -> int:
        """Each edge once: the base arc instanced by ``T · R(2πk/p) · E`` for the edges k each tile owns."""
        p, q = int(tiles.p), int(tiles.q)
        own_groups = getattr(tiles, "edge_groups", None)  # uniform tilings: tiler.render.uniform
        if own_groups is None and getattr(tiles, "edge_instances", None) is not None:
            def own_groups() -> list:
                return [tiles.edge_instances()]
        if own_groups is not None:
            segments = 0
            groups = own_groups()
            while len(self._more_edges) < len(groups) - 1:
                self._more_edges.append(Layer(self.ctx, self._edges.line_prog, None, closed=False))
            for layer in self._more_edges[len(groups) - 1:]:
                layer.counts = []  # (layers beyond this tiling's edge lengths draw nothing)
                layer.instance_key = None
            for layer, (key, arc, ea, eb) in zip((self._edges, *self._more_edges), groups):
                layer.set_curves([arc], key)
                if ta is not raw[0]:  # the view was folded into the tiles' maps: fold it into the edges'
                    ea, eb = compose_rows(self._edge_view[0, 0], self._edge_view[0, 1], ea, eb)
                egeom = dict(geom, line_width=style.edge_width)
                n = len(ea)
                layer.set_instances(ea, eb, np.zeros(n, bool), np.zeros(n, np.int64), view, egeom,
                                    (key, ea.tobytes(), eb.tobytes(), view.tobytes(), tuple(sorted(egeom.items()))))
                self._uniforms(layer.line_prog, **common, u_width=style.edge_width, u_hyperbolic=1, u_color_mode=0)
                segments += layer.draw_lines(outlined_only=True)
            return segments
        for layer in self._more_edges:
            layer.counts = []
            layer.instance_key = None
        self._edges.set_curves([edge_arc.edge_arc(p, q)], (p, q))
        egeom = dict(geom, line_width=style.edge_width)
        ekey = (p, q, ta.tobytes(), tb.tobytes(), view.tobytes(), tuple(sorted(egeom.items())))
        if ekey != self._edges.instance_key:
            # which tile draws which edge depends on the tiles only: kept while they stay (the view,
            # size or style may change every frame without a new lookup)
            ra, rb = raw
            tile_index = getattr(tiles, "tile", None)
            sel_view = getattr(tiles, "view", None)
            okey = (p, q, ra.tobytes(), rb.tobytes(),
                    None if tile_index is None else np.asarray(tile_index).tobytes(),
                    None if sel_view is None else np.asarray(getattr(sel_view, "matrix", sel_view)).tobytes())
            if okey != self._owned_key:
                self._owned = adjacency.owned_edges(tiles, ra, rb)
                self._owned_key = okey
            ea, eb = adjacency.edge_maps(ta, tb, self._owned, p, q)
            n = len(ea)
            self._edges.set_instances(ea, eb, np.zeros(n, bool), np.zeros(n, np.int64), view, egeom, ekey)
        self._uniforms(self._edges.line_prog, **common, u_width=style.edge_width, u_hyperbolic=1, u_color_mode=0)
        return self._edges.draw_lines(outlined_only=True)

    def _draw_ring(self, radius: float, style: Style, common: dict) -> int:
        n = int(min(max(64, 2 * np.pi * radius / 4.0), 4096))
        if self._ring_radius != n:
            ring = np.exp(2j * np.pi * np.arange(n) / n) * (1.0 - 1e-12)
            self._ring.set_curves([ring], n)
            self._ring_radius = n
        if self._ring.instance_key is None:
            # the ring is drawn by the identity, with constant width: never culled or decimated
            self._ring.plan = None
            data = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]], dtype=np.float32)
            write(self._ring.levels[0]["inst"], data)
            self._ring.counts = [(1, 1)] + [(0, 0)] * (self._ring.n_levels - 1)
            self._ring.instance_key = "identity"
        ring_common = dict(common, u_view=(1.0, 0.0, 0.0, 0.0))
        self._uniforms(self._progs["line"], **ring_common, u_width=style.boundary_width, u_hyperbolic=0, u_color_mode=0)
        return self._ring.draw_lines()

    def _reach(self, radius: float) -> float:
        """Half the screen's larger side in disc radii, doubled: what boundary images are clipped to."""
        return max(self._image_size()) / radius + 1.0  # (of the whole image, in a window)

    def _draw_region(self, model: projection.Model, radius: float, center, flip: bool, style: Style, fb) -> None:
        """The disc's colour, then the background outside the model's image of the disc (nothing
        for models whose boundary lies at infinity)."""
        ctx = self.ctx
        fb.clear(*style.disc_color)
        key = (model, self.size, radius, center, flip)
        if key != self._region_key:
            reach = self._reach(radius)
            poly = projection.region_polygon(model, reach)
            self._region_count = 0
            if poly is not None:
                # a strip from the image's outline out along rays from the image of the centre
                # (every image is star-shaped about it) to beyond the screen: only the outside is drawn
                c = complex(projection.screen(np.zeros(1), model)[0])
                poly = np.append(poly, poly[0])
                d = poly - c
                outer = c + d / np.maximum(np.abs(d), 1e-12) * (3.0 * reach)
                strip = np.empty(2 * len(poly), dtype=np.complex128)
                strip[0::2], strip[1::2] = poly, outer
                sy = -1.0 if flip else 1.0
                data = np.column_stack([center[0] + radius * strip.real, center[1] + sy * radius * strip.imag])
                write(self._region_vbo, data.astype(np.float32))
                self._region_count = len(data)
            self._region_key = key
        if self._region_count:
            ctx.disable(ctx.BLEND)
            self._region_vao.render(mode=ctx.TRIANGLE_STRIP, vertices=self._region_count)
            ctx.enable(ctx.BLEND)

    def _draw_bounds(self, model: projection.Model, radius: float, style: Style, common: dict) -> int:
        """The image of the boundary (circle, line, two lines, horizon), constant width, clipped."""
        key = (model, self.size, radius)
        if key != self._bounds_key:
            # segments about 4 px long, as the disc's rim
            runs = projection.boundary_runs(model, self._reach(radius), step=4.0 / radius)
            for layer, closed in zip(self._bounds, (True, False)):
                curves = [pts for pts, c in runs if c == closed]
                layer.counts = [(0, 0)] * max(layer.n_levels, 1)
                if not curves:
                    continue
                layer.set_curves(curves, (key, closed))
                layer.plan = None
                data = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]], dtype=np.float32)
                write(layer.levels[0]["inst"], data)
                layer.counts = [(1, 1)] + [(0, 0)] * (layer.n_levels - 1)
            self._bounds_key = key
        flat = dict(common, u_view=(1.0, 0.0, 0.0, 0.0))  # the points are on the screen already: the plain program
        self._uniforms(self._progs["line"], **flat, u_width=style.boundary_width, u_hyperbolic=0, u_color_mode=0,
                       u_color=style.boundary_color)
        return sum(layer.draw_lines() for layer in self._bounds)

    @staticmethod
    def _uniforms(prog: Any, **values: Any) -> None:
        set_uniforms(prog, values)

    def _palette(self, palette: Any, n_colors: int) -> tuple[int, bool]:
        """Bind the palette's colour table (uploaded when it changes) to texture unit 0; its
        length, and whether every colour is opaque."""
        key = (palette, n_colors if isinstance(palette, str) else 0)
        if key != self._palette_key:
            table = palettes.cached_colors(palette, n_colors)
            m = len(table)
            width, rows = min(m, 1024), -(-m // 1024)
            data = np.zeros((rows * width, 4), np.float32)
            data[:m] = table
            if self._palette_tex is None or self._palette_tex.size != (width, rows):
                if self._palette_tex is not None:
                    self._palette_tex.release()
                self._palette_tex = self.ctx.texture((width, rows), 4, dtype="f4")
                self._palette_tex.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
            self._palette_tex.write(data.tobytes())
            self._palette_info = (m, bool(np.all(table[:, 3] >= 1.0)))
            self._palette_key = key
        self._palette_tex.use(location=0)
        return self._palette_info

    def release(self) -> None:
        """Free the GPU objects (and the context, if the renderer made it)."""
        self._release_objects()
        if self._own_ctx:
            self.ctx.release()

    @_made_current
    def _release_objects(self) -> None:
        for layer in (self._motif, self._edges, self._ring, *self._bounds, *self._more_motifs, *self._more_edges,
                      *([self._loop] if self._loop else [])):
            layer.release()
        self._coverage.release()
        if self._loop_coverage is not None:
            self._loop_coverage.release()
        self._region_vao.release()
        self._region_vbo.release()
        self.resize((1, 1))
        self._disc_vao.release()
        self._disc_vbo.release()
        self._outside_vao.release()
        self._outside_vbo.release()
        for prog in (*self._progs.values(), *self._model_progs.values()):
            prog.release()
        if self._palette_tex is not None:
            self._palette_tex.release()
            self._palette_tex = None

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()

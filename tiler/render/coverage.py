"""The motif's coverage texture: anti-aliased fills for small copies, without triangles or rim.

A copy a few pixels across gets no anti-aliasing rim (a 1 px rim would add half a pixel all
round, :data:`tiler.render.lod.RIM_PX`); filled with triangles alone its edge is jagged, and up
to several pixels a triangulated copy with its rim is both slower and less exact than a sprite.
Such copies (under :data:`tiler.render.lod.SPRITE_PX`) are drawn as *sprites* instead (``shaders/sprite.glsl``): one square per copy, over the image
of the smallest circle that holds the motif (:func:`tiler.render.lod.enclosing_circle`), whose pixels look
up, through the inverse of the copy's map, how much of them the motif covers. That lookup is
this texture: the motif's even–odd interior (the fill's own triangles, at a level fine enough for
segments of about a texel, :data:`SEGMENT`) rendered once per motif into a :data:`SIZE` ² R8 texture
of the square ``|Re z|, |Im z| <= BOX·ρ``, with box-averaged mipmaps. A pixel samples the level
whose texels are about half its footprint, so its value is the covered fraction of the pixel,
near enough (the test measures it against 8×8 supersampling), and the sum over a copy is its area.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tiler.render.layers import Layer, set_uniforms, write
from tiler.render.lod import SPRITE_PX

__all__ = ["Coverage", "LoopCoverage", "draw", "fine_level", "SIZE", "BOX", "BIAS", "LEVELS", "CIRCLES_UNIT"]

#: Texels a side: a texel is a quarter of a pixel on the largest sprite (:data:`SPRITE_PX`), whose
#: pixels sample level 0 (at 128², copies of 8-16 px were off by 0.09-0.12 of a pixel's coverage
#: on their edge pixels and drew tails of up to 0.14 beyond 1.5 px from their bounding circle; at
#: 256², 0.07-0.09 and none: tests/test_coverage.py)
SIZE = 256
#: The texture spans the motif's bounding radius times this (a margin of empty texels, so that
#: the coarse mipmap levels that sub-pixel copies sample stay empty outside the motif).
BOX = 2.0
#: Mipmap level bias: texels of about half the pixel's footprint (a tent of ±½ px over boxes of
#: ½ px, close to the pixel's own box; 0 would blur the edge over about three pixels).
BIAS = -1.0
#: Mipmap levels kept: the coarsest, 4×4, still has an empty ring of texels round the motif. Pixels
#: that would want coarser ones (the far side of a copy next to the rim, whose preimage is huge)
#: sample empty texels instead of the motif's average.
LEVELS = int(np.log2(SIZE)) - 2
#: The texture unit of the white palette the coverage is drawn with (the renderer's palette is on 0,
#: the coverage itself on tiler.render.renderer's _COVERAGE_UNIT).
WHITE_UNIT = 6
#: The texture unit of a loop's per-frame enclosing circles (:attr:`LoopCoverage.circles`).
CIRCLES_UNIT = 5
#: Pixels the viewport reaches beyond the framebuffer while sprites are drawn: more than a
#: sprite's half side (the largest copy's radius plus a pixel).
MARGIN = int(np.ceil(SPRITE_PX + 1.0)) + 1
#: Segments of the level rendered, in units of the motif's bounding radius: about a texel
#: (``2 BOX / SIZE`` = 1/64), a quarter of a pixel on the largest sprite (:data:`SPRITE_PX`).
SEGMENT = 0.015


def fine_level(nominal_counts: list[int], perimeter: float, rho: float) -> int:
    """The coarsest level whose nominal segments are at most :data:`SEGMENT` ρ long (else the
    finest): its polygon is within ``lod.CHORD`` of that, far under a texel, of the finest one."""
    counts = np.asarray(nominal_counts, dtype=np.float64)
    needed = perimeter / max(rho, 1e-300) / SEGMENT
    return max(int(np.searchsorted(-counts, -needed, side="right")) - 1, 0)


class Coverage:
    """The coverage texture of one layer's motif, redrawn when its curves change."""

    def __init__(self, ctx: Any, fill_prog: Any) -> None:
        import moderngl

        self.ctx = ctx
        self.fill_prog = fill_prog  # the plain disc's fill program: draws the motif's triangles
        self.texture = ctx.texture((SIZE, SIZE), 1, dtype="f1")
        self.texture.repeat_x = self.texture.repeat_y = False
        self._filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
        self.fbo = ctx.framebuffer(color_attachments=[self.texture])
        self._identity = ctx.buffer(np.array([1, 0, 0, 0, 0, 0], dtype=np.float32))
        # a one-colour white palette (lib/palette.glsl), on a texture unit of its own
        self._white = ctx.texture((1, 1), 4, data=b"\xff\xff\xff\xff")
        self._vaos: dict[int, Any] = {}
        self.key: Any = None
        self.box = 1.0  # the texture's half side in the motif's coordinates

    def update(self, layer: Layer) -> bool:
        """Redraw the texture from ``layer``'s current curves unless done for them already; True
        if redrawn. Leaves the coverage framebuffer bound: the caller binds its own again."""
        if layer.key == self.key:
            return False
        k = fine_level(layer.nominal_counts, layer.perimeter, layer.rho)
        count = layer._fill_level(k)
        vao = self._vaos.get(k)
        if vao is None:
            lv = layer.levels[k]
            vao = self._vaos[k] = self.fill_vao(lv["fill_vbo"], lv["fill_ibo"])
        self.box = BOX * max(layer.rho, 1e-12)
        self.draw_triangles(vao, count)
        self.texture.build_mipmaps(max_level=LEVELS)
        self.texture.filter = self._filter
        self.key = layer.key
        return True

    def fill_vao(self, vbo: Any, ibo: Any) -> Any:
        """A vertex array of the fill program over triangles ``vbo``/``ibo``, as the central tile (identity map)."""
        return self.ctx.vertex_array(
            self.fill_prog, [(vbo, "2f", "in_pos"), (self._identity, "4f 2f/i", "in_ab", "in_flags")], index_buffer=ibo)

    def draw_triangles(self, vao: Any, count: int) -> None:
        """Clear the texture (level 0) and draw ``count`` indices of ``vao`` (:meth:`fill_vao`) into
        it, white on black, in the square of half side :attr:`box`; no mipmaps."""
        half = 0.5 * SIZE
        prog = self.fill_prog
        self._white.use(location=WHITE_UNIT)
        for name, value in (("u_view", (1.0, 0.0, 0.0, 0.0)), ("u_center", (half, half)), ("u_radius", half / self.box),
                            ("u_viewport", (float(SIZE), float(SIZE))), ("u_flip", 1.0), ("u_palette_size", 1),
                            ("u_palette", WHITE_UNIT)):
            prog[name].value = value  # (the renderer sets the fill program's own again before each fill)
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = (0, 0, SIZE, SIZE)
        self.fbo.clear(0.0, 0.0, 0.0, 0.0)
        ctx.disable(ctx.BLEND)  # (the caller enables what it needs again)
        if count:
            vao.render(vertices=count)

    def release(self) -> None:
        """Free the texture, its framebuffer and vertex arrays."""
        for vao in self._vaos.values():
            vao.release()
        self._vaos = {}
        for obj in (self.fbo, self.texture, self._identity, self._white):
            obj.release()


class LoopCoverage:
    """The coverage textures of a motif loop's K frames (:class:`tiler.render.loop_layer.LoopLayer`):
    layer k of a texture array is frame k's, all in one square (the largest frame's, :attr:`box`),
    so that a sprite samples its own frame's layer (``shaders/sprite.glsl`` compiled with ``LOOP``).
    Each frame is drawn as :class:`Coverage` draws a motif, read back (16 KB) into its layer, and the
    array's mipmaps built once per loop."""

    def __init__(self, ctx: Any, fill_prog: Any) -> None:
        import moderngl

        self.ctx = ctx
        self._scratch = Coverage(ctx, fill_prog)  # draws one frame at a time
        self._vbo = ctx.buffer(reserve=16)
        self._ibo = ctx.buffer(reserve=16)
        self._vao = self._scratch.fill_vao(self._vbo, self._ibo)
        self._filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
        self.texture: Any = None
        #: K × 1 float32 RGBA: frame k's smallest enclosing circle (centre, radius), which its
        #: sprites are drawn over
        self.circles: Any = None
        self.key: Any = None
        self.box = 1.0

    def update(self, layer: Any) -> bool:
        """Redraw every frame's layer from ``layer`` (a LoopLayer) unless done for its loop already;
        True if redrawn. Leaves the coverage framebuffer bound: the caller binds its own again."""
        if layer.key == self.key:
            return False
        import moderngl

        frames = layer.frames_for_coverage()
        k = len(frames)
        if self.texture is None or self.texture.size[2] != k:
            if self.texture is not None:
                self.texture.release()
            self.texture = self.ctx.texture_array((SIZE, SIZE, k), 1, dtype="f1")
            self.texture.repeat_x = self.texture.repeat_y = False
        if self.circles is None or self.circles.width != k:
            if self.circles is not None:
                self.circles.release()
            self.circles = self.ctx.texture((k, 1), 4, dtype="f4")
            self.circles.filter = (moderngl.NEAREST, moderngl.NEAREST)
        rows = np.zeros((k, 4), np.float32)
        for f, (centre, radius) in enumerate(layer.circles):
            rows[f, :3] = centre.real, centre.imag, radius
        self.circles.write(rows.tobytes())
        self.box = self._scratch.box = BOX * max(layer.rho, 1e-12)
        for f, (pts, tris) in enumerate(frames):
            write(self._vbo, pts)
            write(self._ibo, tris)
            self._scratch.draw_triangles(self._vao, len(tris))
            self.texture.write(self._scratch.fbo.read(components=1, dtype="f1"), viewport=(0, 0, f, SIZE, SIZE, 1))
        self.texture.build_mipmaps(max_level=LEVELS)
        self.texture.filter = self._filter
        self.key = layer.key
        return True

    def release(self) -> None:
        """Free the texture array, the scratch texture and the buffers."""
        self._vao.release()
        for obj in (self._vbo, self._ibo, self.texture, self.circles):
            if obj is not None:
                obj.release()
        self._scratch.release()


def draw(layer: Layer, coverage: "Coverage | LoopCoverage", prog: Any, fb: Any, viewport: tuple[int, int, int, int],
         unit: int, uniforms: dict, margin: bool = False) -> int:
    """Draw ``layer``'s sprites into ``fb`` with ``prog`` (``shaders/sprite.glsl``), redrawing the
    coverage texture first if the curves changed; returns the sprites drawn.

    ``uniforms``: the frame's common ones (view, centre, radius, viewport, flip, palette).
    ``margin``: widen the viewport by :data:`MARGIN` while drawing, for a framebuffer that is a
    window of a larger image (points are clipped by their centre: a copy centred just outside the
    window still draws its part inside). A whole image needs none: every copy is centred in the disc.
    """
    if not any(n for n, _ in layer.sprite_counts):
        return 0
    import moderngl

    ctx = coverage.ctx
    if coverage.update(layer):
        fb.use()
        ctx.viewport = viewport
    pad = 0
    if margin:
        x, y, w, h = viewport
        most = ctx.info.get("GL_MAX_VIEWPORT_DIMS") or (1 << 14, 1 << 14)
        pad = max(min(MARGIN, (int(min(most)) - max(w, h)) // 2), 0)  # within the GL's largest viewport
        ctx.viewport = (x - pad, y - pad, w + 2 * pad, h + 2 * pad)
    ctx.enable(ctx.BLEND | moderngl.PROGRAM_POINT_SIZE)  # sprites blend their coverage over what is drawn
    coverage.texture.use(location=unit)
    values = dict(uniforms, u_box=float(coverage.box), u_bias=BIAS, u_coverage=unit, u_margin=float(pad))
    if isinstance(coverage, LoopCoverage):
        coverage.circles.use(location=CIRCLES_UNIT)
        values["u_circles"] = CIRCLES_UNIT
    else:
        centre, radius = layer.circle
        values["u_circle"] = (centre.real, centre.imag, radius)
    set_uniforms(prog, values)
    drawn = layer.draw_sprites()
    ctx.disable(moderngl.PROGRAM_POINT_SIZE)
    if pad:
        ctx.viewport = viewport
    return drawn

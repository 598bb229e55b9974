"""Level of detail and culling, decided on the CPU per tile before drawing.

A motif of ``n`` vertices per curve is kept at levels of detail, finest first. Level k stands
for the power-of-two decimation that keeps every ``2^k``-th vertex (down to ``min_vertices`` per
curve): its *nominal* vertex count ``n / 2^k`` is what the plan below reads. Closed curves do not
keep those vertices, though, but the ones a polygon within a chord tolerance of the finest one
needs (:mod:`tiler.render.simplify`): a copy drawn at level k departs from its motif by about
``lod_px / 24`` pixels (0.125 px by default) at the scale the plan reads from its size; a copy
near the rim draws the side facing the centre up to ~3× larger, and its error with it (at most
0.8 px on random placements, tests/test_simplify.py), with long chords
on straight sides and every sharp corner kept. For each tile the renderer needs only one number:
how large the tile's copy of the motif is on screen. The motif lies inside the
Euclidean circle ``|z| ≤ ρ`` about the central tile's centre; an SU(1,1) map
``z ↦ (a z + b)/(conj(b) z + conj(a))`` sends that circle to a circle of radius
``ρ / (|a|² − |b|² ρ²)`` centred at ``a b (1 − ρ²) / (|a|² − |b|² ρ²)`` (exact, no sampling).
From that radius in pixels come the cull decision (smaller than ``min_tile_px``), the level
(segments about ``lod_px`` long), and whether the outline is wide enough to draw at all.
So the segments drawn per frame grow with the pixels the tiles cover, not with tiles × n.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from core.disc import compose_rows
from numpy.typing import NDArray

__all__ = ["decimate", "enclosing_circle", "image_circles", "Motif", "Plan", "plan", "disc_geometry", "CHORD", "RIM_PX",
           "SPRITE_PX"]

#: Copies under this radius in pixels never get an anti-aliasing rim (a 1 px rim would fatten
#: them visibly, by about 40 % at 2 px).
RIM_PX = 2.5

#: Copies under this radius in pixels are drawn on the disc as sprites, anti-aliased by the
#: motif's coverage texture (:mod:`tiler.render.coverage`), unless an outline of 1.2 px or more
#: covers their edge; layers that draw no sprites fill them with triangles (and a rim from
#: :data:`RIM_PX` up). Up to 16 px a sprite is the more accurate picture: against an 8×8
#: supersampled frame of {7,3} and {6,4} at 1024², the mean error in the outer ring of the disc
#: fell from 12.0 to 10.0 and from 7.0 to 6.1 (of 255) going from 2.5 px to 8 px, and from 8 px
#: to 16 px (with the coverage texture at 256², :mod:`tiler.render.coverage`) the mean error in
#: the ring 0.85-1 of the radius from 3.35-5.33 to 3.12-4.21 ({7,3}, bat → butterfly) and from
#: 2.51 to 2.24 ({6,4}); each step took 6-13 % less CPU (one point per copy instead of its
#: triangles and rim; a {7,3} ripple at 1024²: 8-10 % less, two renderers in one process).
SPRITE_PX = 16.0


def disc_geometry(size: tuple[int, int], margin_px: float) -> tuple[float, tuple[float, float]]:
    """Disc radius and centre in pixels for an image of ``size`` = (w, h): centred, ``margin_px``
    short of the shorter side."""
    w, h = size
    return max(0.5 * min(w, h) - margin_px, 1.0), (0.5 * w, 0.5 * h)


def decimate(curves: list[NDArray[np.complex128]], min_vertices: int = 8) -> list[list[NDArray[np.complex128]]]:
    """Power-of-two vertex subsets of each curve: level k keeps every ``2**k``-th vertex.

    A curve never drops below ``min(len(curve), min_vertices)`` vertices (its stride stops
    growing at the last power of two that keeps them); levels are added while at least one
    curve still gets coarser.

    Returns
    -------
    list of levels, each a list of complex arrays (one per curve, closed implicitly).
    """
    levels = [list(curves)]
    k = 1
    while True:
        stride = 1 << k
        level = []
        coarser = False
        for c in curves:
            n = len(c)
            # the largest power of two <= stride that keeps min_vertices (power-of-two strides
            # only: a curve with a k-fold symmetry and n divisible by k·2^j keeps it)
            cap = max(1, n // max(min_vertices, 1))
            s = min(stride, 1 << (cap.bit_length() - 1))
            level.append(c[::s])
            coarser |= len(level[-1]) < len(levels[-1][len(level) - 1])
        if not coarser:
            return levels
        levels.append(level)
        k += 1


#: A closed curve's level k keeps a chord within this fraction of its nominal segment length
#: (the motif's perimeter over the level's nominal vertex count) of the finest polygon: on a
#: copy the plan draws at level k, that is at most ``lod_px`` × this many pixels.
CHORD = 1.0 / 24.0

#: Level k is simplified from level k − BASE_STEP (:class:`Motif`).
BASE_STEP = 3


class Motif:
    """A motif's LOD levels and the numbers the per-tile plan needs.

    Level k of closed curves is, for the copies the plan draws at the nominal count of
    :func:`decimate`'s level k, a polygon of the curves' own vertices within ``CHORD`` times the
    nominal segment length ``λ`` of the finest one, with chords at most ``sqrt(4 CHORD λ)`` long
    (what the Möbius maps' bending allows for the same error, :mod:`tiler.render.simplify`);
    level 0 is the curves themselves. Open polylines (the tiling's edge arcs) keep every
    ``2^k``-th vertex and both ends at every level, go down to 2 segments each, and their counts
    count segments.

    Levels are simplified when first asked for (:meth:`level`): a frame draws a few of them,
    and the finest ones of a large motif rarely. Level k is simplified from level
    ``k − BASE_STEP`` (from the curves themselves up to that), with the tolerance left after
    that level's own: the distance to a chord is convex along a segment, so a chord within
    ``δ`` of the base level's vertices is within ``δ`` of its polygon, and that polygon is within
    its own tolerance (1/8 of level k's) of the curve. A curve keeps at least as many vertices
    as :func:`decimate` keeps (8, or all it has).

    Attributes
    ----------
    nominal_counts : list of int
        Per level, the vertex count of its power-of-two decimation, which the plan compares
        with a copy's perimeter in pixels.
    rho, perimeter : float
        Euclidean bounding radius about 0 and total Euclidean length of the curves.
    circle : (complex, float)
        The smallest circle holding every vertex (:func:`enclosing_circle`).
    """

    def __init__(self, curves: list[NDArray[np.complex128]], closed: bool = True) -> None:
        self.closed = closed
        self.curves = list(curves)
        seg = [np.abs(np.diff(c)) for c in curves]
        self.perimeter = float(sum(np.sum(s) + closed * abs(c[0] - c[-1]) for c, s in zip(curves, seg)))
        self.rho = float(max(np.max(np.abs(c)) for c in curves))
        if closed:
            self._uniform = decimate(curves)
        else:
            self._uniform = [[s if s[-1] == c[-1] else np.append(s, c[-1]) for c, s in zip(curves, lv)]
                             for lv in decimate(curves, min_vertices=2)]
        self.nominal_counts = [sum(len(c) - (not closed) for c in lv) for lv in self._uniform]
        self.n_levels = len(self._uniform)
        self._levels: list[list[NDArray[np.complex128]] | None] = [None] * self.n_levels
        self._levels[0] = self.curves
        self._orders: list[int] | None = None
        # (curve, level) -> its polygon, the indices kept (a base for coarser levels), their tolerance
        self._keeps: dict[tuple[int, int], tuple[NDArray[np.complex128], NDArray[np.int64], float]] = {}

    @functools.cached_property
    def circle(self) -> tuple[complex, float]:
        """The smallest circle holding every vertex, ``(centre, radius)``: sprites are drawn over
        its image. Found when first asked for (edges and outlines-only frames never ask)."""
        return enclosing_circle(np.concatenate(self.curves))

    @classmethod
    def from_curves(cls, curves: list[NDArray[np.complex128]], closed: bool = True) -> "Motif":
        """The levels of closed curves, or (``closed=False``) of open polylines."""
        return cls(curves, closed)

    def level(self, k: int) -> list[NDArray[np.complex128]]:
        """Level ``k``'s curves (simplified on first use)."""
        got = self._levels[k]
        if got is None:
            if not self.closed:
                got = self._uniform[k]
            else:
                got = [self._simplified(j, k)[0] for j in range(len(self.curves))]
            self._levels[k] = got
        return got

    @property
    def levels(self) -> list[list[NDArray[np.complex128]]]:
        """Every level's curves, finest first."""
        return [self.level(k) for k in range(self.n_levels)]

    def _simplified(self, j: int, k: int) -> tuple[NDArray[np.complex128], NDArray[np.int64], float]:
        """Curve j at level k: its polygon, the indices it keeps, and its tolerance."""
        c = self.curves[j]
        if k == 0:
            return c, np.arange(len(c), dtype=np.int64), 0.0
        got = self._keeps.get((j, k))
        if got is None:
            from tiler.render.fill import NOTICE
            from tiler.render.simplify import rotational_order, simplify

            NOTICE()  # (the simplifier's kernels are the renderer's, compiled with the fill's)
            if self._orders is None:
                self._orders = [rotational_order(x) for x in self.curves]
            _, base_keep, base_tol = self._simplified(j, max(k - BASE_STEP, 0))
            lam = self.perimeter / max(self.nominal_counts[k], 1)
            tol = max(CHORD * lam, base_tol)
            sub = simplify(c[base_keep], tol - base_tol, np.sqrt(4.0 * CHORD * lam), self._orders[j])
            if len(sub) >= min(len(c), 8):
                got = (c[base_keep[sub]], base_keep[sub], tol)
            else:  # a curve small against the tolerance: decimate's minimum drawn, the base kept for finer work
                got = (self._uniform[k][j], base_keep, base_tol)
            self._keeps[(j, k)] = got
        return got


#: :func:`enclosing_circle` finds the circle of at most this many of the points (evenly taken).
ENCLOSING_POINTS = 512


def enclosing_circle(points: NDArray[np.complex128]) -> tuple[complex, float]:
    """The smallest circle that holds ``points``: ``(centre, radius)``.

    Welzl's incremental construction over the points' convex hull, in a fixed shuffled order
    (deterministic); the radius returned is then the largest distance from that centre to any
    of the points, so every point is inside whatever the rounding. Of more than
    :data:`ENCLOSING_POINTS` points every k-th is taken for the construction (a curve of 65,536
    points would take ~50 ms in the hull alone, each time a motif changes; 512 take ~1 ms); the circle is then
    at most a sampling step wider than the smallest. Sprites are drawn over the
    image of this circle (:mod:`tiler.render.coverage`): a motif whose bounding circle about 0 is
    much larger than the motif (one off centre, or long and thin) draws far fewer empty pixels.
    """
    every = np.asarray(points, dtype=np.complex128).ravel()
    if len(every) == 0:
        return 0j, 0.0
    # a dense curve: the circle of every k-th point (at most ENCLOSING_POINTS), then widened to
    # hold them all (its centre is within a sampling step of the smallest circle's)
    pts = every[:: max(1, -(-len(every) // ENCLOSING_POINTS))]
    if len(pts) > 3:
        from scipy.spatial import ConvexHull, QhullError

        try:
            pts = pts[ConvexHull(np.column_stack([pts.real, pts.imag])).vertices]
        except QhullError:  # collinear: the two extreme points decide
            far = np.abs(pts - pts[0])
            end = pts[int(np.argmax(far))]
            pts = np.array([end, pts[int(np.argmax(np.abs(pts - end)))]])
    pts = pts[np.random.default_rng(0).permutation(len(pts))].tolist()

    def outside(z: complex, c: complex, r: float) -> bool:
        return abs(z - c) > r * (1.0 + 1e-12) + 1e-300

    def through(z1: complex, z2: complex, z3: complex) -> tuple[complex, float]:
        # circumcircle; for (nearly) collinear points the widest pair's diametral circle
        b, c = z2 - z1, z3 - z1
        d = 2.0 * (b.real * c.imag - b.imag * c.real)
        if abs(d) <= 1e-14 * max(abs(b), abs(c)) ** 2:
            pair = max(((z1, z2), (z1, z3), (z2, z3)), key=lambda q: abs(q[0] - q[1]))
            return 0.5 * (pair[0] + pair[1]), 0.5 * abs(pair[0] - pair[1])
        bb, cc = abs(b) ** 2, abs(c) ** 2
        o = complex(c.imag * bb - b.imag * cc, b.real * cc - c.real * bb) / d
        return z1 + o, abs(o)

    centre, radius = pts[0], 0.0
    for i, zi in enumerate(pts):
        if not outside(zi, centre, radius):
            continue
        centre, radius = zi, 0.0
        for j in range(i):
            zj = pts[j]
            if not outside(zj, centre, radius):
                continue
            centre, radius = 0.5 * (zi + zj), 0.5 * abs(zi - zj)
            for k in range(j):
                if outside(pts[k], centre, radius):
                    centre, radius = through(zi, zj, pts[k])
    return complex(centre), float(np.max(np.abs(every - centre)))


def image_circles(a: NDArray[np.complex128], b: NDArray[np.complex128], rho: float) -> tuple[NDArray, NDArray]:
    """Centres and radii of the images of the circle ``|z| = rho`` under ``[[a, b], [conj b, conj a]]``."""
    den = np.abs(a) ** 2 - np.abs(b) ** 2 * rho * rho
    # den > 0 whenever rho < 1 and |a|^2 - |b|^2 = 1 (the circle stays inside the disc)
    den = np.maximum(den, 1e-300)
    return a * b * (1.0 - rho * rho) / den, rho / den


@dataclass
class Plan:
    """What to draw for each tile: ``level[i]`` (−1 = culled), ``lines[i]`` (outline visible),
    ``covered[i]`` (no anti-aliasing rim needed: an opaque outline >= 1.2 px wide hides the fill's
    aliased edge, or the tile is under :data:`RIM_PX` in radius, where a rim would fatten it
    visibly) and ``sprites[i]`` (filled as a sprite instead of triangles, by the layers that
    draw sprites: under :data:`SPRITE_PX`, not under such an outline, and on the disc; a sprite
    needs no rim)."""

    level: NDArray[np.int64]
    lines: NDArray[np.bool_]
    radius_px: NDArray[np.float64]
    covered: NDArray[np.bool_]
    sprites: NDArray[np.bool_]

    @property
    def visible(self) -> NDArray[np.bool_]:
        return self.level >= 0


def plan(
    a: NDArray[np.complex128],
    b: NDArray[np.complex128],
    view: NDArray[np.complex128],
    *,
    rho: float,
    perimeter: float,
    vertices: list[int],
    disc_px: float,
    center_px: tuple[float, float],
    size: tuple[int, int],
    min_px: float,
    lod_px: float,
    line_width: float,
    model: Any = None,
) -> Plan:
    """Choose per tile the level of detail, or cull it.

    Parameters
    ----------
    a, b : (N,) complex
        First rows of the tiles' SU(1,1) maps ``[[a, b], [conj b, conj a]]`` (central tile -> tile i).
    view : (2, 2) complex
        The view map applied after them.
    rho, perimeter : float
        Euclidean bounding radius about 0 and total Euclidean length of the motif.
    vertices : list of int
        Each level's nominal vertex count, in all (finest first; :attr:`Motif.nominal_counts`).
    disc_px, center_px, size : float, (float, float), (int, int)
        Disc radius and centre in pixels, and the image size (for off-screen culling).
    min_px, lod_px, line_width : float
        Cull below this motif radius, target segment length, outline width at the centre.
    model : tiler.render.models.Model, optional
        A projection model other than the plain disc: sizes, positions and widths are then
        those on its screen (:func:`tiler.render.models.image_extent`).
    """
    ta = np.asarray(a, dtype=np.complex128)
    tb = np.asarray(b, dtype=np.complex128)
    # first row of view @ tile
    a, b = compose_rows(view[0, 0], view[0, 1], ta, tb)
    centre, radius = image_circles(a, b, rho)
    radius_px = radius * disc_px
    cx = center_px[0] + disc_px * centre.real
    cy = center_px[1] + disc_px * centre.imag
    z0 = b / np.conj(a)  # where the tile's centre lands
    scale0 = 1.0
    reach_px = radius_px
    if model is not None and not model.is_disc:
        from tiler.render import models

        sc, diag = models.image_extent(a, b, centre, radius, model)
        reach_px = diag * disc_px  # half the bounding box's diagonal: safe for off-screen culling
        cx = center_px[0] + disc_px * sc.real
        cy = center_px[1] + disc_px * sc.imag
        # the radius of a circle with that box (about the right perimeter for long thin images too)
        radius = diag / np.sqrt(2.0)
        radius_px = radius * disc_px
        scale0 = models.width_scale(z0, model)
    w, h = size
    on_screen = (cx + reach_px >= 0) & (cx - reach_px <= w) & (cy + reach_px >= 0) & (cy - reach_px <= h)
    visible = (radius_px >= min_px) & on_screen
    # segments needed for the motif's on-screen perimeter at about lod_px per segment
    needed = perimeter * (radius / max(rho, 1e-300)) * disc_px / lod_px
    counts = np.asarray(vertices, dtype=np.float64)
    # finest level whose vertex count is still >= needed: the coarsest adequate one
    level = np.searchsorted(-counts, -np.maximum(needed, 1.0), side="right") - 1
    level = np.clip(level, 0, len(counts) - 1)
    level = np.where(visible, level, -1)
    r0 = np.abs(z0)
    width0 = line_width * (1.0 - r0) * (1.0 + r0) * scale0
    lines = visible & (width0 >= 0.2)
    hidden = width0 >= 1.2
    small = radius_px < SPRITE_PX
    covered = visible & (hidden | (radius_px < RIM_PX))
    # sprites map pixels back through the inverse of the disc's Möbius maps: not in other models
    sprites = visible & small & ~hidden & (model is None or model.is_disc)
    return Plan(level=level.astype(np.int64), lines=lines, radius_px=radius_px, covered=covered, sprites=sprites)

"""Fills under the even–odd rule, against an independent rasterisation at pixel centres.

The reference here shares nothing with :mod:`tiler.render.fill`: each pixel centre is mapped back into
the motif's coordinates by the inverse of each tile's map (of its conjugate for a mirrored copy)
and tested by the parity of a horizontal ray's crossings with the curves. Pixels within 2 px of
the mapped curves (densely subdivided, so the band follows the true image) are not compared:
there the renderer anti-aliases and the LOD chords deviate. At most 0.1% of the other disc pixels
may differ. Also, without GL: the triangles never overlap and cover exactly the odd-parity
points, on every triangulation path (ear clipping of Clipper's rings, Triangle directly, Triangle
on Clipper's rings).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

import core
from core import shapes
from tiler.render import fill
from tiler.render.style import Style

SIZE = 320
STYLE = Style(palette=("#000000",), disc_color="#ffffff", background="#ffffff", outlines=False,
              boundary=False, edges=False)
TOLERANCE = 0.001


# ----------------------------------------------------------------------------- shapes
def star_polygon(p: int, q: int, radius: float, n: int, centre: complex = 0j) -> np.ndarray:
    """The {p/q} star polygon (its p corners joined every q-th) with n vertices along its edges."""
    corners = radius * np.exp(1j * (np.pi / 2 + 2 * np.pi * q * np.arange(p + 1) / p))
    per = n // p
    s = np.arange(per) / per
    return centre + np.concatenate([a + (b - a) * s for a, b in zip(corners[:-1], corners[1:])])


def figure_eight(rx: float, ry: float, n: int = 500) -> np.ndarray:
    t = 2 * np.pi * np.arange(n) / n
    return rx * np.sin(t) + 1j * ry * np.sin(2 * t)


def circle(r: float, n: int = 256, centre: complex = 0j) -> np.ndarray:
    return centre + r * np.exp(2j * np.pi * np.arange(n) / n)


def rose(k: int, radius: float, n: int = 256) -> np.ndarray:
    th = 2 * np.pi * np.arange(n) / n
    return radius * (1 + 0.3 * np.cos(k * th)) / 1.3 * np.exp(1j * th)


def spiral_star_inbetween() -> np.ndarray:
    """A real in-between: a spiral band blended towards the built-in star by curvature, at a t
    where it crosses itself."""
    th = np.linspace(0, 3 * np.pi, 400)
    r = 0.08 + 0.37 * th / th[-1]
    band = np.concatenate([(r + 0.025) * np.exp(1j * th), ((r - 0.025) * np.exp(1j * th))[::-1]])
    star = core.fit_to_disc(shapes.outline("star"), 0.9)
    src, tgt = core.correspond(band, star[0] if isinstance(star, list) else star, 256)
    return core.blend(src, tgt, 0.15, method="curvature").vertices


def _star5() -> np.ndarray:
    """A simple five-pointed star outline (alternating outer and inner corners), 500 vertices."""
    k = np.arange(11) % 10
    corners = np.where(k % 2 == 0, 0.5, 0.2) * np.exp(1j * (np.pi / 2 + np.pi * k / 5))
    s = np.arange(50) / 50
    return np.concatenate([a + (b - a) * s for a, b in zip(corners[:-1], corners[1:])])


def moved(curve: np.ndarray, to: complex) -> np.ndarray:
    """The curve carried by the disc automorphism taking 0 to ``to``."""
    return (curve + to) / (1 + np.conj(to) * curve)


# ----------------------------------------------------------------------------- reference
def parity(curves: list[np.ndarray], z: np.ndarray) -> np.ndarray:
    """Even–odd inside test by counting crossings of the ray from each z towards +x."""
    shape, z = np.shape(z), np.ravel(z)
    odd = np.zeros(z.shape, bool)
    for c in curves:
        a, b = c, np.roll(c, -1)
        for lo in range(0, len(c), 64):
            pa, pb = a[lo:lo + 64, None], b[lo:lo + 64, None]
            up = (pa.imag <= z.imag) != (pb.imag <= z.imag)
            with np.errstate(divide="ignore", invalid="ignore"):
                x = pa.real + (z.imag - pa.imag) * (pb.real - pa.real) / (pb.imag - pa.imag)
            odd ^= (np.count_nonzero(up & (x > z.real), axis=0) % 2).astype(bool)
    return odd.reshape(shape)


def reference(curves: list[np.ndarray], tiles, radius: float, centre: tuple[float, float]):
    """(inside, band): the even–odd union of all copies at pixel centres, and the 2 px band."""
    rows, cols = np.mgrid[0:SIZE, 0:SIZE]
    w = ((cols + 0.5 - centre[0]) + 1j * (centre[1] - rows - 0.5)) / radius
    inside = np.zeros((SIZE, SIZE), bool)
    band = np.zeros((SIZE, SIZE), bool)
    m = np.asarray(tiles.matrices)
    for a, b, refl in zip(m[:, 0, 0], m[:, 0, 1], np.asarray(tiles.reflected)):
        pts = []
        for c in curves:
            zc = np.conj(c) if refl else c
            # subdivide so the band follows the true (curved) image within a fraction of a pixel
            img = (a * zc + b) / (np.conj(b) * zc + np.conj(a))
            k = int(np.ceil(np.max(np.abs(np.roll(img, -1) - img)) * radius / 0.25)) + 1
            s = np.arange(k) / k
            zz = (zc[:, None] + (np.roll(zc, -1) - zc)[:, None] * s).ravel()
            pts.append((a * zz + b) / (np.conj(b) * zz + np.conj(a)))
        px = np.concatenate(pts)
        x, y = centre[0] + radius * px.real, centre[1] - radius * px.imag
        c0, c1 = int(max(np.floor(x.min()) - 3, 0)), int(min(np.ceil(x.max()) + 3, SIZE))
        r0, r1 = int(max(np.floor(y.min()) - 3, 0)), int(min(np.ceil(y.max()) + 3, SIZE))
        if c1 <= c0 or r1 <= r0:
            continue
        ww = w[r0:r1, c0:c1]
        u = (np.conj(a) * ww - b) / (-np.conj(b) * ww + a)
        inside[r0:r1, c0:c1] |= parity(curves, np.conj(u) if refl else u)
        near = cKDTree(np.column_stack([x, y])).query(
            np.column_stack([cols[r0:r1, c0:c1].ravel() + 0.5, rows[r0:r1, c0:c1].ravel() + 0.5]),
            distance_upper_bound=2.0)[0]
        band[r0:r1, c0:c1] |= np.isfinite(near).reshape(ww.shape)
    return inside, band


def mismatch(renderer, curves, tiles, region: float = 0.0) -> float:
    """Fraction of compared disc pixels (|w| >= region, outside the band) where the fill differs."""
    img = renderer.frame(curves, tiles, style=STYLE)
    filled = img[..., :3].astype(float).mean(axis=-1) < 128
    radius, centre = renderer.geometry(STYLE)
    inside, band = reference(curves, tiles, radius, centre)
    rows, cols = np.mgrid[0:SIZE, 0:SIZE]
    r = np.hypot(cols + 0.5 - centre[0], rows + 0.5 - centre[1]) / radius
    compared = ~band & (r < 1 - 2 / radius) & (r >= region)
    assert np.count_nonzero(inside & compared) > 50  # the case fills something to compare
    return float(np.count_nonzero((filled != inside) & compared)) / np.count_nonzero(compared)


def one_tile():
    from types import SimpleNamespace

    return SimpleNamespace(matrices=np.eye(2, dtype=complex)[None], reflected=np.array([False]),
                           colors=np.array([0]), p=7, q=3)


CASES = {
    "pentagram": lambda: [star_polygon(5, 2, 0.6, 500)],
    "figure_eight": lambda: [figure_eight(0.6, 0.35)],
    "blend_inbetween": lambda: [spiral_star_inbetween()],
    "network_with_hole": lambda: [circle(0.7), circle(0.4), circle(0.15)],  # ring and an island
    "overlapping_network": lambda: [circle(0.4, centre=-0.2), circle(0.4, centre=0.2)],
    "plain_rose": lambda: [rose(5, 0.6)],
    "plain_star": lambda: [_star5()],
}


@pytest.fixture(scope="module")
def renderer():
    from tiler.render.renderer import Renderer

    with Renderer((SIZE, SIZE)) as r:
        yield r


def test_blend_case_really_crosses_itself():
    assert core.self_intersections(spiral_star_inbetween()) > 0


@pytest.mark.gl
@pytest.mark.parametrize("name", sorted(CASES))
def test_fill_matches_even_odd_reference_in_central_tile(renderer, name):
    assert mismatch(renderer, CASES[name](), one_tile()) <= TOLERANCE


@pytest.mark.gl
@pytest.mark.parametrize("name", ["pentagram", "figure_eight", "network_with_hole"])
def test_fill_matches_reference_in_kaleidoscope_mode(renderer, name):
    from tiler.group.tiles import tiles
    from tiler.animate.motifs import placement

    where, _ = placement(7, 3, "kaleidoscope")
    # the case shrunk to radius 0.2 about the centre of the (2,7,3) triangle: it reaches over the
    # triangle into its mirror images, whose copies are drawn reflected
    curves = [moved(c * 0.2 / 0.7, where) for c in CASES[name]()]
    t = tiles(7, 3, radius=1.2, symmetry="kaleidoscope")
    assert np.any(t.reflected) and not np.all(t.reflected)
    assert mismatch(renderer, curves, t) <= TOLERANCE


@pytest.mark.gl
@pytest.mark.parametrize("name", ["pentagram", "blend_inbetween"])
def test_fill_matches_reference_near_the_rim(renderer, name):
    from tiler.group.tiles import tiles

    # the case scaled into the {7,3} tile; compared only where |w| >= 0.7 (small, coarse copies)
    curves = [c * 0.45 for c in CASES[name]()]
    t = tiles(7, 3, min_size=1.0 / 160)
    assert mismatch(renderer, curves, t, region=0.7) <= TOLERANCE


# ----------------------------------------------------------------------------- triangles, no GL
def _coverage(points: np.ndarray, indices: np.ndarray, z: np.ndarray) -> np.ndarray:
    """How many triangles contain each point z (strictly inside: points on edges are avoided)."""
    tri = points[indices.reshape(-1, 3)]
    a, b, c = (tri[:, k, 0] + 1j * tri[:, k, 1] for k in range(3))
    count = np.zeros(z.shape, int)
    cross = lambda u, v: (np.conj(u) * v).imag  # noqa: E731
    for lo in range(0, len(a), 256):
        A, B, C = a[lo:lo + 256, None], b[lo:lo + 256, None], c[lo:lo + 256, None]
        d1, d2, d3 = cross(B - A, z - A), cross(C - B, z - B), cross(A - C, z - C)
        count += np.count_nonzero(((d1 > 0) & (d2 > 0) & (d3 > 0)) | ((d1 < 0) & (d2 < 0) & (d3 < 0)), axis=0)
    return count


def _check_exact(curves: list[np.ndarray], samples: int = 3000) -> None:
    points, indices = fill.triangulate(curves)
    z = np.random.default_rng(1).uniform(-0.75, 0.75, (samples, 2)) @ np.array([1, 1j])
    count = _coverage(points, indices, z)
    assert count.max() <= 1, "triangles overlap"
    assert np.array_equal(count == 1, parity(curves, z))


@pytest.mark.parametrize("name", sorted(CASES))
def test_triangles_cover_exactly_the_odd_points(name):
    _check_exact(CASES[name]())


def test_large_motifs_are_exact_on_the_constrained_delaunay_path():
    n = fill.EARCUT_MAX + 5
    # properly crossing (Triangle adds the crossing points), and a hole
    _check_exact([star_polygon(5, 2, 0.6, n)], samples=1500)
    _check_exact([figure_eight(0.6, 0.35, n), circle(0.1, 64, centre=0.3)], samples=1500)


def test_degenerate_crossings_fall_back_to_clipper():
    n = fill.EARCUT_MAX
    # two rings along one common edge, and a curve through another's vertex: Clipper resolves them
    s = np.linspace(0, 1, n // 4, endpoint=False)
    square = lambda x0, y0, d: np.concatenate([x0 + 1j * y0 + d * s, x0 + d + 1j * (y0 + d * s),  # noqa: E731
                                               x0 + d * (1 - s) + 1j * (y0 + d), x0 + 1j * (y0 + d * (1 - s))])
    _check_exact([square(-0.4, -0.2, 0.4), square(0.0, -0.2, 0.4)])
    _check_exact([circle(0.5, n), circle(0.3, n, centre=0.2)])  # touch at z = 0.5
    doubled = circle(0.5, n)
    points, indices = fill.triangulate([doubled, doubled])  # every edge twice: nothing inside
    assert len(indices) == 0


def test_degenerate_input_fills_nothing():
    assert len(fill.triangulate([])[1]) == 0
    assert len(fill.triangulate([np.array([0.1, 0.2])])[1]) == 0
    assert len(fill.triangulate([np.linspace(-0.5, 0.5, 10) + 0j])[1]) == 0  # no area


@pytest.mark.parametrize("bad, message", [
    (np.array([0.1, np.nan, 0.2j]), "non-finite"),
    (np.array([0.1, 1.5, 0.2j]), "unit disc"),
])
def test_bad_input_gives_one_clear_error(bad, message):
    with pytest.raises(ValueError, match=message):
        fill.triangulate([bad])


@pytest.mark.gl
def test_svg_fills_by_the_same_rule_as_the_png(renderer):
    """The SVG's fill paths, read back and filled by the rule the SVG names, give the PNG's fill."""
    import re

    from tiler.render.svg import svg_frame

    curves = CASES["pentagram"]() + CASES["figure_eight"]()
    text = svg_frame(curves, one_tile(), size=(SIZE, SIZE), style=STYLE)
    group = re.search(r'<g id="fills" fill-rule="(\w+)"[^>]*>(.*?)</g>', text, re.S)
    assert group and group.group(1) == "evenodd"
    rings = []
    for d in re.findall(r'd="([^"]+)"', group.group(2)):
        for sub in re.findall(r"M([^MZ]+)Z", d):
            xy = np.array(sub.split(), float).reshape(-1, 2)
            rings.append(xy[:, 0] + 1j * xy[:, 1])  # pixel coordinates, y down
    rows, cols = np.mgrid[0:SIZE, 0:SIZE]
    svg_inside = parity(rings, (cols + 0.5) + 1j * (rows + 0.5))
    img = renderer.frame(curves, one_tile(), style=STYLE)
    filled = img[..., :3].astype(float).mean(axis=-1) < 128
    radius, centre = renderer.geometry(STYLE)
    _, band = reference(curves, one_tile(), radius, centre)
    assert np.count_nonzero(svg_inside & ~band) > 1000
    assert np.mean((svg_inside != filled) & ~band) <= TOLERANCE


@pytest.mark.gl
def test_one_triangulation_per_level_drawn_shared_by_all_copies(renderer, monkeypatch):
    from tiler.render import layers
    from tiler.group.tiles import tiles

    calls = []
    real = layers.triangulate
    monkeypatch.setattr(layers, "triangulate", lambda curves: calls.append(len(curves[0])) or real(curves))
    t = tiles(7, 3, min_size=1.0 / 160)
    motif = [rose(5, 0.3, n=1024)]
    renderer.frame(motif, t, style=STYLE)
    drawn = [n for n in renderer.stats.levels if n]
    assert len(t.a) > 100 and 0 < len(calls) == len(set(calls)) <= len(drawn)  # per level, not per tile
    assert 1024 not in calls  # the finest level is not drawn at this size, so never triangulated
    calls.clear()
    renderer.frame(motif, t, style=STYLE)  # same motif: nothing to redo
    assert calls == []


def test_contact_sweep_finds_crossings_and_touches_only():
    def contact(curves):
        z = np.concatenate(curves)
        ends = np.cumsum([len(c) for c in curves])
        return fill._any_contact(np.column_stack([z.real, z.imag]), ends - [len(c) for c in curves], ends)

    assert not contact([rose(5, 0.6)])
    assert not contact(CASES["network_with_hole"]())
    assert not contact([circle(0.2, centre=-0.4), circle(0.2, centre=0.4)])
    assert contact(CASES["figure_eight"]()) and contact(CASES["pentagram"]())
    assert contact(CASES["overlapping_network"]()) and contact([spiral_star_inbetween()])
    assert contact([circle(0.5), circle(0.3, centre=0.2)])  # touch at a shared vertex
    assert contact([np.array([0.0, 0.5, 0.25 + 0.0j])])  # folds back along itself


# ----------------------------------------------------------------------------- triangle shape
def _triangle_set(points: np.ndarray, indices: np.ndarray) -> set:
    """Triangles as sets of vertex positions (independent of vertex numbering and order), on
    Clipper's grid (a curve that the contact sweep cannot clear is resolved, so rounded, first)."""
    grid = np.rint(points * fill.SCALE).astype(np.int64)
    return {frozenset(map(tuple, grid[t].tolist())) for t in np.asarray(indices).reshape(-1, 3)}


def _min_angle(points: np.ndarray, indices: np.ndarray) -> float:
    p = points[np.asarray(indices).reshape(-1, 3)]
    angles = []
    for k in range(3):
        u, v = p[:, (k + 1) % 3] - p[:, k], p[:, (k + 2) % 3] - p[:, k]
        cos = (u * v).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        angles.append(np.arccos(np.clip(cos, -1.0, 1.0)))
    return float(np.min(angles))


def _users_polygons() -> list[list[np.ndarray]]:
    """Random star-shaped curves (general position: no four vertices on a circle), one with a hole,
    and one moved by a Möbius map next to the rim."""
    rng = np.random.default_rng(7)
    out = []
    for n in (40, 200, 700):
        th = np.sort(rng.uniform(0, 2 * np.pi, n))
        out.append([0.5 * (0.6 + 0.4 * rng.random(n)) * np.exp(1j * th)])
    th = 2 * np.pi * np.arange(300) / 300
    outer = 0.6 * (1 + 0.2 * np.cos(5 * th)) * np.exp(1j * (th + rng.uniform(0, 1e-3, 300)))
    out.append([outer, 0.1 * (1 + 0.1 * rng.random(60)) * np.exp(-2j * np.pi * np.arange(60) / 60)])
    g = core.disc.translation_matrix(4.0)  # a translation by 4: the copy lies within ~0.04 of the rim
    out.append([core.disc.mobius(g, out[1][0])])
    return out


@pytest.mark.parametrize("k", range(5))
def test_ear_clipping_becomes_the_constrained_delaunay_triangulation(k):
    # fat triangles fill faster on llvmpipe; the triangulation must stay one of the same polygon
    import mapbox_earcut

    curves = _users_polygons()[k]
    points, indices = fill.triangulate(curves)
    z = np.concatenate(curves)
    xy = np.column_stack([z.real, z.imag])
    # a second method: Shewchuk's Triangle on the same edges, kept by parity (those of Clipper's
    # rings where the contact sweep could not clear the curves, as triangulate does)
    starts = np.cumsum([0] + [len(c) for c in curves])
    if fill._any_contact(xy, starts[:-1], starts[1:]):
        rings = fill.resolve(curves)
        ref_points, ref_tri = fill._cdt(*fill._segments(np.concatenate(rings), [len(r) for r in rings])[:2], strict=True)
        ref_points = ref_points / fill.SCALE
    else:
        ref_points, ref_tri = fill._cdt(*fill._segments(xy, [len(c) for c in curves])[:2], strict=True)
    assert _triangle_set(points, indices) == _triangle_set(ref_points, ref_tri)
    # never worse than ear clipping alone (Delaunay maximises the smallest angle)
    ends = np.cumsum([len(c) for c in curves]).astype(np.uint32)
    ears = mapbox_earcut.triangulate_float64(xy, ends)
    assert _min_angle(points, indices) >= _min_angle(xy, ears) - 1e-12

"""The GPU renderer on llvmpipe (EGL): geometry, symmetry, colouring, uploads, golden images.

Tiles here come from a small stand-in {p,q} generator built on core.disc (words in the p
edge-crossing maps, deduplicated by centre), so these tests check the renderer alone.
Golden images: tests/golden/*.png, compared with the tolerance in ``_compare``; on failure the
actual image and a diff are written to tests/_failures/. Regenerate with
``pytest tests/test_render.py --regenerate-golden``.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from core import disc, regular
from tiler.render.renderer import Renderer, as_curves
from tiler.render.style import Style

pytestmark = pytest.mark.gl

GOLDEN = Path(__file__).parent / "golden"
FAILURES = Path(__file__).parent / "_failures"


def edge_maps(p: int, q: int) -> np.ndarray:
    """The p maps taking the central tile to its neighbour across edge k (k = 0 … p−1)."""
    base = disc.translation_matrix(2 * regular.inradius(p, q)) @ disc.rotation_matrix(np.pi - np.pi / p)
    return np.array([disc.rotation_matrix((2 * k + 1) * np.pi / p) @ base for k in range(p)])


def standin_tiles(p: int, q: int, min_radius: float, colors: str = "depth") -> SimpleNamespace:
    """All tiles of {p,q} whose circumcircle has Euclidean radius >= ``min_radius``."""
    rc = regular.euclidean_radius(regular.circumradius(p, q))
    gens = edge_maps(p, q)
    mats, depth = [np.eye(2, dtype=complex)[None]], [np.zeros(1, int)]
    seen = {(0, 0)}
    frontier, d = mats[0], 0
    while len(frontier):
        d += 1
        cand = disc.renormalize(np.einsum("nij,kjl->nkil", frontier, gens).reshape(-1, 2, 2))
        a, b = cand[:, 0, 0], cand[:, 0, 1]
        cand = cand[rc / (np.abs(a) ** 2 - np.abs(b) ** 2 * rc * rc) >= min_radius]
        c = cand[:, 0, 1] / cand[:, 1, 1]
        keys = map(tuple, np.round(np.column_stack([c.real, c.imag]) * 1e9).astype(np.int64))
        new = [i for i, k in enumerate(keys) if not (k in seen or seen.add(k))]
        frontier = cand[new]
        mats.append(frontier)
        depth.append(np.full(len(frontier), d))
    m = np.concatenate(mats)
    dep = np.concatenate(depth)
    return SimpleNamespace(
        matrices=m,
        centers=m[:, 0, 1] / m[:, 1, 1],
        depth=dep,
        reflected=np.zeros(len(m), bool),
        colors=dep % 2 if colors == "depth" else np.zeros(len(m), int),
        p=p,
        q=q,
    )


def one_tile(matrix=None, reflected=False, color=0) -> SimpleNamespace:
    m = np.eye(2, dtype=complex) if matrix is None else np.asarray(matrix, dtype=complex)
    return SimpleNamespace(matrices=m[None], reflected=np.array([reflected]), colors=np.array([color]), p=7, q=3)


def rose(k: int, radius: float, n: int = 256, amp: float = 0.3, phase: float = 0.0) -> np.ndarray:
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return radius * (1 + amp * np.cos(k * th + phase)) / (1 + amp) * np.exp(1j * th)


MONO = Style(palette=("#4a7bd0",), background="#000000", disc_color="#ffffff", boundary=False)


def _luma(img: np.ndarray) -> np.ndarray:
    return img[..., :3].astype(np.float64).mean(axis=-1)


def _compare(name: str, img: np.ndarray, regenerate: bool) -> None:
    """Golden comparison: fewer than 0.5 % of pixels off by more than 24/255 in any channel,
    and mean absolute difference below 1/255 (llvmpipe versions differ in rounding only)."""
    import imageio.v3 as iio

    path = GOLDEN / f"{name}.png"
    if regenerate or not path.exists():
        if not regenerate:
            pytest.fail(f"golden image {path} missing; run pytest with --regenerate-golden")
        GOLDEN.mkdir(exist_ok=True)
        iio.imwrite(path, img)
        return
    want = iio.imread(path)
    assert want.shape == img.shape
    diff = np.abs(want.astype(int) - img.astype(int))
    bad = float(np.mean(diff.max(axis=-1) > 24))
    mean = float(diff.mean())
    if bad >= 0.005 or mean >= 1.0:
        FAILURES.mkdir(exist_ok=True)
        iio.imwrite(FAILURES / f"{name}-actual.png", img)
        vis = np.zeros_like(img)
        vis[..., :3] = np.clip(diff[..., :3] * 4, 0, 255)
        vis[..., 3] = 255
        iio.imwrite(FAILURES / f"{name}-diff.png", vis)
        pytest.fail(f"{name}: {bad:.2%} of pixels differ by > 24/255, mean |diff| {mean:.3f}; see {FAILURES}")


@pytest.fixture()
def renderer(ctx):
    r = Renderer((256, 256), ctx=ctx)
    yield r
    r.release()


# ----------------------------------------------------------------------------- geometry
def _ring_stats(img: np.ndarray, background: float = 255.0):
    """Darkness-weighted centre, mean radius and total darkness (coverage) of a drawn curve."""
    dark = np.clip((background - _luma(img)) / background, 0, 1)
    h, w = dark.shape
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    total = dark.sum()
    cx, cy = (dark * xs).sum() / total, (dark * ys).sum() / total
    return cx, cy, dark, xs, ys, total


def test_circle_motif_drawn_radius_and_width_match_analytic(renderer):
    style = Style(fill=False, boundary=False, disc_color="#ffffff", background="#ffffff", line_color="#000000", line_width=3.0)
    r0 = 0.5
    circle = r0 * np.exp(2j * np.pi * np.arange(512) / 512)
    img = renderer.frame([circle], one_tile(), style=style)
    radius_px, (ox, oy) = renderer.geometry(style)
    cx, cy, dark, xs, ys, total = _ring_stats(img)
    assert abs(cx - ox) < 0.05 and abs(cy - oy) < 0.05
    rr = np.hypot(xs - ox, ys - oy)
    mean_r = (dark * rr).sum() / total
    assert abs(mean_r - r0 * radius_px) < 0.1
    # total ink = perimeter × width, with the width scaled by 1 − |z|² (conformal factor vs. the centre)
    expected_width = 3.0 * (1 - r0**2)
    assert total / (2 * np.pi * r0 * radius_px) == pytest.approx(expected_width, rel=0.03)


def test_translated_circle_lands_on_the_mobius_image(renderer):
    style = Style(fill=False, boundary=False, disc_color="#ffffff", background="#ffffff", line_color="#000000", line_width=2.0)
    r0 = 0.3
    circle = r0 * np.exp(2j * np.pi * np.arange(512) / 512)
    g = disc.rotation_matrix(0.7) @ disc.translation_matrix(1.2)
    img = renderer.frame([circle], one_tile(g), style=style)
    # the image of a circle under a Möbius map is a circle: its centre and radius from 3 mapped points
    z1, z2, z3 = disc.mobius(g, r0 * np.exp(1j * np.array([0.1, 2.2, 4.3])))
    w = (z3 - z1) / (z2 - z1)
    centre = (z2 - z1) * (w - abs(w) ** 2) / (2j * w.imag) + z1
    rad = abs(z1 - centre)
    radius_px, (ox, oy) = renderer.geometry(style)
    ex, ey = ox + radius_px * centre.real, oy - radius_px * centre.imag  # image rows go down
    _, _, dark, xs, ys, total = _ring_stats(img)
    rr = np.hypot(xs - ex, ys - ey)
    assert abs((dark * rr).sum() / total - rad * radius_px) < 0.15
    # nearly all ink lies within 2 px of the analytic circle
    assert dark[np.abs(rr - rad * radius_px) < 2.5].sum() / total > 0.99


# ----------------------------------------------------------------------------- symmetry
def test_p_symmetric_motif_renders_p_fold_symmetric(renderer):
    # {4,5}: a 4-fold rose on every tile; a quarter turn about the centre is a pixel permutation
    tiles = standin_tiles(4, 5, 1.0 / 256, colors="one")
    img = renderer.frame([rose(4, 0.3)], tiles, style=MONO)
    diff = np.abs(_luma(img) - _luma(np.rot90(img)))
    assert np.mean(diff > 16) < 0.001 and diff.mean() < 0.2
    # control: a motif without the symmetry fails the same check
    lop = rose(4, 0.3) * (1 + 0.25 * np.cos(np.linspace(0, 2 * np.pi, 256, endpoint=False)))
    img2 = renderer.frame([lop * 0.8], tiles, style=MONO)
    assert np.mean(np.abs(_luma(img2) - _luma(np.rot90(img2))) > 16) > 0.01


def _polar(img: np.ndarray, centre, radii, angles) -> np.ndarray:
    """Bilinear samples of the luma at centre + r e^{-iθ} (image rows go down)."""
    lum = _luma(img)
    r, a = np.meshgrid(radii, angles, indexing="ij")
    x = centre[0] + r * np.cos(a) - 0.5
    y = centre[1] - r * np.sin(a) - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - x0, y - y0
    return (
        lum[y0, x0] * (1 - fx) * (1 - fy)
        + lum[y0, x0 + 1] * fx * (1 - fy)
        + lum[y0 + 1, x0] * (1 - fx) * fy
        + lum[y0 + 1, x0 + 1] * fx * fy
    )


def test_sevenfold_symmetry_by_polar_resampling(renderer):
    tiles = standin_tiles(7, 3, 1.0 / 256, colors="one")
    img = renderer.frame([rose(7, 0.25)], tiles, style=MONO)
    radius_px, centre = renderer.geometry(MONO)
    radii = np.linspace(2, 0.9 * radius_px, 120)
    angles = np.linspace(0, 2 * np.pi, 700, endpoint=False)
    base = _polar(img, centre, radii, angles)
    turned = _polar(img, centre, radii, angles + 2 * np.pi / 7)
    half = _polar(img, centre, radii, angles + np.pi / 7)
    sym = np.abs(base - turned).mean()
    assert sym < 0.1 * np.abs(base - half).mean()


def test_panning_by_a_tiling_symmetry_leaves_the_picture_unchanged(renderer):
    # one-colour style; the view moves the central tile onto a neighbour — a symmetry of {6,4}.
    # Tiles down to 1/40 px so that none that the view enlarges past the 1 px cull is missing.
    tiles = standin_tiles(6, 4, 1.0 / (128 * 40), colors="one")
    # 6-fold (the central tile's stabiliser acts on it trivially) but chiral, to catch mirroring;
    # n = 6·64 so that the power-of-two LOD subsets are themselves 6-fold symmetric
    th = np.linspace(0, 2 * np.pi, 384, endpoint=False)
    motif = [0.25 * (1 + 0.3 * np.cos(6 * th)) / 1.3 * np.exp(1j * (th + 0.15 * np.sin(6 * th)))]
    g = edge_maps(6, 4)[2]
    still = renderer.frame(motif, tiles, style=MONO)
    panned = renderer.frame(motif, tiles, view=g, style=MONO)
    diff = np.abs(_luma(still) - _luma(panned))
    assert np.mean(diff > 24) < 0.001 and diff.mean() < 0.2
    # control: a view that is not a symmetry (a rotation by a non-multiple of 2π/6) changes it
    other = renderer.frame(motif, tiles, view=disc.rotation_matrix(0.3), style=MONO)
    assert np.mean(np.abs(_luma(still) - _luma(other)) > 24) > 0.02


def test_panning_real_tiles_by_a_tiling_symmetry(renderer):
    # the group generator's tiles, selected for each view; the view is a tile's own map (a
    # symmetry of the tiling), so the picture of a 6-fold motif must not change
    from tiler.group.tiles import tiles

    radius_px, _ = renderer.geometry(MONO)
    th = np.linspace(0, 2 * np.pi, 384, endpoint=False)
    motif = [0.25 * (1 + 0.3 * np.cos(6 * th)) / 1.3 * np.exp(1j * (th + 0.15 * np.sin(6 * th)))]
    base = tiles(6, 4, min_size=1.0 / radius_px)
    still = renderer.frame(motif, base, style=MONO)
    for k in (1, 5):
        g = base.matrices[k]
        moved = tiles(6, 4, min_size=1.0 / radius_px, view=g)
        panned = renderer.frame(motif, moved, view=g, style=MONO)
        diff = np.abs(_luma(still) - _luma(panned))
        assert np.mean(diff > 24) < 0.001 and diff.mean() < 0.2, k
    # the tiles carry their view: without an explicit view the renderer applies tiles.view
    assert np.array_equal(renderer.frame(motif, moved, style=MONO), panned)


def test_reflected_copy_is_the_mirror_image(renderer):
    motif = rose(3, 0.4, phase=0.4) + 0.05
    g = disc.translation_matrix(0.4)
    a = renderer.frame([motif], one_tile(g, reflected=True), style=MONO)
    b = renderer.frame([np.conj(motif)], one_tile(g), style=MONO)
    assert np.abs(_luma(a) - _luma(b)).max() < 2.0
    c = renderer.frame([motif], one_tile(g), style=MONO)
    assert np.mean(np.abs(_luma(a) - _luma(c)) > 24) > 0.01


# ----------------------------------------------------------------------------- colouring and layers
def test_fill_colour_comes_from_the_palette_by_tile_colour(renderer):
    palette = ("#ff0000", "#00ff00", "#0000ff")
    style = Style(palette=palette, outlines=False)
    for color, rgb in ((0, (255, 0, 0)), (2, (0, 0, 255)), (4, (0, 255, 0))):  # 4 wraps to 1
        img = renderer.frame([rose(5, 0.4)], one_tile(color=color), style=style)
        assert tuple(img[128, 128, :3]) == rgb
    bg = renderer.frame([rose(5, 0.4)], one_tile(), style=style.with_(fill=False, outlines=True))
    assert tuple(bg[128, 128, :3]) == tuple(round(255 * c) for c in style.disc_color[:3])
    assert tuple(bg[1, 1, :3]) == tuple(round(255 * c) for c in style.background[:3])


def test_network_fill_is_even_odd(renderer):
    # an annulus as two curves: the hole shows the disc colour, the ring the fill colour
    t = 2 * np.pi * np.arange(256) / 256
    ring = [0.6 * np.exp(1j * t), 0.3 * np.exp(1j * t)]
    style = Style(palette=("#ff0000",), outlines=False, disc_color="#ffffff")
    img = renderer.frame(ring, one_tile(), style=style)
    radius_px, (ox, oy) = renderer.geometry(style)
    assert tuple(img[int(oy), int(ox), :3]) == (255, 255, 255)
    assert tuple(img[int(oy), int(ox + 0.45 * radius_px), :3]) == (255, 0, 0)
    assert tuple(img[int(oy), int(ox + 0.8 * radius_px), :3]) == (255, 255, 255)


def test_boundary_circle_and_edges_are_drawn(renderer):
    style = Style(fill=False, outlines=False, edges=True, boundary=True, disc_color="#ffffff",
                  edge_color="#000000", boundary_color="#ff0000", boundary_width=2.0, edge_width=2.0)
    tiles = standin_tiles(7, 3, 1.0 / 64)
    img = renderer.frame([rose(7, 0.2)], tiles, style=style)
    radius_px, (ox, oy) = renderer.geometry(style)
    # the boundary circle: red at radius R on the horizontal through the centre
    assert img[int(oy), int(ox + radius_px), 0] > 200 and img[int(oy), int(ox + radius_px), 1] < 80
    # the central tile's edge midpoint (a geodesic arc) is dark
    m = regular.edge_midpoint(7, 3, 0)
    x, y = ox + radius_px * m.real, oy - radius_px * m.imag
    patch = _luma(img)[int(y) - 1 : int(y) + 2, int(x) - 1 : int(x) + 2]
    assert patch.min() < 100
    # and the tile centre is not
    assert _luma(img)[int(oy), int(ox)] > 250


# ----------------------------------------------------------------------------- LOD, culling, uploads
def test_level_of_detail_keeps_segments_proportional_to_pixels(ctx):
    tiles = standin_tiles(7, 3, 1.0 / 2048)
    motif = [rose(7, 0.25, n=512)]
    style = Style(fill=False)
    counts = {}
    for size in (128, 512):
        r = Renderer((size, size), ctx=ctx)
        r.frame(motif, tiles, style=style)
        counts[size] = r.stats
        r.release()
    small, large = counts[128], counts[512]
    assert small.drawn < large.drawn <= len(tiles.matrices)
    # far fewer segments than tiles × n, and growing with the image
    assert large.segments < 0.05 * large.drawn * 512
    assert small.segments < large.segments
    # culling: at 128² the tiles below one pixel are skipped
    assert small.drawn < 0.5 * len(tiles.matrices)


def test_uploads_only_what_changed(renderer):
    tiles = standin_tiles(7, 3, 1.0 / 128)
    motif = [rose(7, 0.25)]
    renderer.frame(motif, tiles)
    s0 = renderer.stats
    renderer.frame(motif, tiles)
    s1 = renderer.stats
    assert (s1.motif_uploads, s1.instance_uploads) == (s0.motif_uploads, s0.instance_uploads)
    renderer.frame([rose(7, 0.2)], tiles)  # a new t: new motif, same tiles
    s2 = renderer.stats
    assert s2.motif_uploads == s1.motif_uploads + 1
    renderer.frame([rose(7, 0.2)], tiles, view=disc.rotation_matrix(0.1))  # new view: instances only
    s3 = renderer.stats
    assert s3.motif_uploads == s2.motif_uploads and s3.instance_uploads > s2.instance_uploads


def test_flushes_between_draws_leave_the_picture_unchanged(renderer, monkeypatch):
    """The draws are flushed one by one (tiler.render.context.flush, for llvmpipe's threads): the
    same frames with every flush a no-op must be the same pixels, ripples and MSAA included."""
    from tiler.render import context, layers, loop_layer
    from tiler.render.loop_layer import MotifLoop

    assert context.flush() is True  # glFlush was found here (Mesa), so the flushes are real
    tiles = standin_tiles(7, 3, 1.0 / 128)
    ring = 0.05 * np.exp(2j * np.pi * np.arange(64) / 64)
    motifs = [[rose(7, 0.25)], [rose(5, 0.3), ring]]
    loop = MotifLoop([[rose(7, 0.1 + 0.02 * k)] for k in range(4)])
    lag = np.arange(len(tiles.matrices)) % 4
    frames = [lambda m=m, st=st: renderer.frame(m, tiles, style=st)
              for m in motifs for st in (Style(), Style(msaa=4), Style(fill=False, edges=False))]
    frames.append(lambda: renderer.frame(loop.at(1, lag), tiles))
    flushed = [f() for f in frames]
    for module in (context, layers, loop_layer):
        monkeypatch.setattr(module, "flush", lambda: False)
    for f, want in zip(frames, flushed):
        assert np.array_equal(f(), want)


def test_each_frame_is_its_own_array(renderer):
    """The read-back lands in one buffer kept across frames; each frame returns a copy of it."""
    tiles = standin_tiles(7, 3, 1.0 / 128)
    first = renderer.frame([rose(7, 0.25)], tiles)
    kept = first.copy()
    second = renderer.frame([rose(5, 0.3)], tiles)
    assert not np.shares_memory(first, second) and np.array_equal(first, kept)
    assert first.flags.c_contiguous and first.flags.writeable and not np.array_equal(first, second)
    renderer.resize((128, 96))
    assert renderer.frame([rose(5, 0.3)], tiles).shape == (96, 128, 4)


def test_a_picture_nothing_holds_is_reused_and_a_held_one_never_written(renderer):
    """Frames come in arrays reused once their holders let go (no fresh 4 MB mapping per frame):
    a dropped picture's memory serves a later frame, while one still named, or kept alive only
    through a view, is never written again."""
    tiles = standin_tiles(7, 3, 1.0 / 128)
    motifs = [[rose(7, 0.25)], [rose(5, 0.3)], [rose(6, 0.2)]]
    import weakref

    first = weakref.ref(renderer.frame(motifs[0], tiles))  # dropped at once
    held = renderer.frame(motifs[1], tiles)  # (the loop keeps this one while it asks for the next)
    again = renderer.frame(motifs[2], tiles)
    assert held is first() and not np.shares_memory(again, held)
    band = renderer.frame(motifs[0], tiles)[40:60]  # only a view of this picture is kept
    want_held, want_band = held.copy(), band.copy()
    later = [renderer.frame(m, tiles) for m in motifs * 2]
    assert np.array_equal(held, want_held) and np.array_equal(band, want_band)
    assert not any(np.shares_memory(x, y) for x in later for y in (held, band))


# ----------------------------------------------------------------------------- MSAA, targets, errors
def test_msaa_is_clamped_and_close_to_shader_antialiasing(renderer, ctx):
    assert renderer.samples(Style(msaa=64)) == min(64, ctx.max_samples)
    assert renderer.samples(Style(msaa=0)) == 0
    tiles = standin_tiles(7, 3, 1.0 / 128)
    plain = renderer.frame([rose(7, 0.25)], tiles, style=Style())
    msaa = renderer.frame([rose(7, 0.25)], tiles, style=Style(msaa=4))
    diff = np.abs(_luma(plain) - _luma(msaa))
    # where outlines are visible (they cover the fills' aliased edges) the two agree closely;
    # nearer the boundary, where outlines fade out, MSAA smooths the small tiles' fill edges
    radius_px, (ox, oy) = renderer.geometry()
    ys, xs = np.mgrid[0:256, 0:256] + 0.5
    inner = np.hypot(xs - ox, ys - oy) < 0.7 * radius_px
    assert diff[inner].mean() < 1.0 and np.mean(diff[inner] > 48) < 0.005
    assert diff.mean() < 3.0


def test_draw_into_a_given_framebuffer_matches_frame(ctx):
    tiles = standin_tiles(7, 3, 1.0 / 128)
    th = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    motif = [0.25 * (1 + 0.3 * np.cos(3 * th)) / 1.3 * np.exp(1j * (th + 0.3 * np.sin(3 * th)))]  # chiral
    fbo = ctx.simple_framebuffer((200, 120), components=4)
    r = Renderer((200, 120), ctx=ctx, framebuffer=fbo)
    img = r.frame(motif, tiles)
    r.draw(motif, tiles)  # window orientation: first row is the bottom
    screen = np.frombuffer(fbo.read(components=4), np.uint8).reshape(120, 200, 4)[::-1]
    # frame() draws in the window's orientation and turns the rows over on read-back, so the two
    # are the same bytes; the wrong orientation would differ almost everywhere
    np.testing.assert_array_equal(screen, img)
    upside_down = np.abs(screen[::-1].astype(int) - img.astype(int)).max(axis=-1)
    assert np.mean(upside_down > 24) > 0.1
    r.resize((100, 60))
    assert r.frame(motif, tiles).shape == (60, 100, 4)
    r.release()
    fbo.release()


def test_bad_motifs_and_views_are_refused(renderer):
    tiles = one_tile()
    with pytest.raises(ValueError, match="at least 3"):
        renderer.frame([np.array([0, 0.1])], tiles)
    with pytest.raises(ValueError, match="unit disc"):
        renderer.frame([np.array([0, 0.5, 1.2j])], tiles)
    with pytest.raises(ValueError, match="view"):
        renderer.frame([rose(3, 0.3)], tiles, view=np.eye(3))
    with pytest.raises(ValueError, match="edges"):
        renderer.frame([rose(3, 0.3)], SimpleNamespace(matrices=tiles.matrices), style=Style(edges=True))
    with pytest.raises(ValueError, match="colour"):
        Style(line_color="#12345")


def test_no_driver_gives_one_clear_error(monkeypatch):
    import moderngl

    from tiler.render import context

    def broken(**kwargs):
        raise Exception("eglGetDisplay failed")

    monkeypatch.setattr(moderngl, "create_context", broken)
    with pytest.raises(RuntimeError, match="apt-get install libegl1 libgl1-mesa-dri"):
        context.create_context()


def test_curve_helpers():
    c = as_curves(np.column_stack([[0, 0.1, 0], [0, 0, 0.1]]))  # (n, 2) real pairs
    assert np.allclose(c[0], [0, 0.1, 0.1j])


# ----------------------------------------------------------------------------- golden images
def test_golden_7_3_default_style(renderer, regenerate_golden):
    tiles = standin_tiles(7, 3, 1.0 / 256)
    img = renderer.frame([rose(7, 0.25, n=512)], tiles, style=Style(edges=True))
    _compare("tiling_7_3", img, regenerate_golden)


def test_golden_6_4_network_outlines(renderer, regenerate_golden):
    tiles = standin_tiles(6, 4, 1.0 / 256)
    t = 2 * np.pi * np.arange(128) / 128
    network = [0.3 * np.exp(1j * t), 0.12 * np.exp(1j * t) + 0.1, 0.08 * np.exp(1j * t) - 0.12j]
    img = renderer.frame(network, tiles, style=Style(palette=("#56b4e9", "#e69f00"), line_width=1.5))
    _compare("network_6_4", img, regenerate_golden)


def test_short_palette_warns_once(ctx):
    tiles = standin_tiles(7, 3, 1.0 / 64)
    tiles.n_colors = 8
    r = Renderer((64, 64), ctx=ctx)
    with pytest.warns(UserWarning, match="8 colours but the palette has 3"):
        r.frame([rose(7, 0.25)], tiles, style=Style(palette=("#ff0000", "#00ff00", "#0000ff")))
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r.frame([rose(7, 0.25)], tiles, style=Style(palette=("#ff0000", "#00ff00", "#0000ff")))  # once
        r2 = Renderer((64, 64), ctx=ctx)
        r2.frame([rose(7, 0.25)], tiles, style=MONO)  # one colour on purpose: no warning
        r2.release()
    r.release()


def test_far_view_keeps_precision(renderer):
    # the same picture drawn as tiles g with no view, and as tiles V⁻¹g seen through a view V
    # that translates 14 units away (|a| ≈ 550): float32 alone would lose pixels to cancellation
    tiles = standin_tiles(7, 3, 1.0 / 256, colors="one")
    V = disc.rotation_matrix(0.3) @ disc.translation_matrix(14.0)
    far = SimpleNamespace(**vars(tiles))
    far.matrices = disc.compose(disc.inverse(V)[None], tiles.matrices)
    motif = [rose(7, 0.25)]
    near_img = renderer.frame(motif, tiles, style=MONO)
    far_img = renderer.frame(motif, far, view=V, style=MONO)
    diff = np.abs(_luma(near_img) - _luma(far_img))
    assert np.mean(diff > 24) < 0.001 and diff.mean() < 0.2


def test_joins_have_no_gaps_and_no_double_blending(renderer):
    # a square of 4 vertices: 90° joins. Outline 6 px there, half opaque: a gap would show the
    # disc, an overlap would blend twice and come out darker than the straight runs
    style = Style(fill=False, boundary=False, disc_color="#ffffff", background="#ffffff",
                  line_color=(0.0, 0.0, 0.0, 0.5), line_width=8.0)
    square = 0.5 * np.exp(1j * (np.pi / 4 + np.pi / 2 * np.arange(4)))
    img = renderer.frame([square], one_tile(), style=style)
    radius_px, (ox, oy) = renderer.geometry(style)
    lum = _luma(img)
    half = 0.5 / np.sqrt(2) * radius_px  # corners at (±half, ±half) from the centre
    # along the right edge, away from the corners: the line core is 50 % grey
    core = lum[int(oy) - 10 : int(oy) + 10, int(ox + half)]
    assert np.all(np.abs(core - 127.5) < 4)
    # at each corner (2×2 pixels at the vertex, well inside the line): grey, neither the
    # background showing through a gap (255) nor a second blend (0.75 coverage: ~64)
    for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        x, y = ox + sx * half, oy + sy * half
        ix, iy = int(x), int(y)  # the pixel holding the vertex, and its neighbours inward
        patch = lum[np.ix_([iy, iy - sy], [ix, ix - sx])]
        assert patch.min() > 121 and patch.max() < 134, (sx, sy, patch)


def test_rims_drawn_in_the_outline_pass_composite_as_rim_then_outline(ctx):
    # outlines thinner than the 1.2 px that hides the fill's aliased edge get the fill's rim in
    # their own pass (the RIM line program, premultiplied). With fills at the outline's level in
    # both (line width < 1 px: no coarser fills) the picture must be the rim blended first and
    # the outline over it, to the rounding of the intermediate 8-bit result; a translucent
    # outline colour checks the compositing. Only where strips overlap (a tight bend's fold)
    # does a later segment's rim now cover an earlier one's outline: 0.2 % of pixels here (on
    # bat -> butterfly over {7,3} at 1024², 41 pixels off by more than 24/255)
    style = Style(line_width=0.9, line_color=(0.1, 0.2, 0.7, 0.6))
    tiles = standin_tiles(7, 3, 1.0 / 512)
    motif = [rose(7, 0.25, n=512)]
    with Renderer((512, 512), ctx=ctx) as on, Renderer((512, 512), ctx=ctx) as off:
        off._motif.rim_line_prog = None  # rims with the other rims, outlines over them
        one, two = on.frame(motif, tiles, style=style), off.frame(motif, tiles, style=style)
        assert sum(on._motif.rimmed_counts) > 20 and sum(off._motif.rimmed_counts) == 0
        assert on.stats.segments < 0.7 * off.stats.segments  # each such outline's rim is not drawn apart
    diff = np.abs(one.astype(int) - two.astype(int)).max(axis=-1)
    assert (diff > 2).mean() < 0.004 and (diff > 0).mean() < 0.15


# ----------------------------------------------------------------------------- each tiling edge once
def _distinct_edge_midpoints(p: int, q: int, matrices: np.ndarray) -> np.ndarray:
    """Midpoints of the distinct edges of the tiles ``matrices`` (one per tile), by brute force:
    all p midpoints of every tile, an edge shared by two tiles counted once (hyperbolic distance)."""
    mids = np.array([regular.edge_midpoint(p, q, k) for k in range(p)])
    a, b = matrices[:, 0, 0][:, None], matrices[:, 0, 1][:, None]
    m = ((a * mids + b) / (np.conj(b) * mids + np.conj(a))).ravel()
    d = disc.dist(m[:, None], m[None, :])
    dup = np.tril(d < 0.01, k=-1).any(axis=1)  # the same edge as an earlier one (distinct: >= 0.49 apart)
    return m[~dup]


@pytest.mark.parametrize("case", ["standin-7-3", "tiles-6-4-rotation", "tiles-4-5-view"])
def test_each_tiling_edge_is_drawn_exactly_once(ctx, case):
    import tiler

    if case == "standin-7-3":
        tiles = standin_tiles(7, 3, 1.0 / 16)
        mats = tiles.matrices
    elif case == "tiles-6-4-rotation":
        tiles = tiler.tiles(6, 4, radius=3.0, symmetry="rotation")
        mats = tiles.matrices[tiles.copy == 0]
    else:
        view = disc.translation_matrix(0.7) @ disc.rotation_matrix(0.4)
        tiles = tiler.tiles(4, 5, radius=2.5, view=view)
        mats = tiles.matrices
    p, n = tiles.p, len(mats)
    distinct = _distinct_edge_midpoints(p, tiles.q, mats)
    # every edge of the selection once: interior ones are shared by two tiles, the others are its boundary
    boundary = 2 * len(distinct) - p * n
    assert 0 < boundary < p * n
    style = Style(fill=False, outlines=False, edges=True, boundary=False, edge_width=8.0, min_tile_px=0.05)
    r = Renderer((512, 512), ctx=ctx)
    r.frame([rose(3, 0.2)], tiles, style=style)
    assert r.stats.edges == len(distinct) == (p * n + boundary) // 2
    assert r.stats.segments < p * n * 32  # (what the whole tile boundaries would cost at the finest level)
    # the same edges for another view of the same tiles (ownership is kept, instances re-planned)
    r.frame([rose(3, 0.2)], tiles, view=disc.rotation_matrix(1.0), style=style)
    assert r.stats.edges == len(distinct)
    r.release()


def test_shared_edge_is_as_light_as_an_edge_drawn_alone(ctx):
    """An interior edge (shared by two tiles) gets the ink of the same edge drawn by a lone tile:
    drawn twice, its anti-aliased rim would be blended twice and come out darker."""
    style = Style(fill=False, outlines=False, edges=True, boundary=False, disc_color="#ffffff",
                  background="#ffffff", edge_color="#000000", edge_width=1.5)
    r = Renderer((256, 256), ctx=ctx)
    full = _luma(r.frame([rose(3, 0.2)], standin_tiles(7, 3, 1.0 / 64), style=style))
    alone = _luma(r.frame([rose(3, 0.2)], one_tile(), style=style))
    radius_px, (ox, oy) = r.geometry(style)
    r.release()
    verts = np.array([regular.vertex(7, 3, k) for k in range(7)])
    arcs = disc.geodesic(verts[:, None], np.roll(verts, -1)[:, None], np.linspace(0, 1, 400)[None, :]).ravel()
    from scipy.spatial import cKDTree

    h, w = full.shape
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    pix = np.column_stack([xs.ravel(), ys.ravel()])
    to_px = lambda z: np.column_stack([ox + radius_px * z.real, oy - radius_px * z.imag])  # noqa: E731
    near_edge = (cKDTree(to_px(arcs)).query(pix)[0] < 2.5).reshape(h, w)
    # away from the vertices, where the neighbours' other edges meet the central tile's
    off_vertex = (cKDTree(to_px(verts)).query(pix)[0] > 7.0).reshape(h, w)
    mask = near_edge & off_vertex
    ink_full, ink_alone = (255 - full)[mask].sum(), (255 - alone)[mask].sum()
    assert ink_alone > 0.5 * 255 * 1.5 * mask.sum() / 5  # the lone tile's edges are there
    assert ink_full == pytest.approx(ink_alone, rel=0.03)
    assert np.abs(full - alone)[mask].max() < 16


def test_svg_edges_are_one_open_path_per_edge():
    import re

    import tiler
    from tiler.render.svg import svg_frame

    tiles = tiler.tiles(7, 3, radius=2.0)
    distinct = _distinct_edge_midpoints(7, 3, tiles.matrices)
    style = Style(fill=False, outlines=False, edges=True, boundary=False, edge_width=8.0, min_tile_px=0.05)
    svg = svg_frame([rose(3, 0.2)], tiles, size=(512, 512), style=style)
    group = re.search(r'<g id="edges"[^>]*>(.*?)</g>', svg, re.S).group(1)
    paths = re.findall(r'<path d="([^"]*)"', group)
    assert len(paths) == len(distinct) < 7 * len(tiles)
    assert not any(d.rstrip().endswith("Z") for d in paths)  # arcs, not closed tile boundaries


def test_edge_owners_agree_near_and_far_from_the_origin():
    """The hash-grid neighbour lookup and the kd-tree one find the same neighbours, and far out
    (where only the kd-tree is used) each edge still has exactly one owner."""
    import tiler
    from tiler.group.adjacency import edge_frame as _frame, neighbours, owned_edges

    for depth in (0.0, 16.0):
        view = disc.translation_matrix(depth) @ disc.rotation_matrix(0.2)
        tiles = tiler.tiles(7, 3, radius=2.0, view=view)
        # the tiles' own coordinates, without the (well-conditioned) view they were selected for
        bare = SimpleNamespace(matrices=tiles.matrices, p=7, q=3)
        a, b = tiles.a, tiles.b
        owned = owned_edges(bare, a, b)
        assert len(owned) == len(_distinct_edge_midpoints(7, 3, tiles.matrices))
        assert len(owned_edges(tiles, a, b)) == len(owned)
        c = b / np.conj(a)
        nk = _frame(7, 3)[2] * np.exp(2j * np.pi * np.arange(7) / 7)
        pred = ((a[:, None] * nk + b[:, None]) / (np.conj(b)[:, None] * nk + np.conj(a)[:, None])).ravel()
        tree = neighbours(c, pred, 7, 3, method="tree")
        # each interior edge (7 N − distinct of them) is found from both of its tiles, symmetrically
        assert np.count_nonzero(tree >= 0) == 2 * (7 * len(tiles) - len(owned))
        i = np.repeat(np.arange(len(tiles)), 7)
        found = tree >= 0
        assert all(i[e] in tree[7 * j : 7 * j + 7] for e, j in zip(np.flatnonzero(found), tree[found]))
        if depth == 0.0:
            assert np.array_equal(neighbours(c, pred, 7, 3, method="grid"), tree)


def test_a_renderer_draws_the_same_after_another_was_created():
    # each renderer's standalone context is made current for its own frames: creating a second
    # renderer (or a notebook widget) must not redirect the first one's drawing
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.renderer import Renderer

    motif = [0.3 * np.exp(2j * np.pi * np.arange(64) / 64) * (1 + 0.2 * np.cos(5 * 2 * np.pi * np.arange(64) / 64))]
    tiles = make_tiles(7, 3, min_size=1 / 64)
    with Renderer((128, 128)) as first:
        before = first.frame(motif, tiles)
        with Renderer((96, 96)) as second:
            second.frame([0.5 * c for c in motif], tiles)
            assert np.array_equal(first.frame(motif, tiles), before)
        assert np.array_equal(first.frame(motif, tiles), before)

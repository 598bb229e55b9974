"""Copies under lod.SPRITE_PX (16 px) drawn as sprites: anti-aliased without MSAA and without fattening.

The reference is independent of the renderer: every pixel near a copy is cut into 8×8
subpixels, each mapped back into the motif's coordinates by the inverse of the copy's map (of
its conjugate for a mirrored copy) and tested by even–odd ray parity against the full-resolution
curves (:func:`test_fill.parity`); a pixel's reference grey level is the share of its subpixels
inside. The renderer's grey levels (black motif on white) must match it on the edge pixels to a
mean of 0.11 (measured 0.06–0.09; jagged fills, as before sprites, are off by 0.23) and in total
to 4 % (measured within 2 %: no fattening or thinning; a 1 px rim would add ~40 % to a 2 px copy).
Copies of 2.5–16 px were triangles with a 1 px rim until sprites took them (8 px, then 16 px):
against the same reference those are off by 0.29–0.40 on the edge pixels and by 9–97 % in total
(the level of detail drops the motif's features at that size, and the rim fattens thin parts).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from test_fill import CASES, moved, parity

from core import disc
from tiler.render import lod
from tiler.render.renderer import Renderer
from tiler.render.style import Style
from tiler.render.tiled import render_large

pytestmark = pytest.mark.gl

SIZE = 192
STYLE = Style(palette=("#000000",), disc_color="#ffffff", background="#ffffff", outlines=False,
              boundary=False, edges=False)
SUB = 8


def scatter(curves: list[np.ndarray], n: int, disc_px: float, seed: int,
            radii_px: tuple[float, float] = (1.0, lod.SPRITE_PX - 0.05)) -> SimpleNamespace:
    """Up to ``n`` copies of radius ``radii_px`` (default 1 px to just under :data:`lod.SPRITE_PX`)
    at random Möbius placements (half of them mirrored), at least 4 px apart."""
    rng = np.random.default_rng(seed)
    rho = max(float(np.max(np.abs(c))) for c in curves)
    ds = np.linspace(0.3, 9.0, 400)
    maps = [disc.translation_matrix(d) for d in ds]
    sizes = np.array([lod.image_circles(m[:1, 0], m[:1, 1], rho)[1][0] for m in maps]) * disc_px
    chosen, centres, radii = [], [], []
    for _ in range(50 * n):
        if len(chosen) == n:
            break
        d = np.interp(rng.uniform(*radii_px), sizes[::-1], ds[::-1])
        m = disc.rotation_matrix(rng.uniform(0, 2 * np.pi)) @ disc.translation_matrix(d) @ disc.rotation_matrix(
            rng.uniform(0, 2 * np.pi))
        c, r = lod.image_circles(m[:1, 0], m[:1, 1], rho)
        if all(abs(c[0] - c2) * disc_px > (r[0] + r2) * disc_px + 4 for c2, r2 in zip(centres, radii)):
            chosen.append(m)
            centres.append(c[0])
            radii.append(r[0])
    m = np.array(chosen)
    return SimpleNamespace(a=m[:, 0, 0], b=m[:, 0, 1], reflected=rng.random(len(m)) < 0.5,
                           colors=np.zeros(len(m), int))


def supersampled(curves, tiles, disc_px: float, centre: tuple[float, float], rho: float):
    """(coverage, near): the share of each pixel's 8×8 subpixels inside some copy, and the
    pixels within a pixel and a half of a copy's bounding circle (where it is computed)."""
    a, b, refl = np.asarray(tiles.a), np.asarray(tiles.b), np.asarray(tiles.reflected)
    c, r = lod.image_circles(a, b, rho)
    cx, cy = centre[0] + disc_px * c.real, centre[1] - disc_px * c.imag
    rows, cols = np.mgrid[0:SIZE, 0:SIZE]
    cover = np.zeros((SIZE, SIZE))
    near = np.zeros((SIZE, SIZE), bool)
    off = (np.arange(SUB) + 0.5) / SUB
    for i in range(len(a)):
        mine = np.hypot(cols + 0.5 - cx[i], rows + 0.5 - cy[i]) < disc_px * r[i] + 1.5
        ys, xs = np.nonzero(mine)
        sx = (xs[:, None] + off[None, :])[:, None, :] + 0 * off[None, :, None]
        sy = (ys[:, None] + off[None, :])[:, :, None] + 0 * off[None, None, :]
        w = ((sx - centre[0]) + 1j * (centre[1] - sy)) / disc_px
        z = (np.conj(a[i]) * w - b[i]) / (-np.conj(b[i]) * w + a[i])
        inside = parity(curves, np.conj(z) if refl[i] else z)
        cover[ys, xs] = np.maximum(cover[ys, xs], inside.reshape(len(xs), -1).mean(axis=1))
        near |= mine
    return cover, near


@pytest.fixture(scope="module")
def renderer():
    with Renderer((SIZE, SIZE)) as r:
        yield r


def _errors(renderer, curves, tiles) -> tuple[float, float]:
    """(mean |error| on the edge pixels, total coverage / the reference's) of one frame."""
    disc_px, centre = renderer.geometry(STYLE)
    img = renderer.frame(curves, tiles, style=STYLE)
    got = 1.0 - img[..., :3].astype(float).mean(axis=-1) / 255.0
    want, near = supersampled(curves, tiles, disc_px, centre, renderer._motif.rho)
    assert np.all(got[~near] < 1 / 255)  # nothing drawn away from the copies
    edge = near & (((want > 0) & (want < 1)) | ((got > 0.02) & (got < 0.98)))
    return float(np.abs(got - want)[edge].mean()), float(got[near].sum() / want[near].sum())


@pytest.mark.parametrize("name", ["plain_rose", "pentagram", "network_with_hole", "figure_eight"])
def test_small_copies_match_supersampled_coverage(renderer, name):
    curves = CASES[name]()
    disc_px, _ = renderer.geometry(STYLE)
    tiles = scatter(curves, 30, disc_px, seed=len(name))
    error, total = _errors(renderer, curves, tiles)
    assert len(tiles.a) >= 24 and renderer.stats.sprites == len(tiles.a)
    assert error <= 0.11, error
    assert total == pytest.approx(1.0, abs=0.04)


@pytest.mark.parametrize("band", [(lod.RIM_PX, 8.0), (8.0, lod.SPRITE_PX - 0.05)], ids=["2.5-8px", "8-16px"])
@pytest.mark.parametrize("name", ["pentagram", "network_with_hole"])
def test_sprites_beat_triangles_and_rim_below_sprite_px(monkeypatch, name, band):
    """Why SPRITE_PX is 16 px and not RIM_PX: from 2.5 to 16 px a sprite is the truer picture
    (measured from 8 to 16 px: edge pixels 0.07-0.09 off against 0.29-0.36 with triangles and
    rims, total coverage within 1 % against 9-59 % over)."""
    curves = CASES[name]()
    with Renderer((SIZE, SIZE)) as renderer:
        disc_px, _ = renderer.geometry(STYLE)
        tiles = scatter(curves, 12, disc_px, seed=7, radii_px=band)
        sprite_error, sprite_total = _errors(renderer, curves, tiles)
        assert renderer.stats.sprites == len(tiles.a) >= 10
    monkeypatch.setattr(lod, "SPRITE_PX", lod.RIM_PX)
    with Renderer((SIZE, SIZE)) as renderer:
        rim_error, rim_total = _errors(renderer, curves, tiles)
        assert renderer.stats.sprites == 0 and sum(renderer._motif.rim_counts) == len(tiles.a)
    assert sprite_error <= 0.11 and abs(sprite_total - 1.0) <= 0.04
    assert sprite_error < 0.5 * rim_error, (sprite_error, rim_error)
    assert abs(sprite_total - 1.0) < abs(rim_total - 1.0)


def test_sprites_only_where_no_rim_or_outline_serves(renderer):
    curves = CASES["plain_rose"]()
    disc_px, _ = renderer.geometry(STYLE)
    tiles = scatter(curves, 12, disc_px, seed=3)
    n = len(tiles.a)
    renderer.frame(curves, tiles, style=STYLE)
    assert renderer.stats.sprites == n and renderer.stats.triangles == 0 and sum(renderer._motif.rim_counts) == 0
    # an outline at least 1.2 px wide covers the fill's edge: triangles under it, no sprites
    renderer.frame(curves, tiles, style=STYLE.with_(outlines=True, line_width=400.0))
    assert renderer.stats.sprites == 0 and renderer.stats.triangles > 0
    # a projection model other than the disc: triangles (its map has no inverse in the shader)
    renderer.frame(curves, tiles, style=STYLE, model="klein")
    assert renderer.stats.sprites == 0 and renderer.stats.drawn > 0


@pytest.mark.parametrize("ripple", [False, True])
def test_sprites_meet_across_window_seams(ripple):
    """A still drawn in windows is the whole image, also where small copies straddle a seam
    (points are clipped by their centre: the renderer widens the viewport for them); in a
    ripple too, whose sprites each show their own frame of the loop."""
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.loop_layer import MotifLoop

    curves = [moved(c * 0.45, 0.05) for c in CASES["plain_rose"]()]
    t = make_tiles(7, 3, min_size=1.0 / 200)
    motif = curves
    if ripple:
        loop = MotifLoop([[c * (0.6 + 0.4 * k / 3) for c in curves] for k in range(4)])
        motif = loop.at(1, np.arange(len(t.a)) % 4)
    whole = render_large(motif, t, (SIZE, SIZE), style=STYLE, window=SIZE)
    parts = render_large(motif, t, (SIZE, SIZE), style=STYLE, window=40)
    diff = np.abs(whole.astype(int) - parts.astype(int)).max(axis=-1)
    assert diff.max() <= 2, np.argwhere(diff > 2)[:5]


def test_off_centre_motif_is_whole_in_its_smaller_sprites(renderer):
    """A motif far from the tile's centre: its sprites are squares over the image of its own
    smallest enclosing circle (lod.enclosing_circle), a fraction of the circle |z| <= ρ about 0,
    and still hold every pixel it covers, mirrored copies included."""
    curves = [moved(c * 0.35, 0.3 - 0.25j) for c in CASES["pentagram"]()]
    centre, radius = lod.enclosing_circle(np.concatenate(curves))
    rho = max(float(np.max(np.abs(c))) for c in curves)
    assert radius < 0.4 * rho
    disc_px, _ = renderer.geometry(STYLE)
    tiles = scatter(curves, 30, disc_px, seed=11)
    error, total = _errors(renderer, curves, tiles)
    assert renderer.stats.sprites == len(tiles.a) >= 24
    assert error <= 0.11, error
    assert total == pytest.approx(1.0, abs=0.04)


def test_each_ripple_frame_sprites_over_its_own_circle(ctx):
    """Frames that carry the motif to different places: with no lag, every sprite of a ripple is
    its frame's plain sprite (the frame's circle is read from the loop's table by frame index)."""
    from tiler.render.loop_layer import MotifLoop

    shape = [c * 0.3 for c in CASES["plain_rose"]()]
    frames = [[moved(c, 0.3 * np.exp(2j * np.pi * f / 5)) for c in shape] for f in range(5)]
    circles = [lod.enclosing_circle(np.concatenate(f)) for f in frames]
    assert min(abs(a[0] - b[0]) for a, b in zip(circles, circles[1:])) > 2 * circles[0][1]
    with Renderer((SIZE, SIZE), ctx=ctx, style=STYLE) as r:
        disc_px, _ = r.geometry(STYLE)
        t = scatter(frames[0], 30, disc_px, seed=5)
        zero = np.zeros(len(t.a), np.int64)
        loop = MotifLoop(frames)
        for step in range(5):
            ripple = r.frame(loop.at(step, zero), t)
            assert r.stats.sprites == len(t.a) >= 24
            plain = r.frame(frames[step], t)
            assert r.stats.sprites == len(t.a)
            d = np.abs(ripple.astype(int) - plain.astype(int)).max(axis=-1)
            # (coverage read from a texture array may differ by a rounding: 1/255 here and there)
            assert d.max() <= 2 and np.mean(d > 0) < 2e-3, (step, d.max(), np.mean(d > 0))


@pytest.mark.parametrize("seed", range(4))
def test_enclosing_circle_is_the_smallest_and_holds_every_point(seed):
    """Against an independent minimisation of the largest distance (Nelder–Mead from the mean),
    on random clouds, thin ones and degenerate ones (one point, duplicates, collinear)."""
    from scipy.optimize import minimize

    rng = np.random.default_rng(seed)
    clouds = [rng.normal(size=n) + 1j * rng.normal(size=n) * s for n, s in ((7, 1.0), (300, 1.0), (200, 0.01))]
    clouds += [np.array([0.3 - 0.2j]), np.array([0.1, 0.1, 0.5j, 0.5j]), np.linspace(-1, 2, 9) * (1 + 1j)]
    for z in clouds:
        centre, radius = lod.enclosing_circle(z)
        assert np.all(np.abs(z - centre) <= radius)
        far = lambda p: np.max(np.abs(z - (p[0] + 1j * p[1])))  # noqa: E731
        best = minimize(far, [z.mean().real, z.mean().imag], method="Nelder-Mead",
                        options={"xatol": 1e-12, "fatol": 1e-13, "maxiter": 20000}).fun
        assert radius <= best * (1 + 1e-9) + 1e-15

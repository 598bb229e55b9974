"""Print-size stills: drawn in windows and stitched without seams, supersampled, transparent,
and refused in one line when memory cannot hold them."""

from __future__ import annotations

import numpy as np
import pytest

import tiler
from tiler.defaults import MAX_SIDE, check_still_memory, still_memory
from tiler.render.style import Style
from tiler.render.tiled import render_large

pytestmark = pytest.mark.gl


@pytest.fixture(scope="module")
def scene_parts():
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    scene = Scene(size=(64, 64), n=128, t=0.4)
    anim = Animation(scene, (1024, 1024), strict=True)
    view = anim.view(0.0)
    return anim.motif(scene.t), anim.tiles(view), view.matrix


def close_enough(a: np.ndarray, b: np.ndarray, share: float = 0.999) -> float:
    """The share of pixels whose channels all differ by at most one grey level."""
    diff = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
    return float((diff <= 1).mean())


def test_windows_stitch_without_seams(scene_parts):
    """One image whole and in 4 windows (2 × 2, the last row and column partial): the same picture."""
    motif, tiles, view = scene_parts
    size = (1000, 900)
    whole = render_large(motif, tiles, size, view=view, style=Style(edges=True), window=1024)
    parts = render_large(motif, tiles, size, view=view, style=Style(edges=True), window=512)
    assert whole.shape == parts.shape == (900, 1000, 4)
    assert close_enough(whole, parts) >= 0.999
    # Along the seams (column 512, row 512) in particular.
    assert close_enough(whole[:, 508:516], parts[:, 508:516]) >= 0.995
    assert close_enough(whole[508:516], parts[508:516]) >= 0.995
    # And it is the renderer's own picture, not something else drawn consistently.
    with tiler.Renderer(size, style=Style(edges=True)) as renderer:
        direct = renderer.frame(motif, tiles, view=view)
    assert close_enough(whole, direct) >= 0.999


def test_print_size_8192_in_four_windows_equals_the_whole():
    """The issue's own case: an 8192² still in 4 windows of 4096² against one 8192² frame (both fit
    llvmpipe's 16384 limit), at the tiling's full detail for that size."""
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    size = 8192
    anim = Animation(Scene(size=(64, 64), n=128, t=0.4), (size, size), strict=True)
    view = anim.view(0.0)
    motif, tiles = anim.motif(0.4), anim.tiles(view)
    style = Style(edges=True)
    whole = render_large(motif, tiles, (size, size), view=view.matrix, style=style, window=size)
    parts = render_large(motif, tiles, (size, size), view=view.matrix, style=style, window=size // 2)
    assert whole.shape == parts.shape == (size, size, 4)
    within, seam = 0, []
    for row in range(0, size, 1024):  # in bands: the int difference of the whole would be 2 GB
        diff = np.abs(whole[row:row + 1024].astype(np.int16) - parts[row:row + 1024].astype(np.int16)).max(axis=2)
        within += int(np.count_nonzero(diff <= 1))
        seam.append(diff[:, size // 2 - 4:size // 2 + 4])
    assert within / size**2 >= 0.999
    assert np.mean(np.concatenate(seam) <= 1) >= 0.995  # along the vertical seam in particular
    assert close_enough(whole[size // 2 - 4:size // 2 + 4], parts[size // 2 - 4:size // 2 + 4]) >= 0.995
    # not a blank picture drawn the same twice: the tiling's ink covers much of the disc
    assert np.ptp(whole[::64, ::64, :3]) > 100


@pytest.mark.parametrize("model", ["klein", "half-plane", "hemisphere"])
def test_windows_stitch_in_other_models(scene_parts, model):
    motif, tiles, view = scene_parts
    size = (600, 420)
    whole = render_large(motif, tiles, size, view=view, style=Style(edges=True), window=1024, model=model)
    parts = render_large(motif, tiles, size, view=view, style=Style(edges=True), window=256, model=model)
    assert close_enough(whole, parts) >= 0.999
    with tiler.Renderer(size, style=Style(edges=True)) as renderer:
        direct = renderer.frame(motif, tiles, view=view, model=model)
        disc = renderer.frame(motif, tiles, view=view)
    assert close_enough(whole, direct) >= 0.999
    assert close_enough(whole, disc) < 0.9  # the model's picture, not the disc's


def test_supersampled_equals_downsampled_double_render(scene_parts):
    motif, tiles, view = scene_parts
    size = (320, 256)
    style = Style()
    ss = render_large(motif, tiles, size, view=view, style=style, supersample=2)
    # Second method: the renderer at 2× with every pixel measure doubled, 2 × 2 means by hand.
    doubled = style.with_(
        line_width=2 * style.line_width, edge_width=2 * style.edge_width, boundary_width=2 * style.boundary_width,
        margin_px=2 * style.margin_px, min_tile_px=2 * style.min_tile_px, lod_px=2 * style.lod_px,
    )
    with tiler.Renderer((640, 512), style=doubled) as renderer:
        big = renderer.frame(motif, tiles, view=view).astype(float)
    expected = np.rint(big.reshape(256, 2, 320, 2, 4).mean(axis=(1, 3))).astype(np.uint8)
    assert close_enough(ss, expected) >= 0.999
    # The same picture as the 1× still, with smoother edges: close on average, not identical.
    with tiler.Renderer(size, style=style) as renderer:
        plain = renderer.frame(motif, tiles, view=view)
    diff = np.abs(ss.astype(int) - plain.astype(int))
    assert diff.mean() < 4 and diff.max() > 10


def test_transparent_png_alpha(tmp_path):
    import imageio.v3 as iio

    path = tmp_path / "t.png"
    tiler.render_still(tiler.Scene(size=(200, 160), n=96), path, transparent=True)
    image = iio.imread(path)
    assert image.shape == (160, 200, 4)
    alpha = image[..., 3]
    yy, xx = np.mgrid[:160, :200]
    r = np.hypot(xx + 0.5 - 100, yy + 0.5 - 80)
    radius = 80 - Style().margin_px
    assert (alpha[r > radius + 2] == 0).all()  # outside the disc (beyond its anti-aliased rim)
    assert (alpha[r < radius - 3] == 255).all()  # the disc itself stays opaque
    opaque = tmp_path / "o.png"
    tiler.render_still(tiler.Scene(size=(200, 160), n=96), opaque)
    assert (iio.imread(opaque)[..., 3] == 255).all()


def test_transparent_disc_leaves_only_the_ink_opaque(tmp_path):
    import imageio.v3 as iio

    scene = tiler.Scene(size=(200, 160), n=96, style={"edges": False})
    opaque, clear = tmp_path / "o.png", tmp_path / "a.png"
    tiler.render_still(scene, opaque)
    tiler.render_still(scene, clear, transparent="all")
    rgb, image = iio.imread(opaque), iio.imread(clear)
    alpha = image[..., 3]
    disc_rgb = np.array(Style().disc_color[:3]) * 255
    # where the opaque still shows the bare disc colour, the transparent one has nothing at all
    bare = np.abs(rgb[..., :3].astype(float) - disc_rgb).max(axis=2) < 1
    assert bare.mean() > 0.05
    # (an anti-aliased edge covering under 1% of a pixel looks bare in the opaque still)
    assert (alpha[bare] <= 2).all() and (alpha[bare] == 0).mean() > 0.99
    # and the ink (filled motifs, away from their anti-aliased edges) is opaque, in its own colour
    yy, xx = np.mgrid[:160, :200]
    inside = np.hypot(xx + 0.5 - 100, yy + 0.5 - 80) < 80 - Style().margin_px - 3
    ink = inside & (np.abs(rgb[..., :3].astype(float) - disc_rgb).max(axis=2) > 60)
    core_ink = ink.copy()  # ink whose 8 neighbours are ink too: away from anti-aliased edges
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            core_ink &= np.roll(np.roll(ink, dy, axis=0), dx, axis=1)
    solid = core_ink & (alpha == 255)
    assert solid.sum() > 0.95 * core_ink.sum() > 0
    assert np.abs(image[solid][:, :3].astype(int) - rgb[solid][:, :3].astype(int)).max() <= 1
    with pytest.raises(ValueError, match="transparent must be"):
        tiler.render_still(scene, tmp_path / "x.png", transparent="disc")


def test_memory_refusal_names_a_size_that_fits():
    available = 3 * 10**9
    with pytest.raises(ValueError, match=r"a 65536x65536 still needs 34\.\d GB .* 3\.0 GB is available: (\d+)x(\d+) would fit") as info:
        check_still_memory((MAX_SIDE, MAX_SIDE), available=available)
    assert len(str(info.value).splitlines()) == 1
    w, h = (int(v) for v in str(info.value).rsplit(": ", 1)[1].split()[0].split("x"))
    check_still_memory((w, h), available=available)  # the size it names does fit
    assert still_memory((w, h)) > 0.8 * available  # and is not needlessly small
    with pytest.raises(ValueError, match=f"1..{MAX_SIDE}"):
        check_still_memory((MAX_SIDE + 1, 16))


def test_cli_still_supersample_transparent(tmp_path):
    import subprocess

    import imageio.v3 as iio

    proc = subprocess.run(
        ["tiler", "still", "--size", "96x64", "--n", "64", "--supersample", "2", "--transparent", "--out", "a.png"],
        cwd=tmp_path, capture_output=True, text=True, timeout=180,
    )
    assert proc.returncode == 0, proc.stderr
    image = iio.imread(tmp_path / "a.png")
    assert image.shape == (64, 96, 4)
    assert image[0, 0, 3] == 0 and image[32, 48, 3] == 255
    proc = subprocess.run(["tiler", "still", "--supersample", "2", "--out", "a.svg"], cwd=tmp_path, capture_output=True, text=True, timeout=180)
    assert proc.returncode == 2 and proc.stderr.strip() == "tiler: error: --supersample and --transparent apply to .png stills"
    proc = subprocess.run(["tiler", "still", "--size", "96x64", "--n", "64", "--transparent", "all", "--out", "b.png"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stderr
    inside = iio.imread(tmp_path / "b.png")[24:40, 40:56, 3]  # around the centre: motif and bare disc
    assert (inside == 0).any() and (inside == 255).any()
    proc = subprocess.run(["tiler", "still", "--transparent", "disc", "--out", "c.png"], cwd=tmp_path, capture_output=True, text=True, timeout=180)
    assert proc.returncode == 2 and "--transparent" in proc.stderr and "'disc'" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1

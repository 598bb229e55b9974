"""Colourings (tiler.group.colorings) and palettes (tiler.render.palettes), read back from the pixels.

Each test draws small filled discs, one per motif copy, and reads the colour at each copy's centre
(mapped in float64 here, independently of the shaders); the expectation comes from elsewhere: the
ring from the tiles' depth through matplotlib's own colormap, the mirror parity and copy index
from the tiles' flags, the proper colouring from which tiles share an edge (their centres lie
twice the inradius apart).
"""

from __future__ import annotations

import re
import sys
import textwrap

import numpy as np
import pytest

import tiler
from core import disc, regular
from tiler.group.colorings import colored, colorings_for
from tiler.render.palettes import COLORMAPS, CYCLIC, palette_colors
from tiler.render.style import Style, rgba

SIZE = 256
FLAT = dict(outlines=False, boundary=False, disc_color="#ffffff", background="#000000")


@pytest.fixture(scope="module")
def renderer():
    r = tiler.Renderer((SIZE, SIZE))
    yield r
    r.release()


def circle(centre: complex, rho: float, n: int = 48) -> np.ndarray:
    """A hyperbolic circle of radius rho about ``centre``."""
    z = np.tanh(rho / 2) * np.exp(2j * np.pi * np.arange(n) / n)
    return (z + centre) / (np.conj(centre) * z + 1)


def copy_pixels(tiles, motif: np.ndarray, centre: complex, style: Style, view=None, min_px: float = 3.0):
    """Pixel (x, y) of each copy's image of ``centre``, and whether its disc is at least ``min_px`` wide there."""
    m = np.eye(2) if view is None else np.asarray(getattr(view, "matrix", view))
    a, b = disc.compose_rows(m[0, 0], m[0, 1], np.asarray(tiles.a), np.asarray(tiles.b))
    refl = np.asarray(tiles.reflected)
    c = np.where(refl, np.conj(centre), centre)
    w = disc.mobius_rows(a, b, c)
    ring = disc.mobius_rows(a[:, None], b[:, None], np.where(refl[:, None], np.conj(motif)[None], motif[None]))
    radius, (cx, cy) = _geometry(style)
    px = np.column_stack([cx + radius * w.real, cy - radius * w.imag])
    big = radius * np.min(np.abs(ring - w[:, None]), axis=1) >= min_px
    return px, big


def _geometry(style: Style):
    from tiler.render.lod import disc_geometry

    return disc_geometry((SIZE, SIZE), style.margin_px)


def read(img: np.ndarray, px: np.ndarray) -> np.ndarray:
    x, y = np.floor(px).astype(int).T
    return img[y, x, :3].astype(int)


def expected(colors) -> np.ndarray:
    return np.round(255 * np.asarray([rgba(c)[:3] if not isinstance(c, np.ndarray) else c[:3] for c in colors])).astype(int)


# ------------------------------------------------------------------------------------- colourings
@pytest.mark.gl
def test_ring_colouring_is_matplotlibs_colormap_of_each_ring(renderer):
    mpl = pytest.importorskip("matplotlib")
    tiles = colored(tiler.tiles(7, 3, min_size=1 / 64), "ring")
    rho = 0.8 * regular.inradius(7, 3)
    motif = circle(0j, rho)
    style = Style(palette="viridis", **FLAT)
    img = renderer.frame([motif], tiles, style=style)
    px, big = copy_pixels(tiles, motif, 0j, style)
    depth = np.asarray(tiles.depth)
    n = depth.max() + 1
    want = np.round(255 * mpl.colormaps["viridis"](depth / (n - 1))[:, :3]).astype(int)
    got = read(img, px)
    assert len(set(depth[big])) >= 3
    assert np.abs(got[big] - want[big]).max() <= 1


def test_shipped_colormaps_are_matplotlibs():
    mpl = pytest.importorskip("matplotlib")
    for name in COLORMAPS:
        for n in (2, 7, 300):
            ours = palette_colors(name, n)[:, :3]
            x = np.arange(n) / n if name in CYCLIC else np.linspace(0, 1, n)
            theirs = np.asarray(mpl.colormaps[name](x))[:, :3]
            assert np.abs(ours - theirs).max() <= 0.5 / 255 + 1e-6, name


@pytest.mark.gl
def test_mirror_colouring_colours_mirrored_copies_apart(renderer):
    from tiler.animate.motifs import placement

    tiles = colored(tiler.tiles(5, 4, min_size=1 / 48, symmetry="kaleidoscope"), "mirror")
    centre, rho = placement(5, 4, "kaleidoscope")
    motif = circle(centre, 0.8 * rho)
    style = Style(palette="two-tone", **FLAT)
    img = renderer.frame([motif], tiles, style=style)
    px, big = copy_pixels(tiles, motif, centre, style)
    refl = np.asarray(tiles.reflected)
    got = read(img, px)[big]
    two = expected(palette_colors("two-tone"))
    assert np.array_equal(got, two[refl[big].astype(int)])
    assert refl[big].any() and (~refl[big]).any()
    assert not np.array_equal(two[0], two[1])


@pytest.mark.gl
def test_copy_colouring_gives_p_distinct_colours_around_the_centre(renderer):
    from tiler.animate.motifs import placement

    p = 7
    tiles = colored(tiler.tiles(p, 3, min_size=1 / 48, symmetry="rotation"), "copy")
    centre, rho = placement(p, 3, "rotation")
    motif = circle(centre, 0.8 * rho)
    style = Style(palette="tab10", **FLAT)
    img = renderer.frame([motif], tiles, style=style)
    px, big = copy_pixels(tiles, motif, centre, style)
    central = np.flatnonzero(np.asarray(tiles.tile) == 0)
    assert len(central) == p and big[central].all()
    got = read(img, px[central])
    assert len({tuple(c) for c in got}) == p
    tab10 = expected(palette_colors("tab10"))
    assert np.array_equal(got, tab10[np.asarray(tiles.copy)[central]])
    # and every copy farther out takes its own copy index's colour
    assert np.array_equal(read(img, px[big]), tab10[np.asarray(tiles.copy)[big] % 10])


@pytest.mark.gl
@pytest.mark.parametrize("pq", [(7, 3), (5, 4)])
def test_proper_colouring_differs_across_every_edge_also_after_recentring(renderer, pq):
    from tiler.group.view import View

    p, q = pq
    rin = regular.inradius(p, q)
    motif = circle(0j, 0.8 * rin)
    style = Style(**FLAT)
    # a view that has recentred onto another tile (a pan of 2.3 tile widths)
    for view in (None, View(p, q, disc.translation_matrix(1.15 * rin * 2) @ disc.rotation_matrix(0.3))):
        tiles = colored(tiler.tiles(p, q, min_size=1 / 48, view=view), "proper")
        img = renderer.frame([motif], tiles, view=None if view is None else view.matrix, style=style)
        px, big = copy_pixels(tiles, motif, 0j, style, view=None if view is None else view.matrix)
        got = read(img, px)
        c = np.asarray(tiles.centers)
        idx = np.flatnonzero(big)
        d = 2 * np.arctanh(np.abs((c[idx, None] - c[None, idx]) / (1 - np.conj(c[None, idx]) * c[idx, None])))
        i, j = np.nonzero(np.abs(d - 2 * rin) < 1e-6)
        assert len(i) > 20
        assert np.all(np.any(got[idx[i]] != got[idx[j]], axis=1))


@pytest.mark.gl
def test_per_face_arrays_functions_and_values(renderer):
    mpl = pytest.importorskip("matplotlib")
    base = tiler.tiles(7, 3, min_size=1 / 64)
    motif = circle(0j, 0.8 * regular.inradius(7, 3))
    n = len(base)
    # integer indices into a palette far longer than the old 16 entries (rows of the texture beyond 1024)
    rng = np.random.default_rng(3)
    palette = [tuple(v) for v in rng.integers(0, 256, (3000, 3)) / 255.0]
    idx = rng.integers(0, 3000, n)
    idx[:3] = (1023, 1024, 2999)
    style = Style(palette=palette, **FLAT)
    tiles = colored(base, idx)
    img = renderer.frame([motif], tiles, style=style)
    px, big = copy_pixels(tiles, motif, 0j, style)
    assert big[:3].all()
    want = np.round(255 * np.asarray(palette)[idx]).astype(int)
    assert np.array_equal(read(img, px)[big], want[big])
    # a function of the tiles returning float values: spread over the colormap, low to high
    values = lambda t: np.abs(np.asarray(t.centers))  # noqa: E731
    tiles = colored(base, values)
    v = values(base)
    steps = np.rint((v - v.min()) / (v.max() - v.min()) * 255)
    img = renderer.frame([motif], tiles, style=Style(palette="magma", **FLAT))
    want = np.round(255 * mpl.colormaps["magma"](steps / 255)[:, :3]).astype(int)
    assert np.abs(read(img, px)[big] - want[big]).max() <= 1
    for bad, match in ((np.zeros(n + 1, int), "one value per tile"), (np.full(n, -1), ">= 0"),
                       (np.full(n, np.nan), "finite"), (np.array(["x"] * n), "dtype")):
        with pytest.raises(ValueError, match=match):
            colored(base, bad)


def test_names_that_do_not_apply_are_refused():
    tiles = tiler.tiles(7, 3, min_size=1 / 16)
    with pytest.raises(ValueError, match="needs symmetry 'kaleidoscope'"):
        colored(tiles, "mirror")
    with pytest.raises(ValueError, match="'rotation' or 'kaleidoscope'"):
        colored(tiles, "copy")
    with pytest.raises(ValueError, match="coloring must be one of"):
        colored(tiles, "zebra")
    assert colored(tiles, "proper") is tiles
    assert colorings_for("kaleidoscope") == ("proper", "kind", "ring", "copy", "mirror")
    assert colorings_for("tile") == ("proper", "kind", "ring")


def test_svg_fills_are_the_colormap_of_the_rings():
    mpl = pytest.importorskip("matplotlib")
    from tiler.render.svg import svg_frame

    tiles = colored(tiler.tiles(7, 3, min_size=1 / 64), "ring")
    n = int(np.max(tiles.depth)) + 1
    text = svg_frame([circle(0j, 0.3)], tiles, size=(SIZE, SIZE), style=Style(palette="viridis", **FLAT))
    fills = set(re.findall(r'<path d="[^"]*" fill="(#[0-9a-f]{6})"', text))
    cmap = mpl.colormaps["viridis"](np.arange(n) / (n - 1))[:, :3]
    want = {"#" + "".join(f"{round(255 * c):02x}" for c in rgb) for rgb in cmap}
    assert len(fills) >= 3 and fills <= want


def test_uniform_tiling_rings_and_kinds_through_the_scene():
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    anim = Animation(Scene(tiling="t{7,3}", coloring="ring", size=(128, 128)), (128, 128))
    tiles = anim.tiles(anim.view(0.0))
    t = tiles.tiling
    assert np.array_equal(tiles.colors, t.ring[t.kind == 0])
    assert anim.style.palette == "viridis"
    with pytest.raises(ValueError, match="uniform tiling takes proper, kind or ring"):
        Scene(tiling="t{7,3}", coloring="mirror")


# ------------------------------------------------------------------------------------- palettes
def test_palette_names_and_errors(monkeypatch):
    assert len(palette_colors("tab10")) == 10
    assert len(palette_colors("viridis", 40)) == 40
    ends = palette_colors("twilight", 5)  # cyclic: sampled at i / n, so copy 0 and copy p - 1 differ
    assert np.abs(ends[0] - ends[-1]).max() > 0.1
    assert np.abs(palette_colors("viridis", 5)[-1] - palette_colors("viridis", 2)[-1]).max() == 0  # both ends
    with pytest.raises(ValueError, match="unknown palette 'nonesuch'"):
        Style(palette="nonesuch")
    with pytest.raises(ValueError, match="palette needs 1 to 65536 colours"):
        Style(palette=[])
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # as if the [plot] extra were not installed
    assert len(palette_colors("magma", 5)) == 5  # shipped: no matplotlib needed
    with pytest.raises(ValueError, match=r"pip install 'hyperblend-tiler\[plot\]'"):
        palette_colors("Blues", 5)


def test_scene_key_and_cli_flags(tmp_path, capsys):
    from tiler.animate.scene import Scene, load_scene, save_scene
    from tiler.cli import build_parser
    from tiler.cli.options import scene_from_args

    scene = Scene(coloring="mirror", symmetry="kaleidoscope", style={"palette": "two-tone"})
    back = load_scene(save_scene(scene, tmp_path / "s.toml"))
    assert (back.coloring, back.style["palette"]) == ("mirror", "two-tone")
    assert "coloring" not in Scene().to_dict()
    with pytest.raises(ValueError, match="coloring 'mirror' needs symmetry 'kaleidoscope', got symmetry 'tile'"):
        Scene(coloring="mirror")
    (tmp_path / "bad.toml").write_text('coloring = "zebra"\n')
    with pytest.raises(ValueError, match="bad.toml: coloring must be one of proper, kind, ring, copy, mirror"):
        load_scene(tmp_path / "bad.toml")
    args = build_parser().parse_args(["still", "--coloring", "ring", "--palette", "#ff0000,#00ff00", "--out", "x.png"])
    s = scene_from_args(args)
    assert s.coloring == "ring" and s.make_style().palette == (rgba("#ff0000"), rgba("#00ff00"))
    from tiler import cli

    for argv, err in ((["--coloring", "copy"], "tiler: error: coloring 'copy' needs symmetry"),
                      (["--palette", "nonesuch"], "unknown palette 'nonesuch'")):
        try:
            rc = cli.main(["still", *argv, "--out", str(tmp_path / "x.png")])
        except SystemExit as exc:  # argparse rejects a --palette value itself
            rc = exc.code
        stderr = capsys.readouterr().err
        assert rc == 2 and err in stderr and len(stderr.strip().splitlines()) <= 2, stderr
        assert not (tmp_path / "x.png").exists()


# ------------------------------------------------------------------------------------- the window
WINDOW_DRIVER = textwrap.dedent(r"""
    import json
    import glfw
    import numpy as np
    from tiler.animate.scene import Scene
    from tiler.animate.window import _App

    messages = []
    app = _App(Scene(size=(128, 128), symmetry="kaleidoscope", p=5, q=4), strict=False, fixed_step=True,
               out=messages.append)
    app.open((128, 128), vsync=False)
    seen = [app.scene.coloring]
    for _ in range(5):
        app._on_key(app.window, glfw.KEY_C, 0, glfw.PRESS, 0)
        seen.append(app.scene.coloring)
        if app.scene.coloring == "mirror":
            app.draw()
            np.save("mirror.npy", app.read_screen())
    app.draw()  # proper again, after ring's colormap
    np.save("proper.npy", app.read_screen())
    app.close()
    print(json.dumps({"seen": seen, "t": app.t, "messages": messages}))
""")


@pytest.mark.gl
@pytest.mark.window
def test_window_c_cycles_the_colourings(tmp_path):
    import json
    import shutil

    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed")
    from test_window import offscreen, xvfb
    from tiler.animate.scene import Scene

    proc = xvfb([sys.executable, "-c", WINDOW_DRIVER], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["seen"] == ["proper", "kind", "ring", "copy", "mirror", "proper"]
    assert "tiler: coloring mirror" in out["messages"]
    for name in ("mirror", "proper"):
        scene = Scene(size=(128, 128), symmetry="kaleidoscope", p=5, q=4, coloring=name)
        from tiler.animate.animation import Animation

        want = offscreen(scene, out["t"], Animation(scene, scene.size).view(0.0))
        # the window (GLX) and the offscreen framebuffer (EGL) may differ at a few isolated
        # pixels where an outline's strip folds at a corner sharper than ~140° (one pixel here);
        # a wrong colouring would change thousands
        differ = np.abs(np.load(tmp_path / f"{name}.npy").astype(int) - want.astype(int)).max(axis=-1) > 0
        assert differ.sum() <= 4, (name, int(differ.sum()))


@pytest.mark.gl
def test_widget_coloring_choice_recolours_and_refusals_change_nothing():
    pytest.importorskip("jupyter_rfb")
    box = tiler.widget(tiler.Scene(n=64, size=(128, 128)))
    f0 = box.canvas.get_frame()
    box.choices["coloring"].value = "ring"
    assert box.live.scene.coloring == "ring" and box.message.value == ""
    f1 = box.canvas.get_frame()
    assert (f1 != f0).any(axis=2).mean() > 0.01
    box.choices["coloring"].value = "mirror"  # symmetry 'tile' has no mirrored copies: refused, undone
    assert box.live.scene.coloring == "ring" and box.choices["coloring"].value == "ring"
    assert "kaleidoscope" in box.message.value
    assert np.array_equal(box.canvas.get_frame(), f1)

"""Projection models against independent geometry: straight Klein edges, half-plane circles on
the real axis, the band's mirror symmetry, the hyperboloid's quadric, analytic circle sizes in
every model (on the CPU twin and in the GPU's pixels), transitions without jumps, one golden
image per model, and the disc's picture unchanged by the model path.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from test_render import _compare, rose, standin_tiles

import tiler
from core.disc import mobius_rows
from tiler.group import adjacency
from tiler.render import edge_arc, lod, models
from tiler.render.models import MODEL_NAMES, Model
from tiler.render.renderer import Renderer
from tiler.render.style import Style

SIZE = 256
R = SIZE / 2 - 2.0  # disc radius in pixels at the default margin


@pytest.fixture(scope="module")
def tiles73():
    return tiler.tiles(7, 3, min_size=1 / 128)


def _edge_points(tiles, n_max=400):
    """Disc points of the tiling edges (each edge once), as an (edges, points) array."""
    p, q = tiles.p, tiles.q
    ta, tb = np.asarray(tiles.a), np.asarray(tiles.b)
    ea, eb = adjacency.edge_maps(ta, tb, adjacency.owned_edges(tiles, ta, tb), p, q)
    arc = edge_arc.edge_arc(p, q)
    return mobius_rows(ea[:n_max, None], eb[:n_max, None], arc[None, :])


def _circle(r: float, n: int = 720) -> np.ndarray:
    """The circle of hyperbolic radius r about the disc's centre."""
    return math.tanh(r / 2) * np.exp(2j * np.pi * np.arange(n) / n)


# --------------------------------------------------------------------------------- names, API
def test_names_and_aliases():
    assert MODEL_NAMES == ("disc", "half-plane", "klein", "band", "hyperboloid", "hemisphere", "gans", "azimuthal")
    assert Model("Poincare").name == "disc" and Model("upper_half_plane").name == "half-plane"
    with pytest.raises(ValueError, match="unknown model 'mercator'"):
        Model("mercator")
    with pytest.raises(ValueError, match="zoom"):
        Model("band", zoom=0)
    with pytest.raises(ValueError, match="tilt"):
        Model("hemisphere", tilt=2.0)
    with pytest.raises(ValueError, match="light cone"):
        Model("hyperboloid", tilt=0.6)  # at distance 2 the camera leaves the origin's past cone
    assert Model("hyperboloid", tilt=0.6, distance=4.0).tilt == 0.6


# ------------------------------------------------------------------------- independent geometry
def test_klein_edges_are_straight(tiles73):
    pts = models.screen(_edge_points(tiles73), "klein") * R  # pixels
    for e in pts:
        d = e[-1] - e[0]
        if abs(d) < 1.0:
            continue
        off = np.abs(((e - e[0]) * np.conj(d)).imag) / abs(d)  # distance from the chord
        assert off.max() < 1e-6 * SIZE


def test_half_plane_edges_are_circles_on_the_real_axis(tiles73):
    pts = models.screen(_edge_points(tiles73), "half-plane")
    z = 2 * (pts + 1j)  # back to the half-plane's own coordinates (real axis at y = 0)
    assert np.all(z.imag > 0)
    for e in z:
        x, y = e.real, e.imag
        if np.ptp(x) < 1e-9 * max(1.0, np.abs(x).max()):
            continue  # a vertical line
        # x² + y² = 2 c x + k: a circle centred at (c, 0) on the real axis
        A = np.column_stack([2 * x, np.ones_like(x)])
        (c, k), *_ = np.linalg.lstsq(A, x * x + y * y, rcond=None)
        radius = math.sqrt(k + c * c)
        assert np.max(np.abs(np.abs(e - c) - radius)) < 1e-7 * max(radius, 1.0)


def test_hyperboloid_points_on_the_quadric_and_its_camera():
    rng = np.random.default_rng(1)
    w = rng.uniform(0, 0.999, 500) * np.exp(2j * np.pi * rng.uniform(size=500))
    x, y, t = models.hyperboloid_points(w).T
    assert np.allclose(x * x + y * y - t * t, -1.0, atol=1e-9 * np.max(t * t))
    assert np.all(t >= 1.0)
    # from (0, 0, -1) the sheet is the disc, from the origin it is Klein (no tilt)
    assert np.allclose(models.model_plane(w, Model("hyperboloid", tilt=0.0, distance=2.0)), w)
    assert np.allclose(models.model_plane(w, Model("hyperboloid", tilt=0.0, distance=1.0)), models.model_plane(w, Model("klein")))


def _analytic_extent(name: str, r: float) -> tuple[float, float, float, float]:
    """(x min, x max, y min, y max) of the image of the circle of hyperbolic radius r at the centre."""
    th = math.tanh(r / 2)
    if name == "disc":
        return -th, th, -th, th
    if name == "klein":
        k = math.tanh(r)
        return -k, k, -k, k
    if name == "half-plane":  # centre i cosh r, radius sinh r; drawn as z/2 - i
        return -math.sinh(r) / 2, math.sinh(r) / 2, math.exp(-r) / 2 - 1, math.exp(r) / 2 - 1
    if name == "band":
        x, y = 2 * r / math.pi, (4 / math.pi) * math.atan(th)
        return -x, x, -y, y
    if name == "gans":
        return -math.sinh(r) / 2, math.sinh(r) / 2, -math.sinh(r) / 2, math.sinh(r) / 2
    if name == "azimuthal":
        return -r / 2, r / 2, -r / 2, r / 2
    if name == "hemisphere":  # the circle at height 1/cosh r with radius tanh r, tilted, y-centred
        a = Model("hemisphere").tilt
        k, hgt, mid = math.tanh(r), 1 / math.cosh(r), 0.5 * (1 - math.cos(a))
        return -k, k, -k * math.cos(a) + hgt * math.sin(a) - mid, k * math.cos(a) + hgt * math.sin(a) - mid
    if name == "hyperboloid":  # the camera re-derived: the circle (sinh r e^{iφ}, cosh r) in perspective
        m = Model("hyperboloid")
        a, dist = m.tilt, m.distance
        cam = np.array([0.0, -dist * math.sin(a), 1 - dist * math.cos(a)])
        fwd, up = np.array([0, math.sin(a), math.cos(a)]), np.array([0, math.cos(a), -math.sin(a)])
        phi = np.linspace(0, 2 * np.pi, 20001)
        P = np.stack([math.sinh(r) * np.cos(phi), math.sinh(r) * np.sin(phi), np.full_like(phi, math.cosh(r))], 1) - cam
        img = (P[:, 0] + 1j * (P @ up)) / (P @ fwd)
        # the horizon (light-cone directions) fitted into [-1, 1]²
        hd = np.stack([np.cos(phi), np.sin(phi), np.ones_like(phi)], 1)
        hor = (hd[:, 0] + 1j * (hd @ up)) / (hd @ fwd)
        half = max(np.ptp(hor.real), np.ptp(hor.imag)) / 2
        mid = (hor.real.max() + hor.real.min()) / 2 + 1j * (hor.imag.max() + hor.imag.min()) / 2
        s = (img - mid) / half
        return s.real.min(), s.real.max(), s.imag.min(), s.imag.max()
    raise AssertionError(name)


@pytest.mark.parametrize("name", MODEL_NAMES)
@pytest.mark.parametrize("r", [0.3, 1.0, 2.5])
def test_circle_at_the_centre_has_the_analytic_size(name, r):
    s = models.screen(_circle(r, 20000), name)
    got = (s.real.min(), s.real.max(), s.imag.min(), s.imag.max())
    assert np.allclose(got, _analytic_extent(name, r), atol=1e-6)


def test_conformal_models_scale_widths_by_the_derivative():
    rng = np.random.default_rng(2)
    w = rng.uniform(0, 0.95, 50) * np.exp(2j * np.pi * rng.uniform(size=50))
    direction = np.exp(2j * np.pi * rng.uniform(size=50))
    derivs = {"disc": np.ones(50), "half-plane": 1 / np.abs(1 - w) ** 2, "band": (4 / np.pi) / np.abs(1 - w * w)}
    for name, d in derivs.items():
        assert np.allclose(models.width_scale(w, name, direction), d, rtol=1e-5)
        assert np.allclose(models.width_scale(w, name), d, rtol=1e-5)
    # Klein across a line: the projective map keeps lines straight but not widths
    k = models.width_scale(w, "klein", direction)
    assert np.all(k > 0) and not np.allclose(k, k[0])


def test_band_picture_is_mirror_symmetric(ctx):
    tiles = standin_tiles(7, 3, 1 / 256)
    style = Style(fill=False, outlines=False, edges=True, edge_width=2.0)
    with Renderer((SIZE, SIZE), ctx=ctx) as r:
        disc_img = r.frame([rose(7, 0.2)], tiles, style=style).astype(int)
        band = r.frame([rose(7, 0.2)], tiles, style=style, model="band").astype(int)
    def asym(img):
        return float(np.mean(np.abs(img - img[::-1]).max(axis=-1) > 64))
    assert asym(disc_img) < 0.01  # the tiling is symmetric under the real axis
    assert asym(band) < 0.01
    assert np.mean(np.abs(band - disc_img).max(axis=-1) > 64) > 0.05  # and the band is another picture


def test_transition_moves_every_vertex_continuously(tiles73):
    pts = _edge_points(tiles73, 50).ravel()
    for a, b in [("disc", "band"), ("klein", "hyperboloid"), ("half-plane", "azimuthal"), ("hemisphere", "gans")]:
        A, B = Model(a), Model(b)
        ends = np.abs(models.screen(pts, B) - models.screen(pts, A))
        frames = [models.screen(pts, A.blend(B, s)) for s in np.linspace(0, 1, 31)]
        assert np.allclose(frames[0], models.screen(pts, A)) and np.allclose(frames[-1], models.screen(pts, B))
        jumps = np.max([np.abs(f1 - f0) for f0, f1 in zip(frames, frames[1:])], axis=0)
        assert np.all(jumps <= ends / 30 + 1e-12)


def test_model_keyframes_blend_smoothly():
    from tiler.animate.projection import model_path_from

    path = model_path_from([{"at": 0.0, "name": "disc"}, {"at": 0.5, "name": "klein", "span": 0.2}])
    assert path.at(0.3).name == "disc" and path.at(0.3).to is None
    mid = path.at(0.6)
    assert mid.name == "disc" and mid.to.name == "klein" and 0 < mid.mix < 1
    assert path.at(0.75).name == "klein" and path.at(0.75).to is None
    w = _circle(1.0, 64)
    seq = [models.screen(w, path.at(u)) for u in np.linspace(0.45, 0.75, 61)]
    assert max(np.abs(b - a).max() for a, b in zip(seq, seq[1:])) < 0.05
    with pytest.raises(ValueError, match="unknown model"):
        model_path_from([{"at": 0.0, "name": "nope"}])


def test_model_keyframes_loop_seamlessly_across_the_wrap():
    from tiler.animate.projection import model_path_from

    # disc from 0.1, band from 0.6: across the wrap the band turns back into the disc
    path = model_path_from([{"at": 0.1, "name": "disc", "span": 0.2}, {"at": 0.6, "name": "band", "span": 0.2}])
    w = _circle(0.9, 64)
    us = np.linspace(0.0, 1.0, 401)
    seq = [models.screen(w, path.at(u, wrap=True)) for u in us]
    # the loop's end is its start, and no step in between jumps (the band is wide: 0.2 per 1/400)
    assert np.abs(seq[-1] - seq[0]).max() < 1e-9
    jump = np.abs(models.screen(w, path.at(0.5)) - models.screen(w, path.at(0.99))).max()  # disc vs band
    assert max(np.abs(b - a).max() for a, b in zip(seq, seq[1:])) < jump / 10  # a transition: 80 steps
    # across the wrap it is a transition from the band that ends in the disc at 0.1 + 0.2
    assert path.at(0.05, wrap=True).name == "band" and path.at(0.2, wrap=True).to.name == "disc"
    assert path.at(0.35, wrap=True).name == "disc" and path.at(0.35, wrap=True).to is None
    # played once, the first keyframe's model is shown from the start, and the end stays the band
    assert path.at(0.0).name == "disc" and path.at(0.2).to is None and path.at(1.0).name == "band"
    assert np.abs(models.screen(w, path.at(1.0)) - models.screen(w, path.at(0.0))).max() == pytest.approx(jump)


def test_animation_wraps_model_keyframes_unless_played_once():
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    keys = [{"at": 0.0, "name": "disc"}, {"at": 0.5, "name": "klein"}]
    for loop, want in (("pingpong", "klein"), ("once", "disc")):
        anim = Animation(Scene.from_dict({"n": 64, "model": keys, "timeline": {"mode": loop}}), (64, 64))
        assert anim.model(0.0).name == want, loop


def test_scene_model_keys(tmp_path):
    from tiler.animate.scene import load_scene

    f = tmp_path / "s.toml"
    f.write_text('model = "klein"\nzoom = 0.5\npan = [0.1, 0.0]\n')
    scene = load_scene(f)
    m = scene.model_path.at(0.0)
    assert (m.name, m.zoom, m.pan) == ("klein", 0.5, 0.1 + 0j)
    assert scene.to_dict()["model"] == "klein"
    f.write_text('[[model]]\nat = 0.0\nname = "disc"\n[[model]]\nat = 0.5\nname = "bands"\n')
    with pytest.raises(ValueError, match=r"s\.toml: unknown model 'bands'"):
        load_scene(f)


# ------------------------------------------------------------------------------------ the GPU
def _ink_box(img: np.ndarray, background: np.ndarray) -> tuple[float, float, float, float]:
    """Pixel-centre bounding box (x min, x max, y min, y max; y up about the centre) of the ink."""
    ink = np.abs(img[..., :3].astype(int) - background).max(axis=-1) > 100
    ys, xs = np.nonzero(ink)
    c = SIZE / 2
    return (xs.min() + 0.5 - c) / R, (xs.max() + 0.5 - c) / R, (c - ys.max() - 0.5) / R, (c - ys.min() - 0.5) / R


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_gpu_circle_matches_the_analytic_size(ctx, name):
    r = 1.0
    # the filled disc of radius r: its ink is the image itself (plus a 1 px anti-aliasing rim)
    style = Style(fill=True, outlines=False, boundary=False, palette=("#000000",), disc_color="#ffffff",
                  background="#ffffff", lod_px=1.0)
    one = standin_tiles(7, 3, 10.0)  # the central tile alone
    with Renderer((SIZE, SIZE), ctx=ctx) as rend:
        img = rend.frame([_circle(r, 1024)], one, style=style, model=name)
    want = np.array(_analytic_extent(name, r))
    got = np.array(_ink_box(img, np.array([255, 255, 255])))
    # the rim and a pixel of rasterization, in disc radii
    assert np.allclose(got, want, atol=1.5 / R), (got, want)


def test_model_path_draws_the_disc_like_the_disc_path(ctx, monkeypatch):
    tiles = standin_tiles(7, 3, 1 / 256)
    # small copies are sprites on the plain disc only (tiler.render.coverage: the models' maps
    # have no inverse in the shader); their squares are left out below, so as few as may be:
    # sprites only where no rim can be drawn (under lod.RIM_PX, not lod.SPRITE_PX)
    monkeypatch.setattr(lod, "SPRITE_PX", lod.RIM_PX)
    with Renderer((SIZE, SIZE), ctx=ctx) as r:
        plain = r.frame([rose(7, 0.25)], tiles, style=Style(edges=True)).astype(int)
        sprites = r._motif.plan.sprites
        m = np.asarray(tiles.matrices)
        centre, radius = lod.image_circles(m[:, 0, 0], m[:, 0, 1], r._motif.rho)
        disc_px, (ox, oy) = r.geometry()
        # the plain disc's programs carry no model code (it costs llvmpipe time per vertex and pixel)
        assert not r._model_progs
        assert all("u_model_a" not in r._progs[name] for name in ("line", "fill"))
        # a window a hair off the identity sends the disc through models.glsl (the MODELS variant)
        modelled = r.frame([rose(7, 0.25)], tiles, style=Style(edges=True), model=Model("disc", zoom=1 + 1e-7)).astype(int)
        assert all("u_model_a" in r._model_progs[name] for name in ("line", "fill"))
        again = r.frame([rose(7, 0.25)], tiles, style=Style(edges=True)).astype(int)
    assert np.array_equal(again, plain)  # back on the plain programs, with the same vertex arrays' data
    diff = np.abs(plain - modelled).max(axis=-1)
    rows, cols = np.mgrid[0:SIZE, 0:SIZE]
    square = np.zeros((SIZE, SIZE), bool)
    for c, rad in zip(centre[sprites], radius[sprites]):
        square |= np.maximum(abs(cols + 0.5 - ox - disc_px * c.real), abs(rows + 0.5 - oy + disc_px * c.imag)) <= disc_px * rad + 1
    assert 0 < np.mean(square) < 0.1
    assert np.mean((diff > 24) & ~square) < 0.01


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_golden_per_model(ctx, regenerate_golden, name):
    tiles = standin_tiles(7, 3, 1.0 / 256)
    with Renderer((SIZE, SIZE), ctx=ctx) as r:
        img = r.frame([rose(7, 0.25, n=512)], tiles, style=Style(edges=True), model=name)
    _compare(f"model_{name}", img, regenerate_golden)


@pytest.mark.parametrize("name", ["klein", "half-plane", "band", "hemisphere"])
def test_svg_draws_the_models_picture(tiles73, name):
    from tiler.render.svg import svg_frame

    motif = [rose(7, 0.25, n=128)]
    svg = svg_frame(motif, tiles73, size=(SIZE, SIZE), style=Style(edges=True), model=name)
    plain = svg_frame(motif, tiles73, size=(SIZE, SIZE), style=Style(edges=True))
    assert svg != plain
    # every outline's first point is the model's image of that tile's first motif point
    fills = re.search(r'<g id="fills".*?</g>', svg, re.DOTALL).group(0)
    first = [complex(float(x), float(y)) for x, y in re.findall(r'<path d="M([-\d.]+) ([-\d.]+)', fills)]
    pix = np.array(first)
    z = ((pix.real - SIZE / 2) - 1j * (pix.imag - SIZE / 2)) / R  # back to screen units, y up
    ta, tb = np.asarray(tiles73.a), np.asarray(tiles73.b)
    cand = models.screen(mobius_rows(ta, tb, np.full(len(ta), motif[0][0])), name)
    assert all(np.min(np.abs(cand - p)) < 0.02 / R for p in z)


MODEL_DRIVER = r"""
import json
import glfw
from tiler.animate.scene import Scene
from tiler.animate.window import _App, MODEL_TRANSITION

app = _App(Scene(size=(96, 96)), strict=False, fixed_step=True, out=lambda m: None)
app.open((96, 96), vsync=False)
w = app.window
out = {}
app._on_key(w, glfw.KEY_M, 0, glfw.PRESS, 0)
app.draw(); app.advance(0.0)
mid = app.model()
out["mid"] = [mid.name, mid.to.name if mid.to else None, mid.mix]
for _ in range(int(MODEL_TRANSITION * 30) + 2):
    app.draw(); app.advance(0.0)
out["after_m"] = [app.model().name, app.model().to]
# a drag in the half-plane: the tiling's point under the pointer stays under it
import numpy as np
from core import disc
from tiler.render.models import screen
pos = [(30.0, 52.0)]
glfw.get_cursor_pos = lambda win: pos[0]
v0 = app.view().matrix.copy()
point = complex(disc.mobius(disc.inverse(v0), app._pointer()))  # in the tiling's own coordinates
app._on_button(w, glfw.MOUSE_BUTTON_LEFT, glfw.PRESS, 0)
drawn = []
for x, y in ((33.0, 50.0), (36.0, 48.5), (39.0, 47.0)):  # (short of a recentring of the view)
    pos[0] = (x, y)
    app._on_cursor(w, x, y)
    s = complex(screen(np.array([disc.mobius(app.view().matrix, point)]), app.model())[0])
    radius, center = app._geometry()
    drawn.append([center[0] + radius * s.real - x, center[1] - radius * s.imag - y])
app._on_button(w, glfw.MOUSE_BUTTON_LEFT, glfw.RELEASE, 0)
out["drag_px"] = float(np.abs(np.array(drawn)).max())
out["drag_moved"] = float(abs(disc.mobius(app.view().matrix, point) - disc.mobius(v0, point)))
out["recentrings"] = app.view().recentrings
app.zoom_by(2.0)  # the half-plane is unbounded: ctrl + scroll zooms it
out["zoom"] = app.model().zoom
app._on_key(w, glfw.KEY_M, 0, glfw.PRESS, glfw.MOD_SHIFT)
for _ in range(int(MODEL_TRANSITION * 30) + 2):
    app.draw(); app.advance(0.0)
out["after_M"] = app.model().name
app.zoom = 1.0
app.zoom_by(2.0)  # the disc is bounded: no zoom
out["disc_zoom"] = app.model().zoom
app.close()
print(json.dumps(out))
"""


@pytest.mark.skipif(__import__("shutil").which("Xvfb") is None, reason="Xvfb is not installed")
def test_window_m_keys_cycle_models_with_a_transition(tmp_path):
    import json
    import sys

    from test_window import xvfb

    proc = xvfb([sys.executable, "-c", MODEL_DRIVER], cwd=tmp_path, screen="640x480x24")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["mid"][0] == "disc" and out["mid"][1] == "half-plane" and 0 < out["mid"][2] < 1
    assert out["after_m"] == ["half-plane", None]
    # drag in the half-plane: the point under the pointer follows it, to a millionth of a pixel
    assert out["recentrings"] == 0 and out["drag_px"] < 1e-6 and out["drag_moved"] > 0.05, out
    assert out["zoom"] == pytest.approx(1.25 ** 2)
    assert out["after_M"] == "disc"
    assert out["disc_zoom"] == 1.0


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_to_disc_inverts_the_screen_map(name):
    rng = np.random.default_rng(3)
    w = rng.uniform(0, 0.97, 300) * np.exp(2j * np.pi * rng.uniform(size=300))
    m = Model(name, zoom=0.7, pan=0.1 + 0.05j)
    back = models.to_disc(models.screen(w, m), m)
    seen = models.front(w, m)
    assert np.allclose(back[seen], w[seen], atol=1e-9)
    # a transition: Newton steps find a disc point drawn under the pointer (the hemisphere's
    # fold may make it another one than w)
    m = Model(name).blend("band", 0.3)
    s = models.screen(w, m)
    back = models.to_disc(s, m)
    assert np.mean(np.isfinite(back)) > 0.95
    ok = np.isfinite(back)
    assert np.allclose(models.screen(back[ok], m), s[ok], atol=1e-6)


def test_scene_with_model_keyframes_round_trips(tmp_path):
    from tiler.animate.scene import Scene, load_scene, save_scene

    scene = Scene.from_dict({"model": [{"at": 0.0, "name": "disc"}, {"at": 0.5, "name": "band", "span": 0.25}],
                             "zoom": 0.8, "pan": [0.0, 0.2]})
    again = load_scene(save_scene(scene, tmp_path / "s.toml"))
    assert again.model_path == scene.model_path
    assert again.model_path.at(0.6).to.name == "band"


def test_cli_model_flags(tmp_path, capsys):
    from tiler.cli import main

    out = tmp_path / "k.svg"
    assert main(["still", "--model", "klein", "--size", "96x96", "--n", "64", "--out", str(out)]) == 0
    assert out.read_text().count("<path") > 10
    with pytest.raises(SystemExit) as exc:
        main(["still", "--model", "mercator", "--out", str(tmp_path / "x.png")])
    assert exc.value.code == 2
    assert "unknown model 'mercator'" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()

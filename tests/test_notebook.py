"""Notebook display: PNG reprs of scenes and tiles, the SVG repr of a blend, show(), the live widget."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import imageio.v3 as iio
import numpy as np
import pytest

import core
import tiler
from core import disc, shapes
from tiler.render.style import Style, rgba

SVG_NS = "{http://www.w3.org/2000/svg}"


def decode(png: bytes) -> np.ndarray:
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    return iio.imread(io.BytesIO(png), extension=".png")


@pytest.mark.gl
def test_scene_repr_png_is_its_still_at_its_own_t(tmp_path) -> None:
    scene = tiler.Scene(source="heart", target="star", p=5, q=4, n=64, size=(200, 120), t=0.3)
    image = decode(scene._repr_png_())
    assert image.shape == (120, 200, 4)
    # the same picture through the file writer (its own renderer and context)
    tiler.render_still(scene, tmp_path / "still.png")
    assert np.array_equal(image, iio.imread(tmp_path / "still.png"))
    other = decode(scene.with_overrides(t=0.9)._repr_png_())
    assert (other != image).any(axis=2).mean() > 0.01  # t is the scene's own


@pytest.mark.gl
def test_tiles_repr_png_shows_the_coloured_tiling() -> None:
    tiles = tiler.tiles(7, 3, min_size=1 / 256)
    image = decode(tiles._repr_png_())
    assert image.shape == (512, 512, 4)
    style = Style()
    expect = lambda c: np.round(255 * np.array(rgba(c)[:3]))
    # the central tile has colour 0; outside the disc is background
    assert np.abs(image[256, 256, :3] - expect(style.palette[0])).max() <= 1
    assert np.abs(image[3, 3, :3] - expect(style.background)).max() <= 1
    # a tile next to the central one (across edge 0) has another colour
    z = core.regular.edge_midpoint(7, 3, 0) * 1.4
    x, y = round(256 + 254 * z.real), round(256 - 254 * z.imag)
    assert np.abs(image[y, x, :3] - expect(style.palette[0])).max() > 10


def test_blend_repr_svg_is_the_polygon_in_the_disc() -> None:
    src, dst = shapes.get("heart", 48), shapes.get("star", 48)
    b = core.blend(src, dst, 0.5)
    svg = b._repr_svg_()
    root = ET.fromstring(svg)
    size = float(root.get("width"))
    circle = root.find(f"{SVG_NS}circle")
    half, radius = float(circle.get("cx")), float(circle.get("r"))
    assert half == size / 2
    (path,) = root.findall(f"{SVG_NS}path")
    nums = np.array(path.get("d").replace("M", " ").replace("L", " ").replace("Z", " ").split(), float).reshape(-1, 2)
    z = (nums[:, 0] - half) / radius - 1j * (nums[:, 1] - half) / radius  # back to the disc, y up
    assert len(z) == len(b.vertices)
    assert np.abs(z - b.vertices).max() < 1e-3 / radius


def test_show_wraps_blends_curves_and_images() -> None:
    b = core.blend(shapes.get("heart", 32), shapes.get("star", 32), 0.25)
    pic = tiler.show(b)
    assert pic._repr_png_() is None and ET.fromstring(pic._repr_svg_()) is not None
    net = tiler.show([shapes.get("heart", 32) * 0.5, shapes.get("star", 32) * 0.3])
    assert len(ET.fromstring(net._repr_svg_()).findall(f"{SVG_NS}path")) == 2
    image = np.zeros((7, 11, 4), np.uint8)
    image[..., 0] = 200
    back = decode(tiler.show(image)._repr_png_())
    assert back.shape == (7, 11, 4) and (back[..., 0] == 200).all()
    with pytest.raises(ValueError, match="uint8"):
        tiler.animate.notebook.png_bytes(np.zeros((4, 4)))


def test_tiles_display_comes_from_the_provider_the_facade_names() -> None:
    from tiler.group import display

    assert display._providers["png"] == "tiler.animate.notebook:png"
    with pytest.raises(ValueError, match="module:function"):
        display.provide("png", "no_colon")


@pytest.mark.gl
def test_live_view_frame_follows_t_and_drags() -> None:
    from tiler.animate.widget import LiveView

    live = LiveView(tiler.Scene(n=64, size=(160, 160)))
    f0 = live.frame()
    assert f0.shape == (160, 160, 4)
    live.t = 0.9
    f1 = live.frame()
    assert (f1 != f0).any(axis=2).mean() > 0.01
    # a drag: the plane point under the pointer at press is under it at release
    before = live.camera.matrix.copy()
    za = live._disc_point(80, 80)
    zb = live._disc_point(100, 90)
    assert not live.handle_event({"type": "pointer_down", "x": 80, "y": 80})
    assert live.handle_event({"type": "pointer_move", "x": 100, "y": 90})
    assert not live.handle_event({"type": "pointer_up", "x": 100, "y": 90})
    plane_point = disc.mobius(disc.inverse(before), za)
    assert abs(complex(disc.mobius(live.camera.matrix, plane_point)) - zb) < 1e-9
    f2 = live.frame()
    assert (f2 != f1).any(axis=2).mean() > 0.01
    # a move without a press pans nothing
    m = live.camera.matrix.copy()
    assert not live.handle_event({"type": "pointer_move", "x": 10, "y": 10})
    assert np.array_equal(m, live.camera.matrix)


@pytest.mark.gl
def test_widget_controls_drive_the_frame() -> None:
    pytest.importorskip("jupyter_rfb")
    box = tiler.widget(tiler.Scene(n=64, size=(128, 128)))
    canvas = box.canvas
    f0 = canvas.get_frame()
    assert f0.shape == (128, 128, 3)
    box.t_slider.value = 0.8
    assert box.live.t == 0.8
    f1 = canvas.get_frame()
    assert (f1 != f0).any(axis=2).mean() > 0.01
    # a pointer drag sent as the browser sends it (the widget's message handler)
    for kind, x in (("pointer_down", 64), ("pointer_move", 84), ("pointer_up", 84)):
        canvas._rfb_handle_msg(canvas, {"type": kind, "x": x, "y": 64, "button": 1, "buttons": [1], "modifiers": []}, [])
    f2 = canvas.get_frame()
    assert (f2 != f1).any(axis=2).mean() > 0.01
    # play steps the timeline: frame k sets t to the timeline's t of frame k
    k = box.play.max // 2
    box.play.value = k
    assert box.t_slider.value == pytest.approx(float(box.live.scene.timeline.frame_t()[k]), abs=1e-3)


@pytest.mark.gl
def test_widget_tiling_choices_rebuild_and_refusals_change_nothing() -> None:
    pytest.importorskip("jupyter_rfb")
    box = tiler.widget(tiler.Scene(n=64, size=(128, 128)))
    f0 = box.canvas.get_frame()
    box.choices["q"].value = 4  # {7,4}, then {5,4}: both hyperbolic
    box.choices["p"].value = 5
    assert (box.live.scene.p, box.live.scene.q) == (5, 4) and box.live.camera.p == 5
    assert box.message.value == ""
    f1 = box.canvas.get_frame()
    assert (f1 != f0).any(axis=2).mean() > 0.01
    box.choices["p"].value = 4  # {4,4} is Euclidean: refused, undone, reported
    assert box.live.scene.p == 5 and box.choices["p"].value == 5
    assert "4" in box.message.value and box.message.value
    assert np.array_equal(box.canvas.get_frame(), f1)


@pytest.mark.gl
def test_widget_model_and_uniform_tiling_choices(tmp_path) -> None:
    pytest.importorskip("jupyter_rfb")
    import imageio.v3 as iio

    from tiler.render.models import screen

    base = dict(n=64, size=(128, 128), t=0.5)
    box = tiler.widget(tiler.Scene(**base))
    assert "klein" in box.choices["model"].options and box.choices["model"].value == "disc"
    box.choices["model"].value = "klein"
    # the frame is the scene's own still in that model
    tiler.render_still(tiler.Scene(**base, model="klein"), tmp_path / "k.png")
    assert np.array_equal(box.canvas.get_frame(), iio.imread(tmp_path / "k.png")[:, :, :3])
    # a drag in the Klein model keeps the plane point under the pointer
    live = box.live
    before = live.camera.matrix.copy()
    za = live._disc_point(64, 64)
    plane_point = disc.mobius(disc.inverse(before), za)
    for kind, x, y in (("pointer_down", 64, 64), ("pointer_move", 76, 58), ("pointer_up", 76, 58)):
        live.handle_event({"type": kind, "x": x, "y": y})
    s = complex(screen(np.array([disc.mobius(live.camera.matrix, plane_point)]), live.anim.model(0.0))[0])
    from tiler.render.lod import disc_geometry
    from tiler.render.style import Style

    radius, center = disc_geometry(live.size, Style().margin_px)
    assert abs(center[0] + radius * s.real - 76) < 1e-6 and abs(center[1] - radius * s.imag - 58) < 1e-6
    # uniform tilings of the {p,q} shown; p and q keep the Wythoff form
    box.choices["model"].value = "disc"
    names = [v for _, v in box.choices["tiling"].options]
    assert names[0] == "" and "t{7,3}" in names and "dual rr{7,3}" in names
    box.choices["tiling"].value = "t{7,3}"
    assert box.message.value == "" and box.live.scene.tiling == "t{7,3}"
    box.choices["p"].value = 8
    assert box.message.value == "" and box.live.scene.tiling == "t{8,3}" and box.live.camera.p == 8
    assert "rr{8,3}" in [v for _, v in box.choices["tiling"].options]


def test_curves_svg_keeps_curves_near_the_rim_and_refuses_bad_ones() -> None:
    from core.display import curves_svg

    rim = (1 - 1e-9) * np.exp(2j * np.pi * np.arange(5000) / 5000)  # many vertices, almost on the rim
    root = ET.fromstring(curves_svg(rim, size=200))
    circle = root.find(f"{SVG_NS}circle")
    nums = np.array(root.find(f"{SVG_NS}path").get("d").replace("M", " ").replace("L", " ").replace("Z", " ").split(), float)
    r = np.hypot(nums[0::2] - 100, nums[1::2] - 100)
    assert len(r) == 5000 and np.abs(r - float(circle.get("r"))).max() < 2e-3
    with pytest.raises(ValueError, match="curve 1 needs at least 2 finite vertices"):
        curves_svg([rim, np.array([0.1, np.nan, 0.2j])])
    with pytest.raises(ValueError, match="size must be a positive"):
        curves_svg(rim, size=0)

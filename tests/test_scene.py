"""Scene files: every option round-trips through TOML, flags override the file, errors name the key."""

from __future__ import annotations

import argparse

import pytest

from tiler.animate.scene import Scene, load_scene, save_scene
from tiler.cli.options import add_timeline_options, scene_from_args
from tiler.animate.camera import Keyframe, ViewPath
from tiler.animate.clock import Timeline


def _scene() -> Scene:
    return Scene(
        source="heart",
        target="star",
        n=128,
        method="curvature",
        p=5,
        q=4,
        symmetry="rotation",
        size=(640, 360),
        t=0.25,
        style={"line_width": 3.0, "palette": ["#ff0000", "#00ff00"]},
        timeline=Timeline(duration=2.5, fps=24, easing="linear", hold=0.2, mode="once", start=0.1, end=0.9),
        view=ViewPath((Keyframe(0.0, 0.1 + 0.2j, 0.0), Keyframe(1.0, -0.3j, 0.5))),
    )


def test_every_option_round_trips(tmp_path):
    scene = _scene()
    path = save_scene(scene, tmp_path / "s.toml")
    loaded = load_scene(path)
    assert loaded == scene
    # And again: writing what was read gives the same text.
    assert loaded.to_toml() == scene.to_toml()
    assert [p.name for p in tmp_path.iterdir()] == ["s.toml"]  # no temporary left beside it


def test_flags_override_the_file(tmp_path):
    path = save_scene(_scene(), tmp_path / "s.toml")
    parser = argparse.ArgumentParser()
    parser.add_argument("--scene")
    parser.add_argument("--p", type=int)
    parser.add_argument("--q", type=int)
    parser.add_argument("--method")
    add_timeline_options(parser)
    args = parser.parse_args(["--scene", str(path), "--p", "7", "--q", "3", "--fps", "12", "--loop", "pingpong"])
    scene = scene_from_args(args)
    assert (scene.p, scene.q) == (7, 3)
    assert scene.timeline.fps == 12 and scene.timeline.mode == "pingpong"
    # Everything not given on the command line comes from the file.
    assert scene.method == "curvature" and scene.timeline.duration == 2.5 and scene.size == (640, 360)
    assert scene.view == _scene().view
    # No scene file: the built-in defaults.
    args = parser.parse_args([])
    assert scene_from_args(args) == Scene()


def test_partial_file_keeps_defaults(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('p = 8\n[timeline]\nduration = 2.0\n')
    scene = load_scene(path)
    assert scene.p == 8 and scene.q == Scene().q
    assert scene.timeline == Timeline(duration=2.0)


def test_svg_paths_are_relative_to_the_scene_file(tmp_path):
    (tmp_path / "sub").mkdir()
    path = tmp_path / "sub" / "s.toml"
    path.write_text('source = "shapes/fish.svg"\ntarget = "bat"\n')
    scene = load_scene(path)
    assert scene.source == str((tmp_path / "sub" / "shapes" / "fish.svg").resolve())
    assert scene.target == "bat"


@pytest.mark.parametrize(
    "text, match",
    [
        ('methd = "angle"', r"unknown key 'methd'; did you mean 'method'\?"),
        ('p = "seven"', "p and q must be integers"),
        ("p = 4\nq = 4", r"\{4,4\} is not a hyperbolic tiling"),
        ('method = "spline"', "method must be 'angle' or 'curvature'"),
        ('size = "big"', 'size must look like "1280x720"'),
        ("n = 3", r"n must be an integer in 8\.\.65536"),
        ("[timeline]\nhold = 9.0", "timeline.hold must be >= 0 and less than half"),
        ("[timeline]\nspeed = 2", r"unknown key 'timeline.speed'"),
        ("[[view]]\ncenter = [1.5, 0.0]", r"view\[0\].center must lie inside the unit disc"),
        ("[[view]]\nzoom = 2", r"unknown key 'view\[0\].zoom'"),
        ("[style]\nline_widht = 2", r"unknown key 'style.line_widht'; did you mean 'line_width'\?"),
        ("[style]\nline_color = 'purple'", r"\[style\]: colour 'purple'"),
        ("p = ", "not valid TOML"),
    ],
)
def test_errors_name_the_file_and_key(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text + "\n")
    with pytest.raises(ValueError, match=match) as info:
        load_scene(path)
    assert str(path) in str(info.value)


def test_missing_file():
    with pytest.raises(FileNotFoundError, match="scene file 'nope.toml' does not exist"):
        load_scene("nope.toml")


def test_bad_flag_value_is_reported():
    with pytest.raises(ValueError, match=r"\{6,3\} is not a hyperbolic tiling"):
        Scene().with_overrides(p=6)
    with pytest.raises(ValueError, match="timeline.fps"):
        Scene().with_overrides(fps=0.0)


def test_make_style_builds_the_renderers_style():
    from tiler.render import style as style_mod

    style = _scene().make_style()
    assert isinstance(style, style_mod.Style)
    assert style.line_width == 3.0
    assert Scene().make_style() is None

"""Issue 15's hostile-input classes 3-8 (outside the video writer): each case as a user meets it.

Every user error is exit code 2 with one line on stderr and nothing written; Ctrl-C is 130 with
nothing left behind; work is bounded before it is allocated.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from tiler.cli import main

ROOT = Path(__file__).resolve().parents[1]
BAT = ROOT / "core" / "data" / "bat.svg"


def run_cli(capsys, *argv: str) -> tuple[int, list[str]]:
    code = main(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    return code, err


def one_line_error(capsys, *argv: str) -> str:
    with pytest.raises(SystemExit) as info:
        main(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    assert info.value.code == 2 and len(err) == 1, err
    return err[0]


def rects_svg(path: Path, count: int) -> Path:
    """A drawing of ``count`` small closed rectangles in a grid."""
    side = int(np.ceil(np.sqrt(count)))
    rects = "".join(
        f'<rect x="{3 * (k % side)}" y="{3 * (k // side)}" width="2" height="1"/>' for k in range(count)
    )
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg">{rects}</svg>', encoding="utf-8")
    return path


def bezier_svg(path: Path, paths: int, segments: int) -> Path:
    """Closed paths made of many cubic Bézier segments (wobbly circles)."""
    rng = np.random.default_rng(15)
    out = []
    for k in range(paths):
        ang = np.linspace(0, 2 * np.pi, segments + 1)
        r = 40 + 5 * rng.random(segments + 1)
        r[-1] = r[0]
        pts = (r * np.exp(1j * ang)) + 100 * k
        d = [f"M{pts[0].real:.3f},{pts[0].imag:.3f}"]
        for a, b in zip(pts[:-1], pts[1:]):
            c1, c2 = a + (b - a) / 3 + 3j, a + 2 * (b - a) / 3 - 3j
            d.append(f"C{c1.real:.3f},{c1.imag:.3f} {c2.real:.3f},{c2.imag:.3f} {b.real:.3f},{b.imag:.3f}")
        out.append(f'<path d="{" ".join(d)} Z"/>')
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg">{"".join(out)}</svg>', encoding="utf-8")
    return path


# -- class 3: an output that is an input, or another output -------------------------------------


@pytest.mark.parametrize("link", ["same", "symlink", "hardlink"])
def test_blend_refuses_to_overwrite_its_source(tmp_path, capsys, monkeypatch, link):
    monkeypatch.chdir(tmp_path)
    src = tmp_path / "my.svg"
    shutil.copy(BAT, src)
    before = src.read_bytes()
    out = src
    if link == "symlink":
        out = tmp_path / "link.svg"
        out.symlink_to(src)
    elif link == "hardlink":
        out = tmp_path / "hard.svg"
        os.link(src, out)
    code, err = run_cli(capsys, "blend", "--source", str(src), "--target", "wolf", "--frames", "2", "--out", str(out))
    assert code == 2 and len(err) == 1 and "--source" in err[0] and "my.svg" in err[0], err
    assert src.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted({"my.svg", out.name})


def test_still_refuses_its_scene_and_source(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shutil.copy(BAT, "my.svg")
    code, err = run_cli(capsys, "still", "--source", "my.svg", "--out", "my.svg", "--size", "32x32")
    assert code == 2 and len(err) == 1 and "destroy the input" in err[0]
    assert Path("my.svg").read_bytes() == BAT.read_bytes()


def test_still_refuses_an_svg_keyframe_of_its_sequence(tmp_path, capsys, monkeypatch):
    # a sequence's keyframes are inputs too: --sequence my.svg,... --out my.svg would overwrite it
    monkeypatch.chdir(tmp_path)
    shutil.copy(BAT, "my.svg")
    code, err = run_cli(capsys, "still", "--sequence", "my.svg,butterfly", "--out", "my.svg", "--size", "32x32")
    assert code == 2 and len(err) == 1 and "destroy the input" in err[0], err
    assert Path("my.svg").read_bytes() == BAT.read_bytes()


def test_blend_refuses_out_and_plot_the_same_file(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, err = run_cli(capsys, "blend", "--frames", "2", "--out", "same.png", "--plot", "./same.png")
    assert code == 2 and len(err) == 1 and "--plot" in err[0] and "same file" in err[0], err
    assert list(tmp_path.iterdir()) == []


def test_render_refuses_a_frame_folder_holding_its_source(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("frames").mkdir()
    shutil.copy(BAT, "frames/my.svg")
    code, err = run_cli(capsys, "render", "--source", "frames/my.svg", "--out", "frames/", "--duration", "0.1")
    assert code == 2 and len(err) == 1 and "contains the input" in err[0], err
    assert os.listdir("frames") == ["my.svg"]


# -- class 4 (blend): every output checked before the first is written ----------------------------


@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("chattr") is None, reason="chattr +i needs root")
def test_blend_checks_an_immutable_plot_before_writing_out(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    plot = tmp_path / "diag.png"
    plot.write_bytes(b"old")
    if subprocess.run(["chattr", "+i", str(plot)], capture_output=True).returncode != 0:
        pytest.skip("this file system has no immutable flag")
    try:
        code, err = run_cli(capsys, "blend", "--frames", "2", "--out", "a.svg", "--plot", "diag.png")
    finally:
        subprocess.run(["chattr", "-i", str(plot)], check=True)
    assert code == 2 and len(err) == 1 and "immutable" in err[0] and "diag.png" in err[0], err
    assert sorted(os.listdir(tmp_path)) == ["diag.png"]  # no a.svg, no temporaries
    assert plot.read_bytes() == b"old"


# -- class 5: Ctrl-C while loading Bézier curves -------------------------------------------------


def test_svg_lengths_do_not_call_svgelements_length(tmp_path, monkeypatch):
    """svgelements' CubicBezier/Arc.length() catch everything (KeyboardInterrupt too): never used."""
    import svgelements as se

    from core.svg import load_svg

    def forbidden(self, *a, **k):
        raise AssertionError("svgelements length() called")

    for cls in (se.CubicBezier, se.QuadraticBezier, se.Arc, se.Path):
        monkeypatch.setattr(cls, "length", forbidden)
    (curve,) = load_svg(bezier_svg(tmp_path / "b.svg", 1, 24))
    # a second method for the same drawing: the curve's perimeter vs a dense evaluation
    r = np.abs(curve - curve.mean())
    assert 30 < r.min() and r.max() < 50


def test_sigint_while_loading_bezier_shapes_exits_130(tmp_path):
    heavy = bezier_svg(tmp_path / "heavy.svg", 60, 400)
    out = tmp_path / "o.svg"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    # (Ctrl-C as in a terminal: a suite started in the background by a shell without job
    # control inherits SIGINT ignored, and so would the child)
    code = (
        "import signal; signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "import sys, core.svg as s\n"
        "orig = s._sample_subpath\n"
        "def marked(*a, **k):\n"
        "    sys.stdout.write('loading\\n'); sys.stdout.flush(); s._sample_subpath = orig\n"
        "    return orig(*a, **k)\n"
        "s._sample_subpath = marked\n"
        "from tiler.cli import main\n"
        f"sys.exit(main(['blend', '--source', {str(heavy)!r}, '--target', 'wolf', '--out', {str(out)!r}]))\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, cwd=tmp_path, text=True)
    assert proc.stdout.readline().strip() == "loading"
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, (stdout, stderr)
    assert "interrupted" in stderr and "Traceback" not in stderr
    assert sorted(os.listdir(tmp_path)) == ["heavy.svg"]


# -- class 6: crashes from allocations sized by the user ------------------------------------------


def test_huge_pq_is_refused_before_allocating():
    from tiler.group.rings import TooManyTiles
    from tiler.group.tiles import tiles

    tracemalloc.start()
    try:
        with pytest.raises(TooManyTiles):
            tiles(1000, 1000, min_size=1 / 512)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1 << 30  # it allocated 15 GiB in one array before


def test_still_tile_limit_names_the_size_knob(tmp_path, capsys):
    code, err = run_cli(capsys, "still", "--p", "1000", "--q", "1000", "--out", str(tmp_path / "a.png"))
    assert code == 2 and len(err) == 1 and "--size" in err[0] and "1024x1024" in err[0], err
    assert "max_tiles" not in err[0] and list(tmp_path.iterdir()) == []


def test_long_duration_refused_before_any_frame_array():
    from tiler.animate.clock import MAX_FRAMES, Timeline

    with pytest.raises(ValueError, match="MAX_FRAMES"):
        Timeline(duration=1e9)
    assert Timeline(duration=MAX_FRAMES / 30.0).n_frames == MAX_FRAMES


def test_memory_error_is_one_line(capsys, monkeypatch):
    import tiler.cli.commands.shapes as shapes_cmd

    def oom(args):
        raise MemoryError

    monkeypatch.setattr(shapes_cmd, "run", oom)  # register() picks it up in main()
    code, err = run_cli(capsys, "shapes")
    assert code == 2 and len(err) == 1 and err[0].startswith("tiler: error: out of memory"), err


# -- class 7: unbounded work ------------------------------------------------------------------------


def test_twenty_thousand_rectangles_refused_quickly(tmp_path):
    from core.svg import MAX_CURVES, count_curves, load_svg

    svg = rects_svg(tmp_path / "r.svg", 20_000)
    assert count_curves(svg) == 20_000
    tracemalloc.start()
    start = time.perf_counter()
    try:
        with pytest.raises(ValueError, match=f"{MAX_CURVES:,}"):
            load_svg(svg)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - start < 10  # 42 s and 4.4 GB before
    assert peak < 200 << 20


def test_many_curves_share_the_points_budget(tmp_path):
    from core.svg import POINTS_BUDGET, POINTS_PER_PATH, load_svg

    many = load_svg(rects_svg(tmp_path / "r.svg", 1500))
    assert len(many) == 1500
    assert sum(len(z) for z in many) <= 1.01 * POINTS_BUDGET
    (one,) = load_svg(rects_svg(tmp_path / "one.svg", 1))
    assert abs(len(one) - POINTS_PER_PATH) <= 4  # a lone curve keeps the full sampling
    # the coarser sampling is still the same rectangle: perimeter 2 * (2 + 1)
    z = many[0]
    assert np.sum(np.abs(np.diff(np.append(z, z[0])))) == pytest.approx(6.0, rel=1e-9)


@pytest.mark.parametrize(
    "argv, needle",
    [
        (("blend", "--n", "1000000", "--out", "a.svg"), "MAX_N"),
        (("blend", "--frames", "100000", "--out", "a.svg"), "--frames 19,531"),
        (("still", "--n", "1000000", "--out", "a.png"), "MAX_N"),
        (("render", "--size", "16384x16384", "--out", "a.mp4"), "MP4"),
        (("render", "--duration", "1e9", "--out", "a.mp4"), "MAX_FRAMES"),
        (("still", "--p", "100000", "--out", "a.png"), "4096"),
    ],
)
def test_bounded_requests_refused_in_one_line(tmp_path, capsys, monkeypatch, argv, needle):
    monkeypatch.chdir(tmp_path)
    start = time.perf_counter()
    code, err = run_cli(capsys, *argv)
    assert code == 2 and len(err) == 1 and needle in err[0], err
    assert time.perf_counter() - start < 20 and list(tmp_path.iterdir()) == []


# -- class 8: messages ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [("still", "--p", "3"), ("still", "--size", "0x3", "--out", "a.png"), ("frob",), ("bench", "render", "--bogus")],
)
def test_argparse_errors_are_one_line(capsys, argv):
    line = one_line_error(capsys, *argv)
    assert "error:" in line and not line.startswith("usage")


@pytest.mark.parametrize("d", ["M0,0 L1,NaN L1,1 Z", "M0,0 L1,1e999 L0,1 Z", "M0,0 L1,inf L0,1 Z"])
def test_non_finite_path_data_is_named(tmp_path, d):
    from core.svg import load_svg

    svg = tmp_path / "nan.svg"
    svg.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="M0,0 L2,0 L2,2 Z"/><path d="{d}"/></svg>')
    with pytest.raises(ValueError, match=r"nan\.svg: path 1 .*not a finite number"):
        load_svg(svg)


@pytest.mark.parametrize(
    "text, needle",
    [
        (b"t = 1.5\n", "t must be a number in [0, 1]"),
        (b"[timeline]\nstart = 2\n", "timeline.start must lie in [0, 1]"),
        (b"[timeline]\nend = -1\n", "timeline.end must lie in [0, 1]"),
        (b'n = 100\nsource = "\xff\xfe"\n', "line 2, key 'source'"),
    ],
)
def test_scene_errors_name_file_and_key(tmp_path, text, needle):
    from tiler.animate.scene import load_scene

    scene = tmp_path / "my-scene.toml"
    scene.write_bytes(text)
    with pytest.raises(ValueError) as info:
        load_scene(scene)
    message = str(info.value)
    assert message.startswith(str(scene)) and needle in message and "\n" not in message


def test_timeline_start_end_inside_unit_interval_still_work(tmp_path):
    from tiler.animate.scene import load_scene

    scene = tmp_path / "s.toml"
    scene.write_text("[timeline]\nstart = 0.25\nend = 0.75\nmode = 'once'\n")
    ts = load_scene(scene).timeline.frame_t()
    assert ts[0] == pytest.approx(0.25) and ts[-1] == pytest.approx(0.75)

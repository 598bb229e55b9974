"""``tiler blend`` and ``tiler shapes`` end to end: outputs parsed back, bad input exits 2 writing nothing."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from core import disc, motif_placement, shapes
from tiler.cli import main
from tiler.animate.motifs import FILL, motif_pair

DATA = Path(__file__).parent / "data"
SVG_NS = "{http://www.w3.org/2000/svg}"


def _run(capsys, *argv):
    code = main(["blend", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def _json(path: Path) -> dict:
    return json.loads(path.read_text())


def _svg_paths(path: Path) -> list[tuple[float, np.ndarray]]:
    root = ET.parse(path).getroot()
    circles = root.findall(f"{SVG_NS}circle")
    assert len(circles) == 1 and float(circles[0].get("r")) == 1.0
    out = []
    for p in root.findall(f"{SVG_NS}path"):
        d = p.get("d")
        assert d.startswith("M") and d.endswith("Z")
        pts = [tuple(map(float, xy.split(","))) for xy in d[1:-1].strip().split(" L")]
        xy = np.array(pts)
        out.append((float(p.get("data-t")), xy[:, 0] - 1j * xy[:, 1]))  # SVG y down
    return out


def test_json_frames(tmp_path, capsys):
    out = tmp_path / "b.json"
    code, text, _ = _run(capsys, "--source", "heart", "--target", "star", "--n", 64, "--frames", 5, "--out", out)
    assert code == 0
    doc = _json(out)
    frames = doc["frames"]
    assert [f["t"] for f in frames] == pytest.approx([0, 0.25, 0.5, 0.75, 1.0])
    src, tgt = motif_pair("heart", "star", n=64)
    for f in frames:
        z = np.array([complex(x, y) for x, y in f["vertices"]])
        assert z.size == 64 and np.all(np.abs(z) < 1)
        assert f["method"] == "angle" and f["closure_error"] < 1e-9
        assert isinstance(f["self_intersections"], int) and f["objective"] >= 0
    z0 = np.array([complex(x, y) for x, y in frames[0]["vertices"]])
    z1 = np.array([complex(x, y) for x, y in frames[-1]["vertices"]])
    assert np.allclose(z0, src[0], atol=1e-12) and np.allclose(z1, tgt[0], atol=1e-9)
    assert "self-intersections 0" in text and f"wrote {out}" in text


def test_svg_matches_json(tmp_path, capsys):
    args = ("--method", "curvature", "--n", 48, "--frames", 3)
    assert _run(capsys, *args, "--out", tmp_path / "a.svg")[0] == 0
    assert _run(capsys, *args, "--out", tmp_path / "a.json")[0] == 0
    paths = _svg_paths(tmp_path / "a.svg")
    frames = _json(tmp_path / "a.json")["frames"]
    assert len(paths) == len(frames) == 3
    for (t, z), f in zip(paths, frames):
        assert t == pytest.approx(f["t"])
        zj = np.array([complex(x, y) for x, y in f["vertices"]])
        assert np.allclose(z, zj, atol=1e-8)
    root = ET.parse(tmp_path / "a.svg").getroot()
    strokes = [p.get("stroke") for p in root.findall(f"{SVG_NS}path")]
    assert len(set(strokes)) == 3  # colour ramp over t


def test_png_and_diagnostics(tmp_path, capsys):
    import matplotlib.image as mpimg

    code, text, _ = _run(capsys, "--n", 48, "--frames", 3, "--out", tmp_path / "a.png", "--plot", tmp_path / "d.png")
    assert code == 0
    img = mpimg.imread(tmp_path / "a.png")
    assert img.shape[:2] == (800, 800)
    rgb = img[..., :3]
    blue = (rgb[..., 2] > 0.6) & (rgb[..., 0] < 0.4)
    red = (rgb[..., 0] > 0.6) & (rgb[..., 2] < 0.4)
    assert blue.sum() > 200 and red.sum() > 200  # t = 0 blue, t = 1 red
    diag = mpimg.imread(tmp_path / "d.png")
    assert diag.shape[0] > 300 and np.ptp(diag[..., :3]) > 0.5
    assert "diagnostics in" in text
    assert not list(tmp_path.glob(".*.tmp"))  # no temp files left


def test_tiling_region_fit(tmp_path, capsys):
    out = tmp_path / "r.json"
    code, _, _ = _run(capsys, "--source", "fish", "--target", "bird", "--n", 48, "--frames", 2,
                      "--p", 7, "--q", 3, "--symmetry", "rotation", "--out", out)
    assert code == 0
    centre, radius = motif_placement(7, 3, "rotation")
    for f in _json(out)["frames"]:
        z = np.array([complex(x, y) for x, y in f["vertices"]])
        assert disc.dist(centre, z).max() <= FILL * radius + 1e-9


def test_network_from_svg(tmp_path, capsys):
    out = tmp_path / "n.json"
    svg = DATA / "several_subpaths.svg"
    code, text, _ = _run(capsys, "--source", svg, "--target", svg, "--n", 32, "--frames", 2, "--pairing", "nearest", "--out", out)
    assert code == 0
    frames = _json(out)["frames"]
    assert len(frames) == 2 * 5 and sorted({f["curve"] for f in frames}) == list(range(5))
    assert "curve 4" in text


@pytest.mark.parametrize(
    "argv, message",
    [
        (("--source", "dragon"), r"source 'dragon': unknown shape.*built-in shapes: circle"),
        (("--target", DATA / "open_path.svg"), r"open_path\.svg: path 1 is open"),
        (("--target", DATA / "not_svg.svg"), r"not_svg\.svg: not a readable SVG"),
        (("--target", DATA / "no_closed_path.svg"), r"no_closed_path\.svg: no closed path"),
        (("--target", DATA / "missing.svg"), r"missing\.svg: no such SVG file"),
        (("--n", 2), r"--n must be >= 3"),
        (("--p", 4, "--q", 4), r"not a hyperbolic tiling"),
    ],
)
def test_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, argv, message):
    import re

    out = tmp_path / "keep.json"
    out.write_text("previous contents")
    code, text, err = _run(capsys, *argv, "--n", 32, "--out", out) if "--n" not in argv else _run(capsys, *argv, "--out", out)
    assert code == 2
    assert re.search(message, err), err
    assert err.startswith("tiler: error: ") and err.count("\n") == 1
    assert out.read_text() == "previous contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.json"]


def test_bad_output_names(tmp_path, capsys):
    code, _, err = _run(capsys, "--out", tmp_path / "x.gif")
    assert code == 2 and "unknown format .gif" in err
    code, _, err = _run(capsys, "--out", tmp_path / "nodir" / "x.svg")
    assert code == 2 and "does not exist" in err
    code, _, err = _run(capsys, "--out", tmp_path / "x.svg", "--plot", tmp_path / "d.svg")
    assert code == 2 and "--plot" in err
    assert list(tmp_path.iterdir()) == []


def test_shapes_command(capsys):
    assert main(["shapes"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].split()[:2] == ["name", "vertices"]
    rows = {line.split()[0]: line for line in lines[1:]}
    assert set(rows) == set(shapes.names())
    assert rows["star"].split()[1] == "10"
    assert shapes.describe("bat") in rows["bat"]


@pytest.mark.parametrize("symmetry", ["tile", "kaleidoscope"])
def test_motif_pair_places_motifs_in_their_region(symmetry):
    from core.correspond import signed_area

    src, tgt = motif_pair("wolf", "heart", n=80, p=5, q=4, symmetry=symmetry)
    centre, radius = motif_placement(5, 4, symmetry)
    for z in (*src, *tgt):
        assert z.shape == (80,) and signed_area(z) > 0
        r = disc.dist(centre, z)
        assert r.max() <= FILL * radius + 1e-9
        assert r.max() >= FILL * radius - 0.02  # the farthest point sits on the circle (to the resampling)
    # without a tiling: the shapes' default size about 0
    (free,), _ = motif_pair("wolf", "heart", n=80)
    assert disc.dist(0, free).max() == pytest.approx(shapes.DEFAULT_RADIUS, abs=0.05)

"""``tiler still``: PNG and SVG output of one frame, the same picture in both, clean failures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tiler.cli import main

pytestmark = pytest.mark.gl

SMALL = ["still", "--size", "160x160", "--n", "96"]


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def outputs(tmp_path_factory, gl_context):
    """One PNG and one SVG of the same scene (made once for the module)."""
    folder = tmp_path_factory.mktemp("still")
    png, svg = folder / "frame.png", folder / "frame.svg"
    args = [*SMALL, "--p", "5", "--q", "4", "--t", "0.3"]
    assert main([*args, "--out", str(png)]) == 0
    assert main([*args, "--out", str(svg)]) == 0
    return png, svg


def test_png_is_an_opaque_image_of_the_requested_size(outputs):
    import imageio.v3 as iio

    from tiler.render.style import Style

    img = iio.imread(outputs[0])
    assert img.shape == (160, 160, 4) and img.dtype == np.uint8
    assert np.all(img[..., 3] == 255)
    style = Style()
    # corners lie outside the disc: background; many tiles: several palette colours present
    bg = np.round(255 * np.array(style.background[:3])).astype(int)
    assert np.all(np.abs(img[0, 0, :3].astype(int) - bg) <= 1)
    palette = np.round(255 * np.array([c[:3] for c in style.palette])).astype(int)
    present = [np.mean(np.all(np.abs(img[..., :3].astype(int) - c) <= 2, axis=-1)) for c in palette]
    assert sum(f > 0.002 for f in present) >= 2


def _svg_fills(path: Path):
    """(fill colour, list of polygons in pixel coordinates) for every filled motif path."""
    import svgelements as se

    svg = se.SVG.parse(str(path))
    fills = []
    for el in svg.elements():
        if isinstance(el, se.Path) and el.fill is not None and el.fill.value is not None and el.values.get("id") != "outlines":
            polys = []
            for sub in el.as_subpaths():
                pts = [complex(s.end.x, s.end.y) for s in se.Path(sub) if getattr(s, "end", None) is not None]
                if len(pts) >= 3:
                    polys.append(np.array(pts))
            if polys:
                fills.append((el.fill.hex, polys))
    return fills


def test_svg_is_the_same_frame_as_the_png(outputs):
    """Pixels well inside each large SVG fill polygon have that fill's colour in the PNG."""
    import imageio.v3 as iio

    from tiler.render.fill import contains

    img = iio.imread(outputs[0])
    fills = _svg_fills(outputs[1])
    assert len(fills) > 20
    checked = 0
    ys, xs = np.mgrid[0:160, 0:160]
    centres = (xs + 0.5) + 1j * (ys + 0.5)
    for color, polys in sorted(fills, key=lambda f: -np.ptp(f[1][0].real))[:12]:
        poly = polys[0]
        inside = contains(poly, centres.ravel()).reshape(160, 160)
        # keep pixels at least 3 px from the polygon's vertices (clear of outline and AA)
        far = np.min(np.abs(centres.ravel()[:, None] - poly[None, :]), axis=1).reshape(160, 160) > 3.0
        sel = inside & far
        if sel.sum() < 5:
            continue
        want = np.array([int(color[i : i + 2], 16) for i in (1, 3, 5)])
        got = img[sel][:, :3].astype(int)
        assert np.mean(np.all(np.abs(got - want) <= 3, axis=-1)) > 0.97, color
        checked += 1
    assert checked >= 5


def test_svg_has_outlines_with_hyperbolic_widths(outputs):
    import svgelements as se

    svg = se.SVG.parse(str(outputs[1]))
    widths = [el.stroke_width for el in svg.elements() if isinstance(el, se.Path) and el.stroke is not None and el.stroke.value is not None]
    assert len(widths) > 20
    # the central tile's outline is the widest (2 px · (1 − 0) at the centre), far ones thinner
    assert max(widths) == pytest.approx(2.0, abs=1e-6) and min(widths) < 1.5


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--out", "{d}/x.jpg"], "must end in .png or .svg"),
        (["--out", "{d}/missing/x.png"], "does not exist"),
        (["--p", "4", "--q", "4", "--out", "{d}/x.png"], "not a hyperbolic tiling"),
        (["--source", "no-such-shape", "--out", "{d}/x.png"], "no-such-shape"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_no_file(tmp_path, capsys, argv, message):
    argv = [a.format(d=tmp_path) for a in argv]
    code, out, err = _run(capsys, *SMALL, *argv)
    assert code == 2
    assert err.startswith("tiler: error:") and message in err and err.count("\n") == 1
    assert not any(tmp_path.rglob("*.*")), "nothing may be written on failure"


def test_bad_t_is_refused_by_the_parser(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main([*SMALL, "--t", "1.5", "--out", str(tmp_path / "x.png")])
    assert exc.value.code == 2
    assert "t must lie in [0, 1]" in capsys.readouterr().err


def test_failed_svg_write_leaves_nothing_behind(tmp_path, capsys, monkeypatch):
    import tiler.render.svg as svgout

    def boom(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(svgout.os, "replace", boom)
    target = tmp_path / "x.svg"
    code, _, err = _run(capsys, *SMALL, "--out", str(target))
    assert code == 2 and "disk full" in err
    assert list(tmp_path.iterdir()) == []


def test_scene_file_with_flag_override(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text('p = 5\nq = 4\nsource = "heart"\ntarget = "star"\nt = 0.25\n', encoding="utf-8")
    code, out, _ = _run(capsys, *SMALL, "--scene", str(scene), "--q", "5", "--out", str(tmp_path / "a.png"))
    assert code == 0
    assert "{5,5}" in out and "heart -> star" in out and "t = 0.25" in out
    assert (tmp_path / "a.png").is_file()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_bench_render_json_runs(capsys):
    """One frame per row, no matplotlib baseline: the JSON has a row per tiling with sane counts."""
    import json

    code, out, _ = _run(capsys, "bench", "render", "--json", "--frames", "1", "--no-baseline")
    assert code == 0
    res = json.loads(out)
    assert [(r["p"], r["q"]) for r in res["rows"]] == [(7, 3), (6, 4)]
    for r in res["rows"]:
        assert 0 < r["drawn"] <= r["tiles"] and r["vertices"] == 512
        assert all(r[f"{k}_fps"] > 0 for k in ("default", "outlines", "edges", "msaa4", "new_motif"))
        assert r["samples"] == min(4, res["info"]["max_samples"])

"""``tiler still --out x.pdf``: the SVG frame as one vector PDF page, read back with pypdf."""

from __future__ import annotations

import re
import sys

import pytest

from tiler.cli import main

pypdf = pytest.importorskip("pypdf")
pytest.importorskip("cairosvg")


def test_pdf_page_has_the_image_size_and_draws_the_tiling(tmp_path, capsys) -> None:
    out = tmp_path / "poster.pdf"
    svg = tmp_path / "poster.svg"
    args = ["still", "--size", "320x200", "--n", "64", "--p", "5", "--q", "4"]
    assert main([*args, "--out", str(out)]) == 0
    assert main([*args, "--out", str(svg)]) == 0
    capsys.readouterr()
    reader = pypdf.PdfReader(out)
    assert len(reader.pages) == 1
    page = reader.pages[0]
    assert (float(page.mediabox.width), float(page.mediabox.height)) == pytest.approx((240.0, 150.0))  # 0.75 pt/px
    ops = page.get_contents().get_data().decode("latin-1")
    # every fill colour of the SVG is a fill colour of the PDF (cairo writes "r g b rg")
    pdf_fills = {tuple(round(float(v) * 255) for v in m) for m in re.findall(r"([\d.]+) ([\d.]+) ([\d.]+) rg", ops)}
    svg_fills = {tuple(int(h[i : i + 2], 16) for i in (0, 2, 4)) for h in re.findall(r'fill="#([0-9a-f]{6})"', svg.read_text())}
    assert len(svg_fills) >= 4
    for c in svg_fills:
        assert any(max(abs(a - b) for a, b in zip(c, d)) <= 1 for d in pdf_fills), c
    # and it draws the curves: a subpath (m) for each SVG path, many segments (l, c)
    tokens = ops.split()
    assert tokens.count("m") >= svg.read_text().count("<path")
    assert tokens.count("l") + tokens.count("c") > 500


def test_pdf_without_cairosvg_is_one_line_naming_the_extra(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "cairosvg", None)  # import cairosvg raises ImportError
    out = tmp_path / "x.pdf"
    assert main(["still", "--size", "64x64", "--n", "32", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "hyperblend-tiler[pdf]" in err and err.startswith("tiler: error:")
    assert list(tmp_path.iterdir()) == []  # nothing under the name, no temporary beside it

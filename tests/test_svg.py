"""SVG import: transforms applied, every closed subpath a curve, bad files rejected by name."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from core import load_svg
from core.svg import parse_svg

DATA = Path(__file__).parent / "data"


def _box(c: np.ndarray) -> tuple[float, float, float, float]:
    """Bounding box in SVG user coordinates (y down) of a curve returned with y up."""
    return c.real.min(), c.real.max(), -c.imag.max(), -c.imag.min()


def test_nested_group_transforms_are_applied():
    rect, circle = load_svg(DATA / "nested_groups.svg")
    # rect 10x20, scale(2) inside translate(100,50): corners (100,50)..(120,90)
    assert np.allclose(_box(rect), (100.0, 120.0, 50.0, 90.0), atol=1e-9)
    # circle r=10 scaled by 1.5 about its centre, moved to (300,300): every sample at distance 15
    assert np.allclose(np.abs(circle - complex(300, -300)), 15.0, atol=1e-9)


def test_curves_come_back_with_y_up():
    rect, circle = load_svg(DATA / "nested_groups.svg")
    # SVG y grows downward; a counterclockwise-on-screen drawing must keep its look, so y is negated
    assert rect.imag.max() == pytest.approx(-50.0)


def test_several_subpaths_make_a_network():
    curves = load_svg(DATA / "several_subpaths.svg")
    assert len(curves) == 5  # three subpaths of one path, a polygon, an ellipse
    t1, t2, drop, tri, ell = curves
    assert np.allclose(_box(t1), (10, 30, 10, 30), atol=1e-9)
    assert np.allclose(_box(t2), (60, 80, 10, 30), atol=1e-9)
    # the cubic drop reaches x = 50 + 0.75 * 20 at its widest (Bezier at t = 1/2)
    assert np.allclose(_box(drop), (35, 65, 60, 90), atol=1e-6)
    assert np.allclose(_box(tri), (5, 15, 85, 95), atol=1e-9)
    # ellipse samples satisfy its equation exactly (arcs sampled on the curve, not approximated)
    x, y = ell.real - 80, -ell.imag - 80
    assert np.allclose((x / 10) ** 2 + (y / 5) ** 2, 1.0, atol=1e-9)


def test_dense_sampling_gives_the_drawn_area():
    *_, ell = load_svg(DATA / "several_subpaths.svg")
    area = 0.5 * abs(np.sum(np.imag(np.conj(ell) * np.roll(ell, -1))))
    assert area == pytest.approx(np.pi * 10 * 5, rel=1e-5)
    assert ell[0] != ell[-1]  # no closing duplicate


def test_open_path_rejected_naming_file_and_index():
    with pytest.raises(ValueError, match=r"open_path\.svg: path 1 is open"):
        load_svg(DATA / "open_path.svg")


def test_open_path_closed_on_request():
    curves = load_svg(DATA / "open_path.svg", close_open=True)
    assert len(curves) == 2
    assert np.allclose(_box(curves[1]), (50, 70, 50, 70), atol=1e-9)


def test_no_closed_path():
    with pytest.raises(ValueError, match=r"no_closed_path\.svg: no closed path"):
        load_svg(DATA / "no_closed_path.svg")


def test_not_svg_and_missing_file():
    with pytest.raises(ValueError, match=r"not_svg\.svg: not a readable SVG"):
        load_svg(DATA / "not_svg.svg")
    with pytest.raises(ValueError, match=r"missing\.svg: no such SVG file"):
        load_svg(DATA / "missing.svg")


def test_path_closed_without_z_counts_as_closed_and_degenerate_rejected():
    text = '<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L10 0 L10 10 L0 0"/></svg>'
    (curve,) = parse_svg(io.StringIO(text))
    assert curve.size > 3
    flat = '<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L10 0 L0 0 Z"/></svg>'
    with pytest.raises(ValueError, match="path 0 is degenerate"):
        parse_svg(io.StringIO(flat), label="flat.svg")

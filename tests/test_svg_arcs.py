"""Exact vector output: the SVG's tiling edges and disc rim are circle arcs on the tiling's geodesics."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import tiler
from core import disc, regular
from tiler.render.lod import disc_geometry
from tiler.render.style import Style
from tiler.render.svg import svg_frame
from tiler.render.svg_arcs import arc_commands

NS = "{http://www.w3.org/2000/svg}"
SIZE = (640, 560)
EDGES = Style(fill=False, outlines=False, edges=True, boundary=True, edge_width=6.0, min_tile_px=0.5)


def svg_arc_points(x0, y0, r, large, sweep, x1, y1, samples=33):
    """Points along an SVG arc (rotation 0, rx = ry = r), by the SVG spec's endpoint-to-centre
    conversion (F.6.5): independent of how the writer found the centre."""
    hx, hy = (x0 - x1) / 2, (y0 - y1) / 2
    rr = max(r, np.hypot(hx, hy))  # the spec scales a too-small radius up
    f = np.sqrt(max(0.0, (rr * rr - hx * hx - hy * hy) / (hx * hx + hy * hy)))
    if large == sweep:
        f = -f
    cxp, cyp = f * hy, -f * hx
    cx, cy = cxp + (x0 + x1) / 2, cyp + (y0 + y1) / 2
    t1 = np.arctan2((hy - cyp) / rr, (hx - cxp) / rr)
    t2 = np.arctan2((-hy - cyp) / rr, (-hx - cxp) / rr)
    dt = t2 - t1
    if sweep and dt < 0:
        dt += 2 * np.pi
    if not sweep and dt > 0:
        dt -= 2 * np.pi
    th = t1 + dt * np.linspace(0, 1, samples)
    return cx + rr * np.cos(th), cy + rr * np.sin(th)


def parse(d: str):
    """(start, kind, numbers) of a one-segment path ``M x y A ...`` or ``M x y L x y``."""
    m = re.fullmatch(r"M([-\d.]+) ([-\d.]+)([AL])([-\d. ]+)", d)
    assert m, d
    return float(m.group(1)), float(m.group(2)), m.group(3), [float(v) for v in m.group(4).split()]


def to_disc(x, y, size=SIZE, margin=EDGES.margin_px):
    radius, (cx, cy) = disc_geometry(size, margin)
    return (np.asarray(x) - cx) / radius - 1j * (np.asarray(y) - cy) / radius


def circle_through(z1: complex, z2: complex, z3: complex) -> tuple[complex, float]:
    """The circle through three points (the circumcentre formula)."""
    a, b, c = z1, z2, z3
    d = 2 * (a.real * (b.imag - c.imag) + b.real * (c.imag - a.imag) + c.real * (a.imag - b.imag))
    ux = (abs(a) ** 2 * (b.imag - c.imag) + abs(b) ** 2 * (c.imag - a.imag) + abs(c) ** 2 * (a.imag - b.imag)) / d
    uy = (abs(a) ** 2 * (c.real - b.real) + abs(b) ** 2 * (a.real - c.real) + abs(c) ** 2 * (b.real - a.real)) / d
    centre = complex(ux, uy)
    return centre, abs(a - centre)


def edge_group(svg: str) -> list[ET.Element]:
    root = ET.fromstring(svg)
    (group,) = [g for g in root.iter(f"{NS}g") if g.get("id") == "edges"]
    return list(group)


def vertices_of(tiles, view) -> np.ndarray:
    """Every vertex of every tile, under the view."""
    p, q = tiles.p, tiles.q
    v = np.array([regular.vertex(p, q, k) for k in range(p)])
    m = np.einsum("ij,njk->nik", view, tiles.matrices)
    return np.concatenate([disc.mobius(m[i], v) for i in range(len(m))])


@pytest.mark.parametrize("p,q,shift,angle", [(7, 3, 0.0, 0.0), (4, 5, 0.55, 0.4), (3, 7, 0.9, -1.1), (6, 4, 1.8, 2.0)])
def test_every_edge_arc_lies_on_the_geodesic_through_its_ends(p, q, shift, angle) -> None:
    view = disc.translation_matrix(shift) @ disc.rotation_matrix(angle)
    tiles = tiler.tiles(p, q, radius=2.5, view=view)
    svg = svg_frame([0.2 * np.exp(2j * np.pi * np.arange(8) / 8)], tiles, size=SIZE, view=view, style=EDGES)
    paths = edge_group(svg)
    assert len(paths) > 10
    corners = vertices_of(tiles, view)
    arcs = 0
    for el in paths:
        x0, y0, kind, rest = parse(el.get("d"))
        if kind == "L":
            x1, y1 = rest
            xs, ys = np.linspace(x0, x1, 33), np.linspace(y0, y1, 33)
        else:
            r, ry, rot, large, sweep, x1, y1 = rest
            assert ry == r and rot == 0 and large == 0  # a geodesic arc inside the disc is a minor arc
            xs, ys = svg_arc_points(x0, y0, r, int(large), int(sweep), x1, y1)
            arcs += 1
        z = to_disc(xs, ys)
        a, b = complex(z[0]), complex(z[-1])
        # both ends are vertices of the tiling
        assert np.abs(corners - a).min() < 1e-6 and np.abs(corners - b).min() < 1e-6
        # on the analytic geodesic: the circle through a, b and a's inverse point 1/conj(a)
        # (or the diameter through a and b), to 1e-6 in disc units
        if abs((np.conj(a) * b).imag) < 1e-9:
            assert np.abs((np.conj(a) * z).imag).max() < 1e-6
        else:
            c, rho = circle_through(a, b, 1 / np.conj(a))
            assert np.abs(np.abs(z - c) - rho).max() < 1e-6
            assert abs(abs(c) ** 2 - rho**2 - 1) < 1e-6  # orthogonal to the rim
        # the right part of the circle: inside the disc, through the hyperbolic midpoint
        assert np.abs(z).max() < 1 + 1e-9
        mid = complex(disc.geodesic(a, b, 0.5))
        assert np.abs(z - mid).min() <= np.abs(np.diff(z)).max()  # within one sample step of the arc
        # its stroke width is that of a hyperbolic-width line at its midpoint
        w = EDGES.edge_width * (1 - abs(mid) ** 2)
        assert float(el.get("stroke-width")) == pytest.approx(max(w, 1.0), rel=1e-5)
    assert arcs > 10


def test_a_diameter_is_a_straight_line_and_the_rim_is_two_arcs() -> None:
    m = regular.edge_midpoint(5, 4, 0)
    view = disc.inverse(disc.translation(m))  # the edge's midpoint goes to the centre
    assert abs(complex(disc.mobius(view, m))) < 1e-12
    tiles = tiler.tiles(5, 4, radius=1.5, view=view)
    svg = svg_frame([0.1 * np.exp(2j * np.pi * np.arange(8) / 8)], tiles, size=SIZE, view=view, style=EDGES)
    kinds = [parse(el.get("d"))[2] for el in edge_group(svg)]
    assert kinds.count("L") >= 1 and kinds.count("A") > 10
    rim = next(el for el in ET.fromstring(svg).iter(f"{NS}path") if el.get("id") == "boundary")
    nums = [float(v) for v in re.findall(r"[-\d.]+", rim.get("d"))]
    radius, (cx, cy) = disc_geometry(SIZE, EDGES.margin_px)
    x0, y0 = nums[0], nums[1]
    for k in range(2):
        r, _, _, large, sweep, x1, y1 = nums[2 + 7 * k : 2 + 7 * k + 7]
        xs, ys = svg_arc_points(x0, y0, r, int(large), int(sweep), x1, y1)
        assert np.abs(np.hypot(xs - cx, ys - cy) - radius).max() < 1e-6
        x0, y0 = x1, y1
    assert (x0, y0) == (nums[0], nums[1])


def test_arcs_off_gives_the_polylines_for_models_without_circles() -> None:
    tiles = tiler.tiles(7, 3, radius=1.5)
    svg = svg_frame([0.1 * np.exp(2j * np.pi * np.arange(8) / 8)], tiles, size=SIZE, style=EDGES, arcs=False)
    ds = [el.get("d") for el in edge_group(svg)]
    assert ds and not any("A" in d for d in ds) and all(len(d.split()) > 4 for d in ds)
    assert 'id="boundary"' not in svg and "<circle" in svg


def test_arc_commands_flip_sweep_with_direction() -> None:
    a, b = np.array([0.3 + 0.1j]), np.array([-0.2 + 0.5j])
    fwd, back = arc_commands(a, b, 100.0, (200.0, 200.0))[0], arc_commands(b, a, 100.0, (200.0, 200.0))[0]
    assert parse(fwd)[3][4] != parse(back)[3][4]  # the sweep flag

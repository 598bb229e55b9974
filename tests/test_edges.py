"""Tile edges: geodesic polylines within a pixel of the true arcs, each edge once."""

from __future__ import annotations

import numpy as np
import pytest

from core import disc
from core.regular import vertex
from tiler.group.edges import edges
from tiler.group.tiles import tiles


def _vertex_pairs(t) -> set:
    v = np.array([vertex(t.p, t.q, k) for k in range(t.p)])
    vert = (t.a[:, None] * v + t.b[:, None]) / (np.conj(t.b)[:, None] * v + np.conj(t.a)[:, None])
    keys = np.round(vert * 1e7)
    out = set()
    for row in keys:
        for k in range(t.p):
            u, w = complex(row[k]), complex(row[(k + 1) % t.p])
            out.add((u, w) if (u.real, u.imag) < (w.real, w.imag) else (w, u))
    return out


@pytest.mark.parametrize("p,q,pixel", [(7, 3, 1 / 512), (5, 4, 1 / 2048), (3, 7, 1 / 300)])
def test_edges_are_geodesics_within_a_pixel_and_each_drawn_once(p, q, pixel):
    V = disc.inverse(disc.translation(0.3 + 0.2j))
    t = tiles(p, q, radius=3.0, view=V)
    e = edges(t, pixel, frame="view")
    lines = e.polylines()
    assert len(lines) == len(_vertex_pairs(t))
    ends = set()
    worst = 0.0
    for pts in lines:
        assert len(pts) >= 2 and np.all(np.abs(pts) < 1)
        u, w = pts[0], pts[-1]
        ends.add((round(u.real * 1e6), round(u.imag * 1e6)))
        # the samples lie on the geodesic segment from u to w (triangle inequality is tight) ...
        slack = disc.dist(u, pts) + disc.dist(pts, w) - disc.dist(u, w)
        assert slack.max() < 1e-9
        # ... and every chord stays within pixel of the arc: compare the arc between consecutive
        # samples with the chord
        for z0, z1 in zip(pts[:-1], pts[1:]):
            sub = disc.geodesic(z0, z1, np.linspace(0, 1, 9))
            d = z1 - z0
            off = np.abs(((sub - z0) * np.conj(d)).imag) / max(abs(d), 1e-300)
            worst = max(worst, off.max())
    assert worst < pixel
    # the endpoints are tile vertices (after the view)
    v = np.array([vertex(p, q, k) for k in range(p)])
    vert = disc.mobius(V, (t.a[:, None] * v + t.b[:, None]) / (np.conj(t.b)[:, None] * v + np.conj(t.a)[:, None]))
    verts = set(zip(np.round(vert.real.ravel() * 1e6).astype(int), np.round(vert.imag.ravel() * 1e6).astype(int)))
    assert ends <= verts


def test_edges_tiling_frame_is_the_view_frame_mapped_back():
    V = disc.inverse(disc.translation(-0.4j)) @ disc.rotation_matrix(0.7)
    t = tiles(7, 3, radius=2.5, view=V)
    a = edges(t, 1 / 256)
    b = edges(t, 1 / 256, frame="view")
    assert np.array_equal(a.starts, b.starts)
    assert np.allclose(disc.mobius(V, a.points), b.points, atol=1e-12)
    with pytest.raises(ValueError, match="pixel_size"):
        edges(t, 0)

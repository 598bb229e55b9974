"""The {p,q} vertices and edges ring by ring (tiler.group.anchors) against a brute-force listing.

The expectation: every tile's vertices and edge midpoints computed straight from the tiles'
matrices (tiler.tiles), made unique by rounding, a method that shares nothing with the sector
program's normalisation and grid de-duplication.
"""

from __future__ import annotations

import numpy as np
import pytest

import tiler
from core.disc import mobius_rows
from core.regular import edge_midpoint, vertex
from tiler.group.anchors import anchor_program, assemble, first_copies
from tiler.group.rings import program
from tiler.group.wythoff import _tri


def _unique(z, tol=1e-7):
    keys = np.round(z.real / tol) + 1j * np.round(z.imag / tol)
    _, first = np.unique(keys, return_index=True)
    return z[np.sort(first)]


def _brute(p, q, n_tiles, kind):
    t = tiler.tiles(p, q, max_tiles=n_tiles)
    k = np.arange(p)
    local = np.array([vertex(p, q, int(j)) for j in k] if kind == "Q" else [edge_midpoint(p, q, int(j)) for j in k])
    return _unique(mobius_rows(t.a[:, None], t.b[:, None], local[None, :]).ravel())


def _same_set(a, b, tol=1e-7):
    d = np.abs(a[:, None] - b[None, :])
    return len(a) == len(b) and bool(np.all(d.min(axis=1) < tol)) and bool(np.all(d.min(axis=0) < tol))


@pytest.mark.parametrize("p,q", [(7, 3), (5, 4), (4, 5), (3, 7)])
@pytest.mark.parametrize("kind", ["Q", "E"])
def test_vertices_and_edges_of_whole_rings_each_once(p, q, kind):
    prog = program(p, q)
    ap = anchor_program(kind, p, q, _tri(p, q).frames[kind])
    n_rings = 4
    prog.ring(n_rings - 1)
    a, b, c, dep = assemble(ap, n_rings)
    want = _brute(p, q, prog.totals[n_rings - 1], kind)
    assert len(_unique(c)) == len(c), "an anchor came out twice"
    assert _same_set(c, want)
    np.testing.assert_allclose(b / np.conj(a), c, atol=1e-12)
    # born in the first ring holding it: a ring-r anchor is not one of rings 0..r-1's tiles'
    for r in range(1, n_rings):
        earlier = _brute(p, q, prog.totals[r - 1], kind)
        born = c[dep == r]
        assert np.min(np.abs(born[:, None] - earlier[None, :]), axis=1).min() > 1e-7


def test_a_cut_ring_keeps_the_anchors_of_the_kept_tiles_only():
    p, q, n = 7, 3, 200
    t = tiler.tiles(p, q, max_tiles=n)
    face = tiler.tiling("t{7,3}", max_tiles=n)
    tri_kind = [k.name for k in face.kinds].index("triangle")
    verts = face.centers[face.kind == tri_kind]  # the triangles sit at the vertices
    corners = _unique(mobius_rows(t.a[:, None], t.b[:, None], np.array([vertex(p, q, j) for j in range(p)])[None, :]).ravel())
    d = np.abs(verts[:, None] - corners[None, :]).min(axis=1)
    assert np.all(d < 1e-9), "a vertex of no kept tile"
    # every vertex of the tiles before the cut ring is there
    inner = t.depth < t.depth.max()
    ic = _unique(mobius_rows(t.a[inner, None], t.b[inner, None], np.array([vertex(p, q, j) for j in range(p)])[None, :]).ravel())
    assert np.all(np.abs(ic[:, None] - verts[None, :]).min(axis=1) < 1e-9)


def test_first_copies_keeps_the_first_of_each_point_near_the_rim():
    from core.disc import dist, translation

    rng = np.random.default_rng(3)
    # well-separated points out to distance 14 (|z| within 1e-6 of the rim), as maps g = T(z)
    d = rng.uniform(0, 14, 400)
    z = np.tanh(d / 2) * np.exp(1j * rng.uniform(0, 2 * np.pi, 400))
    dd = dist(z[:, None], z[None, :]) + np.eye(len(z)) * 99
    z = z[np.triu(dd < 0.2).sum(axis=0) == 0]  # keep a subset at least 0.2 apart
    g = np.array([translation(w) for w in z])
    a, b = g[:, 0, 0], g[:, 0, 1]
    # the same points from other maps: rotated about themselves (g · R(θ)), and with rounding noise
    th = np.exp(0.5j * rng.uniform(0, 2 * np.pi, len(z)))
    reps_a = np.concatenate([a, a * th, a * (1 + 1e-15)])
    reps_b = np.concatenate([b, b * np.conj(th), b])
    keep = first_copies(2 * reps_a * reps_b, 0.2)
    assert np.array_equal(np.flatnonzero(keep), np.arange(len(z)))


@pytest.mark.parametrize("p,q,n_rings", [(7, 3, 9), (5, 4, 6), (3, 7, 11), (8, 8, 3)])
def test_deep_rings_satisfy_euler(p, q, n_rings):
    # whole rings of tiles form a topological disc: V - E + F = 1 (an invariant no de-duplication
    # error survives: a vertex or edge kept twice, or lost, breaks it), and every edge has 2 vertices
    prog = program(p, q)
    prog.ring(n_rings - 1)
    F = prog.totals[n_rings - 1]
    tri = _tri(p, q)
    V = len(assemble(anchor_program("Q", p, q, tri.frames["Q"]), n_rings)[0])
    E = len(assemble(anchor_program("E", p, q, tri.frames["E"]), n_rings)[0])
    assert V - E + F == 1, (V, E, F)

"""Uniform tilings of (p, q, m) triangle groups (m ≠ 2) against independent geometry.

The expectations do not come from the module: the triangle's corners from the hyperbolic law of
cosines for angles, face centres from a slow breadth-first walk of the reflection group (triangles
reflected across their sides), vertex configurations from the Wythoff-construction formulas
(w at Q: (p.m)^q; t: q.2p.m.2p; r: (p.q)^m; rr: p.2m.q.2m; tr: 2p.2q.2m) walked from the
generated edges, one edge length, and the dual's vertices at the face centres.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tiler
from tiler.group.wythoff import parse_tiling, parse_triangle


def _hdist(u, v):
    u, v = np.asarray(u, complex), np.asarray(v, complex)
    return 2 * np.arcsinh(np.abs(u - v) / np.sqrt((1 - np.abs(u) ** 2) * (1 - np.abs(v) ** 2)))


def _triangle(p, q, m):
    a, b, c = math.pi / p, math.pi / q, math.pi / m
    PQ = math.acosh((math.cos(c) + math.cos(a) * math.cos(b)) / (math.sin(a) * math.sin(b)))
    PE = math.acosh((math.cos(b) + math.cos(a) * math.cos(c)) / (math.sin(a) * math.sin(c)))
    return 0j, complex(math.tanh(PQ / 2)), math.tanh(PE / 2) * complex(math.cos(a), math.sin(a))


def _reflection(a, b):
    def to(z, c):
        return (z - c) / (1 - np.conj(c) * z)

    def back(z, c):
        return (z + c) / (1 + np.conj(c) * z)

    d = to(b, a)
    u = d / abs(d)
    return lambda z: back(u * u * np.conj(to(z, a)), a)


def _walk(p, q, m, radius):
    P, Q, E = _triangle(p, q, m)
    frontier = [np.array([P, Q, E, (P + Q + E) / 3])]
    seen, out = set(), []
    while frontier:
        nxt = []
        for pts in frontier:
            key = (round(pts[3].real, 7), round(pts[3].imag, 7))
            if key in seen or _hdist(0, pts[3]) > radius:
                continue
            seen.add(key)
            out.append(pts)
            for i, j in ((0, 1), (1, 2), (0, 2)):
                nxt.append(_reflection(pts[i], pts[j])(pts))
        frontier = nxt
    return out


def _unique(z, tol=1e-7):
    z = np.asarray(z, complex).ravel()
    keys = np.round(z.real / tol) + 1j * np.round(z.imag / tol)
    _, first = np.unique(keys, return_index=True)
    return z[np.sort(first)]


def _matches(a, b, tol=1e-7):
    return len(a) == 0 or bool(np.all(np.min(np.abs(a[:, None] - b[None, :]), axis=1) < tol))


def _configs(p, q, m):
    return {
        f"({p},{q},{m})": [str(p), str(m)] * q,
        f"t({p},{q},{m})": [str(q), str(2 * p), str(m), str(2 * p)],
        f"r({p},{q},{m})": [str(p), str(q)] * m,
        f"rr({p},{q},{m})": [str(p), str(2 * m), str(q), str(2 * m)],
        f"tr({p},{q},{m})": [str(2 * p), str(2 * q), str(2 * m)],
    }


CASES = [((7, 3, 3), name) for name in _configs(7, 3, 3)]
CASES += [((4, 4, 3), f"{f}(4,4,3)") for f in ("t", "rr", "tr")] + [((3, 4, 4), f"{f}(3,4,4)") for f in ("", "t")]


def _same_cycle(a, b):
    rots = [b[i:] + b[:i] for i in range(len(b))]
    return len(a) == len(b) and (list(a) in rots or list(a) in [list(reversed(r)) for r in rots])


def _face_sizes(u, v):
    """Vertex -> the sides of the faces around it, walked along the edges (as test_wythoff does)."""
    pts = _unique(np.concatenate([u, v]), tol=1e-8)
    keys = {(round(z.real, 7), round(z.imag, 7)): i for i, z in enumerate(pts)}
    iu = [keys[(round(z.real, 7), round(z.imag, 7))] for z in u]
    iv = [keys[(round(z.real, 7), round(z.imag, 7))] for z in v]
    nb = {i: [] for i in range(len(pts))}
    for a, b in zip(iu, iv):
        nb[a].append(b)
        nb[b].append(a)
    order = {a: sorted(ns, key=lambda b, a=a: np.angle((pts[b] - pts[a]) / (1 - np.conj(pts[a]) * pts[b])))
             for a, ns in nb.items()}

    def sizes(a):
        out = []
        for b in order[a]:
            prev, cur, n = a, b, 1
            while cur != a and n < 100:
                ns = order[cur]
                prev, cur, n = cur, ns[(ns.index(prev) - 1) % len(ns)], n + 1
            out.append(n)
        return out

    return pts, sizes


@pytest.mark.parametrize("group,name", CASES)
def test_faces_vertices_and_edges_of_triangle_group_tilings(group, name):
    p, q, m = group
    t = tiler.tiling(name, radius=2.6)
    # faces of each kind at the walk's images of the kind's corner (P, Q or E)
    walk = _walk(p, q, m, 2.6 + 3.0)
    idx = {"P": 0, "Q": 1, "E": 2}
    for k, kind in enumerate(t.kinds):
        want = _unique([pts[idx[kind.anchor]] for pts in walk])
        want = want[_hdist(0, want) <= 2.6]
        got = t.centers[t.kind == k]
        assert len(got) == len(want) and _matches(got, want) and _matches(want, got), (name, kind.name)
    assert len(_unique(t.centers)) == len(t)
    # vertex configuration from the edges (out far enough that the faces about the central
    # vertices close), edges once and of one length
    e = tiler.tiling(name, radius=0.5 + 2 * max(k.circumradius for k in t.kinds)).edges()
    np.testing.assert_allclose(_hdist(e.u, e.v), t.edge_length, rtol=1e-9)
    assert len(_unique((e.u + e.v) / 2, tol=1e-9)) == len(e)
    pts, sizes = _face_sizes(e.u, e.v)
    d = _hdist(0, pts)
    for a in np.flatnonzero(d < d.min() + 0.3):
        assert _same_cycle([str(s) for s in sizes(a)], _configs(p, q, m)[name]), (name, sizes(a))
    assert _same_cycle(t.vertex_config.split("."), _configs(p, q, m)[name])


@pytest.mark.parametrize("name", ["dual t(7,3,3)", "dual rr(4,4,3)", "dual tr(3,4,4)"])
def test_triangle_group_duals_sit_on_the_vertices_and_face_centres(name):
    dual = tiler.tiling(name, radius=1.8)
    primal = tiler.tiling(name[5:], radius=4.5)
    verts = _unique(np.concatenate([primal.edges().u, primal.edges().v]))
    assert _matches(dual.centers, verts) and len(dual) == np.count_nonzero(_hdist(0, verts) <= 1.8)
    for poly in dual.polygons():
        assert _matches(poly, primal.centers, tol=1e-8)
    e = dual.edges()
    assert np.all(np.abs(np.diff(np.sort(_hdist(e.u, e.v)))) >= 0)  # (lengths come in groups)
    for g in range(int(e.group.max()) + 1):
        assert np.ptp(_hdist(e.u, e.v)[e.group == g]) < 1e-9


def test_triangle_group_names_and_refusals():
    assert parse_triangle("t(7,3,3)") == ("t", 7, 3, 3, False)
    assert parse_triangle("dual rr( 4, 4, 3 )") == ("rr", 4, 4, 3, True)
    assert parse_triangle("t{7,3}") is None
    # (p,q,2) is the {p,q} family, on its fast path
    assert tiler.tiling("t(7,3,2)", radius=1.5).name == "t{7,3}"
    assert parse_tiling("t(7,3,2)") == parse_tiling("t{7,3}")
    for bad, match in (("t(3,3,3)", "no hyperbolic"), ("(2,7,3)", "no hyperbolic"), ("sr(7,3,3)", "snub")):
        with pytest.raises(ValueError, match=match):
            tiler.tiling(bad, radius=1)
    with pytest.raises(ValueError, match="max_tiles is for"):
        tiler.tiling("t(7,3,3)", max_tiles=100)
    with pytest.raises(ValueError, match="Python API only"):
        parse_tiling("t(7,3,3)")  # so scenes and the command line refuse it in one line
    # a view selects around its centre
    c = 0.3 - 0.25j
    s = 1 / math.sqrt(1 - abs(c) ** 2)
    V = np.array([[s, -c * s], [-np.conj(c) * s, s]])
    t = tiler.tiling("rr(7,3,3)", radius=1.5, view=V)
    big = tiler.tiling("rr(7,3,3)", radius=3.5)
    want = big.centers[_hdist(c, big.centers) <= 1.5]
    assert len(t) == len(want) and _matches(t.centers, want)

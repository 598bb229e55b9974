"""Uniform tilings by Wythoff's construction (tiler.group.wythoff) against independent geometry.

The expectations here do not come from the module: face centres from a slow breadth-first walk
of the (2, p, q) reflection group written below (triangles reflected across their sides, from
textbook formulas for the triangle), vertex configurations from the standard formulas (t{p,q}:
q.2p.2p, rr{p,q}: p.4.q.4, sr{p,q}: 3.3.p.3.q, ...) measured by walking the faces of the
generated edges, and invariants (one edge length, congruent dual faces, proper colourings).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest

import tiler
from tiler.group.wythoff import parse_tiling, tiling, tiling_names

# --------------------------------------------------------------------------------------------
# an independent (2, p, q) reflection group walk


def _hdist(u, v):
    u, v = np.asarray(u, complex), np.asarray(v, complex)
    return 2 * np.arcsinh(np.abs(u - v) / np.sqrt((1 - np.abs(u) ** 2) * (1 - np.abs(v) ** 2)))


def _triangle(p, q):
    """P, Q, E of the fundamental triangle: cosh PQ = cot(π/p) cot(π/q), cosh PE = cos(π/q)/sin(π/p)."""
    R = math.acosh(1 / (math.tan(math.pi / p) * math.tan(math.pi / q)))
    rho = math.acosh(math.cos(math.pi / q) / math.sin(math.pi / p))
    return 0j, complex(math.tanh(R / 2)), math.tanh(rho / 2) * complex(math.cos(math.pi / p), math.sin(math.pi / p))


def _reflection(a, b):
    """The reflection in the geodesic through a and b, as a function on arrays."""

    def to(z, c):  # translation taking c to 0
        return (z - c) / (1 - np.conj(c) * z)

    def back(z, c):
        return (z + c) / (1 + np.conj(c) * z)

    d = to(b, a)
    u = d / abs(d)

    def f(z):
        return back(u * u * np.conj(to(z, a)), a)

    return f


def _walk(p, q, radius, extra=()):
    """Images of P, Q, E (and of the points ``extra``) under the reflection group, each point
    once, whose triangles lie within ``radius``; also the images' parity (even: rotations)."""
    P, Q, E = _triangle(p, q)
    base = np.array([P, Q, E, (P + Q + E) / 3, *extra])
    seen = {}
    frontier = [(base, 0)]
    out = []
    while frontier:
        nxt = []
        for pts, parity in frontier:
            key = (round(pts[3].real, 7), round(pts[3].imag, 7))
            if key in seen or _hdist(0, pts[3]) > radius:
                continue
            seen[key] = True
            out.append((pts, parity))
            for i, j in ((0, 1), (1, 2), (0, 2)):
                f = _reflection(pts[i], pts[j])
                nxt.append((f(pts), parity ^ 1))
        frontier = nxt
    return out


@lru_cache(maxsize=8)
def _walk_cached(p, q, radius):
    return _walk(p, q, radius)


def _unique(points, tol=1e-7):
    """The distinct points (rounded to a grid of ``tol``; the walk's errors are ~1e-13)."""
    z = np.asarray(points, complex).ravel()
    keys = np.round(z.real / tol) + 1j * np.round(z.imag / tol)
    _, first = np.unique(keys, return_index=True)
    return z[np.sort(first)]


def _matches(a, b, tol=1e-7):
    """Every point of a is within tol of a point of b."""
    if len(a) == 0:
        return True
    return bool(np.all(np.min(np.abs(a[:, None] - b[None, :]), axis=1) < tol))


# --------------------------------------------------------------------------------------------
# the forms


def _forms(p, q):
    return {
        f"{{{p},{q}}}": [str(p)] * q,
        f"t{{{p},{q}}}": [str(q), str(2 * p), str(2 * p)],
        f"r{{{p},{q}}}": [str(p), str(q), str(p), str(q)],
        f"t{{{q},{p}}}": [str(p), str(2 * q), str(2 * q)],
        f"{{{q},{p}}}": [str(q)] * p,
        f"rr{{{p},{q}}}": [str(p), "4", str(q), "4"],
        f"tr{{{p},{q}}}": ["4", str(2 * p), str(2 * q)],
        f"sr{{{p},{q}}}": ["3", "3", str(p), "3", str(q)],
    }


def _same_cycle(a, b):
    n = len(a)
    if n != len(b):
        return False
    rots = [b[i:] + b[:i] for i in range(n)]
    rots += [list(reversed(r)) for r in rots]
    return list(a) in rots


FAMILIES = [(7, 3), (5, 4), (4, 5)]
CASES = [(p, q, name) for p, q in FAMILIES for name in _forms(p, q)]


def _anchor_points(name):
    """The triangle vertex (P, Q or E of the *name's own* frame) each face kind sits at."""
    form, p, q, _ = parse_tiling(name)
    return form, p, q


@pytest.mark.parametrize("p,q,name", CASES)
def test_faces_per_kind_match_a_reflection_walk(p, q, name):
    _, pp, qq = _anchor_points(name)
    R = 2.3
    t = tiling(name, radius=R)
    walk = _walk_cached(pp, qq, R + 1.5)
    idx = {"P": 0, "Q": 1, "E": 2}
    for k, kind in enumerate(t.kinds):
        got = t.centers[t.kind == k]
        if kind.name == "snub triangle":
            continue  # below
        want = _unique([pts[idx[kind.anchor]] for pts, _ in walk])
        want = want[_hdist(0, want) <= R]
        assert len(got) == len(want), (name, kind.name)
        assert _matches(got, want) and _matches(want, got)
    assert len(t) == len(_unique(t.centers)), "a face came out twice"


@pytest.mark.parametrize("p,q", FAMILIES)
def test_snub_triangles_are_the_triangles_of_the_snub_vertices(p, q):
    # the snub's vertices (one per rotation, from the module's Wythoff point) and its edges, then
    # every 3-cycle not centred at a {p,q} vertex is a snub triangle
    name = f"sr{{{p},{q}}}"
    t = tiling(name, radius=1.2)
    e = t.edges()
    w = e.u[np.argmin(np.abs(e.u))]  # some vertex near the centre: a rotation image of w
    walk = _walk(p, q, 1.2 + 2.5, extra=(w,))
    verts = _unique([pts[4] for pts, par in walk if par == 0])  # the rotation group's images of w
    ell = t.edge_length
    D = _hdist(verts[:, None], verts[None, :])
    adj = np.abs(D - ell) < 1e-7
    assert np.all(adj.sum(axis=1)[_hdist(0, verts) < 2.0] == 5), "a snub vertex has degree 5"
    Qs = _unique([pts[1] for pts, _ in walk])
    tris = []
    n = len(verts)
    for i in range(n):
        for j in np.flatnonzero(adj[i]):
            if j <= i:
                continue
            for k in np.flatnonzero(adj[i] & adj[j]):
                if k > j:
                    pts = verts[[i, j, k]]
                    # Euclidean centre is fine for matching: hyperboloid mean
                    s = 1 - np.abs(pts) ** 2
                    x, tt = np.sum(2 * pts / s), np.sum((1 + np.abs(pts) ** 2) / s)
                    nn = math.sqrt(tt * tt - abs(x) ** 2)
                    c = (x / nn) / (1 + tt / nn)
                    if q == 3 and np.min(np.abs(Qs - c)) < 1e-7:
                        continue  # a q-gon of sr{p,3}, not a snub triangle
                    tris.append(c)
    tris = np.array(tris)
    k = [kd.name for kd in t.kinds].index("snub triangle")
    got = t.centers[t.kind == k]
    want = tris[_hdist(0, tris) <= 1.2]
    assert len(got) == len(want) and _matches(got, want)


@pytest.mark.parametrize("p,q", FAMILIES)
def test_dual_faces_are_centred_at_the_vertices(p, q):
    for name in (f"t{{{p},{q}}}", f"rr{{{p},{q}}}", f"tr{{{p},{q}}}"):
        R = 2.0
        dual = tiling("dual " + name, radius=R)
        primal = tiling(name, radius=R + 3)
        verts = _unique(np.concatenate([primal.edges().u, primal.edges().v]))
        verts = verts[_hdist(0, verts) <= R]
        assert len(dual) == len(verts)
        assert _matches(dual.centers, verts)


# --------------------------------------------------------------------------------------------
# vertex configurations, measured by walking faces along the generated edges


def _graph(u, v):
    pts = _unique(np.concatenate([u, v]), tol=1e-8)
    keys = {(round(z.real, 7), round(z.imag, 7)): i for i, z in enumerate(pts)}

    def index(z):
        return np.array([keys[(round(x.real, 7), round(x.imag, 7))] for x in z])

    iu, iv = index(u), index(v)
    nb = {i: [] for i in range(len(pts))}
    for a, b in zip(iu, iv):
        nb[a].append(b)
        nb[b].append(a)

    def direction(a, b):  # the geodesic's direction at a: translate a to 0
        z = (pts[b] - pts[a]) / (1 - np.conj(pts[a]) * pts[b])
        return np.angle(z)

    order = {a: sorted(ns, key=lambda b: direction(a, b)) for a, ns in nb.items()}
    return pts, order


def _face_sizes(pts, order, a):
    """Sides of the faces around vertex a, counterclockwise, by walking each face's boundary."""
    sizes = []
    for b in order[a]:
        prev, cur, n = a, b, 1
        while cur != a and n < 100:
            ns = order[cur]
            nxt = ns[(ns.index(prev) - 1) % len(ns)]  # the next edge clockwise: keep the face on the left
            prev, cur, n = cur, nxt, n + 1
        sizes.append(n)
    return sizes


@pytest.mark.parametrize("p,q,name", CASES)
def test_vertex_configuration_from_the_edges(p, q, name):
    expect = _forms(p, q)[name]
    t = tiling(name, radius=3.0)
    e = t.edges()
    pts, order = _graph(e.u, e.v)
    d = _hdist(0, pts)
    near = np.flatnonzero(d < d.min() + 0.3)
    assert len(near) > 0
    for a in near:
        sizes = [str(s) for s in _face_sizes(pts, order, a)]
        assert _same_cycle(sizes, expect), (name, sizes)
    assert _same_cycle(t.vertex_config.split("."), expect)


@pytest.mark.parametrize("p,q,name", CASES)
def test_edges_once_and_of_one_length(p, q, name):
    t = tiling(name, radius=2.0)
    e = t.edges()
    L = _hdist(e.u, e.v)
    np.testing.assert_allclose(L, t.edge_length, rtol=1e-9)
    mid = (e.u + e.v) / 2
    assert len(_unique(mid, tol=1e-9)) == len(mid), "an edge came out twice"
    # every side of every face is an edge
    for poly in t.polygons()[:60]:
        for x, y in zip(poly, np.roll(poly, -1)):
            d = np.minimum(np.abs(e.u - x) + np.abs(e.v - y), np.abs(e.u - y) + np.abs(e.v - x))
            assert np.min(d) < 1e-8


@pytest.mark.parametrize("name", ["dual t{7,3}", "dual rr{7,3}", "dual sr{7,3}", "dual tr{5,4}", "dual r{4,5}"])
def test_dual_faces_are_congruent_and_their_vertices_are_face_centres(name):
    t = tiling(name, radius=2.0)
    primal = tiling(name[5:], radius=5.0)
    polys = t.polygons()
    ref = np.sort(_hdist(polys[0][:, None], polys[0][None, :]).ravel())
    for poly in polys:
        assert np.allclose(np.sort(_hdist(poly[:, None], poly[None, :]).ravel()), ref, atol=1e-9)
        assert _matches(poly, primal.centers, tol=1e-8)
    # and every primal face centre near the middle is a dual vertex
    allv = np.concatenate(polys)
    inner = primal.centers[_hdist(0, primal.centers) < 1.0]
    assert _matches(inner, allv, tol=1e-8)
    # dual edges join centres of adjacent faces: each dual edge's ends are dual vertices
    e = t.edges()
    assert _matches(e.u[_hdist(0, e.u) < 1.5], allv, tol=1e-8)


def _adjacent_pairs(t):
    polys = t.polygons()
    side = {}
    pairs = []
    for i, poly in enumerate(polys):
        for x, y in zip(poly, np.roll(poly, -1)):
            m = (x + y) / 2
            key = (round(m.real, 7), round(m.imag, 7))
            if key in side:
                pairs.append((side[key], i))
            else:
                side[key] = i
    return np.array(pairs)


@pytest.mark.parametrize("name", ["{7,3}", "t{7,3}", "r{5,4}", "t{4,5}", "rr{7,3}", "tr{5,4}", "sr{7,3}", "sr{5,4}", "dual tr{7,3}"])
def test_colourings_are_proper_where_claimed(name):
    t = tiling(name, radius=3.0)
    assert t.proper
    pairs = _adjacent_pairs(t)
    assert len(pairs) > len(t)  # the faces really touch
    c = t.colors
    assert np.all(c[pairs[:, 0]] != c[pairs[:, 1]])
    assert c.min() >= 0 and c.max() < t.n_colors


def test_min_size_keeps_exactly_the_faces_that_large_on_screen():
    name = "rr{7,3}"
    s = 1 / 200
    big = tiling(name, radius=6.0)
    got = tiling(name, min_size=s)
    # Euclidean radius of the hyperbolic circumdisc about each face's centre
    rho = np.array([k.circumradius for k in big.kinds])[big.kind]
    x, tt = np.tanh(_hdist(0, big.centers) / 2), np.tanh(rho / 2)
    size = (1 - x * x) * tt / (1 - x * x * tt * tt)
    want = big.centers[size >= s]
    assert len(got) == len(want) and _matches(got.centers, want)


def test_view_selects_around_the_view_centre():
    name = "t{7,3}"
    c = 0.35 + 0.2j
    s = 1 / math.sqrt(1 - abs(c) ** 2)
    V = np.array([[s, -c * s], [-np.conj(c) * s, s]])  # maps c to 0
    t = tiling(name, radius=2.0, view=V)
    big = tiling(name, radius=4.5)
    want = big.centers[_hdist(c, big.centers) <= 2.0]
    assert len(t) == len(want) and _matches(t.centers, want)


def test_names():
    assert parse_tiling("t{7,3}") == ("t", 7, 3, False)
    assert parse_tiling("2t{7,3}") == ("t", 3, 7, False)
    assert parse_tiling(" dual  rr{5,4} ") == ("rr", 5, 4, True)
    assert parse_tiling("x7x3o") == parse_tiling("t{7,3}")
    assert parse_tiling("o7x3o") == parse_tiling("r{7,3}")
    assert tiler.tiling("sr{7,3}", radius=1).name == "sr{7,3}"
    names = [n for n, _ in tiling_names(7, 3)]
    assert "dual sr{7,3}" in names and "t{3,7}" in names and len(names) == 16
    for bad in ("t{4,4}", "q{7,3}", "t{7}", "", "t{2,9}"):
        with pytest.raises(ValueError):
            parse_tiling(bad)
    with pytest.raises(ValueError, match="radius, min_size or max_tiles"):
        tiling("t{7,3}")
    with pytest.raises(ValueError, match="radius"):
        tiling("t{7,3}", radius=-1)


def test_max_tiles_takes_the_faces_of_the_nearest_anchors():
    t = tiling("rr{7,3}", max_tiles=50)
    # every face of the 50 nearest {p,q} tiles: one heptagon each, squares on their edges
    kinds = [k.name for k in t.kinds]
    assert np.count_nonzero(t.kind == kinds.index("heptagon")) == 50
    assert len(t) == len(_unique(t.centers))
    assert t.colors.shape == (len(t),)
    with pytest.raises(ValueError, match="max_tiles"):
        tiling("rr{7,3}", max_tiles=0)


def test_cli_tilings_lists_every_form():
    import contextlib
    import io

    from tiler.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["tilings", "--p", "5", "--q", "4"]) == 0
    lines = out.getvalue().splitlines()
    assert len(lines) == 16
    assert any(line.startswith("sr{5,4}") and "3.3.4.3.5" in line for line in lines)
    assert any(line.startswith("t{4,5}") and "5.8.8" in line for line in lines)


def test_with_pq_keeps_the_form_and_its_frame():
    from tiler.group.wythoff import parse_tiling, with_pq

    assert with_pq("t{7,3}", 7, 3, 8, 3) == "t{8,3}"
    assert with_pq("dual rr{7,3}", 7, 3, 7, 4) == "dual rr{7,4}"
    # 2t{7,3} is t{3,7}, read in the (2, q, p) frame: a new p of the scene is its q there
    assert with_pq("2t{7,3}", 7, 3, 8, 3) == "t{3,8}"
    assert parse_tiling(with_pq("2t{7,3}", 7, 3, 8, 3)) == parse_tiling("2t{8,3}")

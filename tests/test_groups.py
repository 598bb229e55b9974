"""The {p,q} group generator: counts against an independent BFS, adjacency, relations, colours, culling."""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
import pytest

from core import disc
from core.regular import circumradius, edge_midpoint, vertex
from tiler.group.coloring import quotient
from tiler.group.tiles import generators, locate, tiles

PQS = [(7, 3), (3, 7), (5, 4), (4, 5), (6, 4), (3, 8)]


# ---------------------------------------------------------------- independent reference


def half_turn(m: complex) -> np.ndarray:
    """Rotation by π about the point m, built from core.disc pieces only."""
    t = disc.translation(m)
    return disc.compose(disc.compose(t, disc.rotation_matrix(math.pi)), disc.inverse(t))


def bfs_centres(p: int, q: int, c: complex, radius: float) -> np.ndarray:
    """Slow reference: breadth-first search over words in the p edge half-turns, deduplicated by
    rounded centres, kept while the centre is within radius + 2R of c; returns the centres within radius."""
    gens = [half_turn(edge_midpoint(p, q, k)) for k in range(p)]
    R = circumradius(p, q)
    key = lambda z: (round(z.real * 1e8), round(z.imag * 1e8))  # noqa: E731
    start = np.eye(2, dtype=complex)
    seen = {key(0j)}
    frontier = [start]
    found = [0j]
    while frontier:
        nxt = []
        for m in frontier:
            for h in gens:
                n = m @ h
                z = complex(disc.mobius(n, 0j))
                k = key(z)
                if k in seen or disc.dist(z, c) > radius + 2 * R:
                    continue
                seen.add(k)
                nxt.append(n)
                found.append(z)
        frontier = nxt
    found = np.array(found)
    return found[disc.dist(found, c) <= radius]


def rounded(z: np.ndarray, scale: float = 1e7) -> set:
    return set(zip(np.round(z.real * scale).astype(np.int64), np.round(z.imag * scale).astype(np.int64)))


def tile_vertices(t) -> np.ndarray:
    """(N, p) vertices: each matrix applied to the central tile's vertices."""
    v = np.array([vertex(t.p, t.q, k) for k in range(t.p)])
    a, b = t.a[:, None], t.b[:, None]
    return (a * v + b) / (np.conj(b) * v + np.conj(a))


def edge_adjacency(t) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i, j) of tiles sharing an edge (two vertices), found from rounded vertex positions."""
    vert = tile_vertices(t)
    p = t.p
    keys = np.round(vert * 1e8)
    owners: dict = defaultdict(list)
    for i in range(len(t)):
        for k in range(p):
            e = tuple(sorted([(keys[i, k].real, keys[i, k].imag), (keys[i, (k + 1) % p].real, keys[i, (k + 1) % p].imag)]))
            owners[e].append(i)
    pairs = [tuple(v) for v in owners.values() if len(v) == 2]
    assert all(len(v) <= 2 for v in owners.values()), "an edge shared by more than two tiles"
    return np.array(pairs)


# ---------------------------------------------------------------- tests


@pytest.mark.parametrize("p,q", [(7, 3), (4, 5), (3, 8), (5, 4)])
def test_radius_counts_match_independent_bfs(p, q):
    radius = {3: 4.0, 4: 4.2, 5: 4.0}.get(p, 4.5) if p != 7 else 5.0
    t = tiles(p, q, radius=radius)
    ref = bfs_centres(p, q, 0j, radius)
    assert len(t) == len(ref)
    assert rounded(t.centers) == rounded(ref)
    assert len(rounded(t.centers)) == len(t)  # none duplicated


@pytest.mark.parametrize("p,q", [(7, 3), (5, 4)])
def test_radius_counts_with_a_panned_view(p, q):
    # view centre V⁻¹(0) = 0.7 + 0.3i, several tiles away from the central tile
    c = 0.7 + 0.3j
    V = disc.inverse(disc.translation(c))
    radius = 3.5
    t = tiles(p, q, radius=radius, view=V)
    ref = bfs_centres(p, q, c, radius)
    assert rounded(t.centers) == rounded(ref)
    assert len(t) == len(ref)
    # selected as seen after the view: every returned centre maps within radius of 0
    seen = disc.mobius(V, t.centers)
    assert np.all(disc.dist(seen, 0j) <= radius + 1e-9)
    # a pan changes which tiles are selected
    t0 = tiles(p, q, radius=radius)
    assert rounded(t0.centers) != rounded(t.centers)
    # the matrices do not include the view: each maps the central tile onto a tile of the plain tiling
    big = tiles(p, q, radius=radius + 2 * disc.dist(c, 0j) + 2)
    assert rounded(t.centers) <= rounded(big.centers)
    assert rounded(tile_vertices(t).ravel(), 1e6) <= rounded(tile_vertices(big).ravel(), 1e6)


def test_ring_counts_match_hypertiling_layers():
    # the {7,3} vertex layers are 7·F(2n) (every other Fibonacci number): 1, 7, 21, 56, 147, ...
    t = tiles(7, 3, max_tiles=30000)
    layers = np.bincount(t.depth)[:-1]
    fib = [0, 1]
    while len(fib) < 2 * len(layers) + 2:
        fib.append(fib[-1] + fib[-2])
    assert list(layers) == [1] + [7 * fib[2 * n] for n in range(1, len(layers))]


@pytest.mark.parametrize("p,q", [(5, 4), (6, 4), (3, 7), (4, 5), (8, 3)])
def test_ring_totals_equal_hypertiling_layers(p, q):
    ht = pytest.importorskip("hypertiling")
    import contextlib
    import io

    totals = np.cumsum(np.bincount(tiles(p, q, max_tiles=1500).depth))[:-1]
    with contextlib.redirect_stdout(io.StringIO()):
        ref = [len(ht.HyperbolicTiling(p, q, n, kernel="SRS")) for n in range(1, len(totals) + 1)]
    assert list(totals) == ref


def test_max_tiles_with_a_panned_view_keeps_the_nearest():
    p, q = 5, 4
    c = 0.45 + 0.3j
    V = disc.inverse(disc.translation(c))
    t = tiles(p, q, max_tiles=333, view=V)
    assert len(t) == 333 and len(rounded(t.centers)) == 333
    last = t.depth.max()
    full = tiles(p, q, max_tiles=20000, view=V)
    assert full.depth.max() > last + 1
    # rings before the last are whole; the last keeps its nearest tiles to the view centre
    assert rounded(t.centers[t.depth < last]) == rounded(full.centers[full.depth < last])
    ring = full.centers[full.depth == last]
    kept = rounded(t.centers[t.depth == last])
    assert kept < rounded(ring)
    out = np.array([z for z in ring if not rounded(np.array([z])) <= kept])
    assert disc.dist(out, c).min() >= disc.dist(t.centers[t.depth == last], c).max() - 1e-12
    # ring 0 is the tile under the view centre
    assert disc.dist(t.centers[0], c) <= circumradius(p, q)


@pytest.mark.parametrize("p,q", PQS)
def test_interior_tiles_have_p_edge_neighbours_and_colours_differ(p, q):
    t = tiles(p, q, max_tiles=2500)
    full = np.bincount(t.depth)
    # keep whole rings only, so the rings below the last two are interior
    complete = t.depth < len(full) - 1
    pairs = edge_adjacency(t)
    deg = np.bincount(pairs.ravel(), minlength=len(t))
    interior = t.depth <= t.depth[complete].max() - 1
    assert np.all(deg[interior] == p)
    assert np.all(deg <= p)
    assert np.all(t.colors[pairs[:, 0]] != t.colors[pairs[:, 1]])
    assert t.colors.min() >= 0 and t.colors.max() < t.n_colors
    if q % 2 == 0:
        assert t.n_colors == 2


@pytest.mark.parametrize("p,q", PQS)
def test_group_relations_modulo_sign(p, q):
    g = generators(p, q)
    I = np.eye(2)
    rot = disc.rotation_matrix(2 * math.pi / p)
    pa, pb = g.pivot
    piv = np.array([[pa, pb], [np.conj(pb), np.conj(pa)]])

    def power(m, n):
        out = np.eye(2, dtype=complex)
        for _ in range(n):
            out = out @ m
        return out

    def is_pm_identity(m):
        return min(np.abs(m - I).max(), np.abs(m + I).max()) < 1e-12

    assert is_pm_identity(power(rot, p)) and not is_pm_identity(power(rot, 1))
    assert is_pm_identity(power(piv, q)) and not is_pm_identity(piv)
    # the pivot fixes vertex 0 and is a rotation by 2π/q about it
    v0 = vertex(p, q, 0)
    assert abs(disc.mobius(piv, v0) - v0) < 1e-12
    h = rot @ piv
    assert is_pm_identity(h @ h) and not is_pm_identity(h)
    # ... the half-turn about an edge midpoint of the central tile
    mids = [edge_midpoint(p, q, k) for k in range(p)]
    fixed = [m for m in mids if abs(disc.mobius(h, m) - m) < 1e-12]
    assert len(fixed) == 1


@pytest.mark.parametrize("p,q", [(7, 3), (5, 4), (3, 7)])
def test_tiling_invariant_under_its_symmetries(p, q):
    t = tiles(p, q, radius=4.0)
    cen = rounded(t.centers)
    # rotation by 2π/p about the centre: the whole set is invariant
    assert rounded(np.exp(2j * math.pi / p) * t.centers) == cen
    # rotation of order q about vertex 0 and the half-turn about an edge midpoint map the tiles
    # near the centre onto tiles
    near = t.centers[disc.dist(t.centers, 0j) < 1.5]
    v0 = vertex(p, q, 0)
    rq = disc.compose(disc.compose(disc.translation(v0), disc.rotation_matrix(2 * math.pi / q)), disc.inverse(disc.translation(v0)))
    assert rounded(disc.mobius(rq, near)) <= cen
    assert rounded(disc.mobius(half_turn(edge_midpoint(p, q, 0)), near)) <= cen


@pytest.mark.parametrize("bad", [(4, 4), (3, 6), (6, 3), (3, 3), (5, 3), (2, 9), (9, 2), (7.5, 3)])
def test_refuses_non_hyperbolic_pq(bad):
    with pytest.raises(ValueError) as info:
        tiles(*bad, max_tiles=10)
    msg = str(info.value)
    if bad != (7.5, 3):
        assert "(p - 2)(q - 2) > 4" in msg


def test_needs_a_limit_and_valid_arguments():
    with pytest.raises(ValueError, match="radius, min_size or max_tiles"):
        tiles(7, 3)
    with pytest.raises(ValueError, match="symmetry"):
        tiles(7, 3, max_tiles=10, symmetry="mirror")
    with pytest.raises(ValueError, match="radius"):
        tiles(7, 3, radius=-1)
    with pytest.raises(ValueError, match="min_size"):
        tiles(7, 3, min_size=0)
    with pytest.raises(ValueError, match="at most"):
        tiles(7, 3, max_tiles=10**9)
    with pytest.raises(ValueError, match="more than"):
        tiles(7, 3, radius=25.0)
    with pytest.raises(ValueError, match="more than"):
        tiles(7, 3, min_size=1e-12)
    with pytest.raises(ValueError, match="float64"):
        tiles(7, 3, radius=40.0, max_tiles=10)
    with pytest.raises(ValueError, match="SU\\(1,1\\)"):
        tiles(7, 3, max_tiles=10, view=np.array([[1, 2], [3, 4]]))


def test_matrices_in_su11_and_map_the_central_tile_onto_its_tile():
    t = tiles(7, 3, max_tiles=200_000)
    a, b = t.a, t.b
    assert np.max(np.abs(np.abs(a) ** 2 - np.abs(b) ** 2 - 1) / np.abs(a) ** 2) < 1e-12
    m = t.matrices
    assert m.shape == (len(t), 2, 2)
    assert np.array_equal(m[:, 1, 0], np.conj(b)) and np.array_equal(m[:, 1, 1], np.conj(a))
    assert np.allclose(disc.mobius(m[:1000], 0j), t.centers[:1000], rtol=0, atol=1e-15)


@pytest.mark.parametrize("p,q", [(7, 3), (5, 4), (3, 7), (4, 6)])
def test_documented_rotation_vertex_0_is_the_attaching_vertex(p, q):
    # the tile's vertices shared with earlier rings are a run; vertex 0 starts it (counterclockwise
    # about the tile): vertex 0 is shared with an earlier ring, vertex p − 1 is not
    t = tiles(p, q, max_tiles=3000)
    vert = tile_vertices(t)
    key = np.round(vert * 1e8)
    for n in range(1, t.depth.max() + 1):
        earlier = set(map(complex, key[t.depth < n].ravel()))
        ring = key[t.depth == n]
        assert all(complex(v) in earlier for v in ring[:, 0])
        assert not any(complex(v) in earlier for v in ring[:, p - 1])


def test_symmetry_modes_copy_counts_and_reflections():
    p, q = 5, 4
    base = tiles(p, q, radius=2.5)
    rot = tiles(p, q, radius=2.5, symmetry="rotation")
    kal = tiles(p, q, radius=2.5, symmetry="kaleidoscope")
    n = len(base)
    assert len(rot) == p * n and len(kal) == 2 * p * n
    assert not rot.reflected.any()
    assert kal.reflected.sum() == p * n
    assert np.array_equal(np.bincount(kal.tile), np.full(n, 2 * p))
    v = np.array([vertex(p, q, k) for k in range(p)])
    want = np.round(tile_vertices(base) * 1e8)
    for mode in (rot, kal):
        z = np.where(mode.reflected[:, None], np.conj(v)[None, :], v[None, :])
        img = (mode.a[:, None] * z + mode.b[:, None]) / (np.conj(mode.b)[:, None] * z + np.conj(mode.a)[:, None])
        img = np.round(img * 1e8)
        for i in range(len(mode)):
            assert set(map(complex, img[i])) == set(map(complex, want[mode.tile[i]]))
        assert np.array_equal(mode.colors, base.colors[mode.tile])
        assert np.array_equal(mode.depth, base.depth[mode.tile])
        assert np.array_equal(mode.copy, np.tile(np.arange(mode.copy.size // n) % p, n))
    # the p rotations of one tile are distinct maps
    first = rot.a[:p] / np.abs(rot.a[:p])
    assert len(rounded(first**2)) == p


def test_min_size_keeps_every_tile_at_least_that_big_after_the_view():
    p, q = 7, 3
    V = disc.inverse(disc.translation(0.5 - 0.2j)) @ disc.rotation_matrix(0.3)
    size = 0.01
    t = tiles(p, q, min_size=size, view=V)
    big = tiles(p, q, radius=9.0)

    def circumradius_after_view(tt):
        # Euclidean circle through three vertices after the view (the image of the circumcircle)
        v = tile_vertices(tt)[:, :3]
        w = disc.mobius(V, v)
        z1, z2, z3 = w[:, 0], w[:, 1], w[:, 2]
        return np.abs((z1 - z2) * (z2 - z3) * (z3 - z1)) / (2 * np.abs(((z2 - z1) * np.conj(z3 - z1)).imag))

    r_all = circumradius_after_view(big)
    want = rounded(big.centers[r_all >= size])
    got = rounded(t.centers)
    assert got == want
    assert np.all(circumradius_after_view(t) >= size * (1 - 1e-9))


def test_max_tiles_whole_rings_then_nearest():
    t = tiles(6, 4, max_tiles=1000)
    assert len(t) == 1000
    full = tiles(6, 4, max_tiles=100_000)
    last = t.depth.max()
    assert np.array_equal(np.bincount(t.depth)[:last], np.bincount(full.depth)[:last])
    # the tiles kept from the last ring are the nearest ones of that ring
    ring = full.centers[full.depth == last]
    kept = np.abs(t.centers[t.depth == last])
    assert kept.max() <= np.sort(np.abs(ring))[len(kept) - 1] + 1e-12
    assert len(tiles(6, 4, max_tiles=1)) == 1 and len(tiles(6, 4, max_tiles=0)) == 0
    # deterministic
    assert np.array_equal(tiles(6, 4, max_tiles=1000).a, t.a)


def test_locate_finds_the_tile_containing_a_point():
    rng = np.random.default_rng(4)
    p, q = 7, 3
    t = tiles(p, q, radius=7.0)
    zs = np.tanh(rng.uniform(0, 5, 40) / 2) * np.exp(2j * np.pi * rng.uniform(size=40))  # within distance 5
    for z in zs:
        a, b, _ = locate(p, q, complex(z))
        centre = b / np.conj(a)
        nearest = t.centers[np.argmin(disc.dist(t.centers, z))]
        assert abs(centre - nearest) < 1e-9


@pytest.mark.parametrize("p,q", PQS + [(9, 3), (5, 5)])
def test_colouring_quotient_relations(p, q):
    Q = quotient(p, q)
    ell = Q.prime
    X, Y = np.array(Q.X).reshape(2, 2), np.array(Q.Y).reshape(2, 2)

    def scalar(m):
        m = m % ell
        return m[0, 1] == 0 and m[1, 0] == 0 and m[0, 0] == m[1, 1] != 0

    def power(m, n):
        out = np.eye(2, dtype=np.int64)
        for _ in range(n):
            out = out @ m % ell
        return out

    assert scalar(power(X, p)) and scalar(power(Y, q)) and scalar(power(X @ Y % ell, 2))
    assert X[1, 0] % ell == 0  # X fixes ∞ (the central tile's colour is well defined)
    assert (X @ Y)[1, 0] % ell != 0  # the half-turn moves ∞ (neighbours differ)


def test_colours_belong_to_tiles_not_to_the_view():
    p, q = 7, 3
    c = 0.8 + 0.1j
    V = disc.inverse(disc.translation(c))
    t = tiles(p, q, radius=2.5, view=V)
    big = tiles(p, q, radius=2.5 + disc.dist(c, 0j) + 1)
    key = lambda z: (round(z.real * 1e7), round(z.imag * 1e7))  # noqa: E731
    lookup = {key(z): col for z, col in zip(big.centers, big.colors)}
    assert all(lookup[key(z)] == col for z, col in zip(t.centers, t.colors))
    # the tile under the view centre is ring 0 of the panned request but not colour 0 in general
    assert t.depth[0] == 0 and abs(t.centers[0] - c) < abs(t.centers[1:] - c).min() + 1e-12


def test_bench_tiles_without_hypertiling_prints_a_note(monkeypatch, capsys):
    from tiler.bench import tiles as bench

    monkeypatch.setattr(bench, "_hypertiling", lambda: None)
    out = bench.report(bench.measure(repeat=1, tilings=((7, 3),), sizes=(100, 1000)))
    assert "hypertiling is not installed" in out
    assert "{7,3}" in out and "10^5 tiles under 100 ms" in out


@pytest.mark.parametrize("p,q", [(7, 3), (3, 7), (6, 4), (5, 5)])
def test_colours_match_the_quotient_image_of_a_walk_to_each_tile(p, q):
    # colours come from the ring program (parent · step images, on first access); a second method
    # walks from the central tile to each centre through neighbour steps and colours by φ(walk)·∞
    Q = quotient(p, q)
    t = tiles(p, q, max_tiles=400, symmetry="rotation")
    for z, col in zip(t.centers[:: p * 3], t.colors[:: p * 3]):
        _, _, phi = locate(p, q, complex(z))
        assert col == Q.colors(phi[0], phi[2])


def test_geometry_never_needs_the_colouring_quotient(monkeypatch):
    from tiler.group import tiles as groups
    from tiler.group import rings

    def no_quotient(p, q):
        raise AssertionError("the colouring quotient was asked for")

    monkeypatch.setattr(groups, "quotient", no_quotient)
    monkeypatch.setattr(rings, "quotient", no_quotient)
    monkeypatch.setattr(rings, "_PROGRAMS", {})
    V = disc.inverse(disc.translation(0.9 + 0.2j))  # off the central tile: a walk to recentre
    t = tiles(8, 3, max_tiles=300, view=V, symmetry="kaleidoscope")
    assert len(t) == 2 * 8 * 300 and np.all(np.isfinite(t.centers))
    with pytest.raises(AssertionError, match="colouring quotient"):
        _ = t.colors

"""Uniform tilings on the GPU: motifs on the faces of one kind, the tiling's own edges each once."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import tiler
from tiler.render.renderer import Renderer
from tiler.render.uniform import face_instances, fit_motif, kind_inradius


@pytest.fixture()
def renderer(ctx):
    r = Renderer((256, 256), ctx=ctx)
    yield r
    r.release() if hasattr(r, "release") else None


def _px(r, z):
    radius, (cx, cy) = r.geometry()
    return round(cy - radius * z.imag - 0.5), round(cx + radius * z.real - 0.5)


def test_motifs_on_heptagons_and_the_tilings_own_edges(renderer):
    t = tiler.tiling("rr{7,3}", min_size=1 / 127)
    kinds = [k.name for k in t.kinds]
    fi = face_instances(t, "heptagon")
    assert len(fi) == np.count_nonzero(t.kind == kinds.index("heptagon"))
    src, _ = tiler.motif_pair("fish", "bird", n=64, p=7, q=3)
    curves = fit_motif(src, 7, 3, t.kinds[kinds.index("heptagon")])
    style = dataclasses.replace(renderer.style, edges=True, edge_width=2.0)
    img = renderer.frame(curves, fi, style=style).astype(int)
    disc = img[_px(renderer, 0j)]
    assert renderer.stats.edges > 0 and renderer.stats.edges <= len(t.edges())
    # an edge of the central heptagon's square, halfway along: the edge colour is there
    e = t.edges()
    near = np.argsort(np.abs((e.u + e.v) / 2))[:7]
    for k in near:
        y, x = _px(renderer, (e.u[k] + e.v[k]) / 2)
        assert np.abs(img[y, x, :3] - np.array([0x8A, 0x8F, 0x99])).max() < 60, (y, x, img[y, x])
    # the centre of a square holds no motif: the plain disc colour (no fish there)
    sq = t.centers[t.kind == kinds.index("square")]
    y, x = _px(renderer, sq[np.argmin(np.abs(sq))])
    bg = np.array([0xFB, 0xF8, 0xF1])
    assert np.abs(img[y, x, :3] - bg).max() < 8
    # and the central heptagon's motif is drawn (not the disc colour)
    assert np.abs(disc[:3] - bg).max() > 30


def test_fit_motif_scales_to_the_face_inradius():
    t = tiler.tiling("t{7,3}", radius=1)
    tri = t.kinds[1]
    src = [0.3 * np.exp(2j * np.pi * np.arange(32) / 32)]
    out = fit_motif(src, 7, 3, tri)
    from core.regular import inradius

    ratio = (2 * np.arctanh(np.abs(out[0]))) / (2 * np.arctanh(0.3))
    np.testing.assert_allclose(ratio, kind_inradius(tri) / inradius(7, 3), rtol=1e-12)


def test_refusals():
    t = tiler.tiling("dual t{7,3}", radius=1)
    with pytest.raises(ValueError, match="no face kind"):
        face_instances(t, "14-gon")
    with pytest.raises(ValueError, match="2 lengths"):  # the triakis tiling: two edge lengths
        face_instances(t, 0).edge_instances()
    with pytest.raises(ValueError, match="one integer per face"):
        face_instances(t, 0, colors=np.zeros(3, int))
    # a per-face function colours the faces
    fi = face_instances(tiler.tiling("rr{7,3}", radius=2), "square", colors=lambda tt: tt.ring.astype(int))
    assert fi.n_colors >= 2
    fr = face_instances(tiler.tiling("rr{7,3}", radius=2), "square", colors="ring")
    assert np.array_equal(fr.colors, fi.colors)
    with pytest.raises(ValueError, match="coloring must be one of"):
        face_instances(t, 0, colors="zebra")


def test_still_with_a_uniform_tiling_and_the_scene_key(tmp_path):
    from tiler.animate.scene import Scene
    from tiler.cli import main

    out = tmp_path / "rr.png"
    assert main(["still", "--tiling", "rr{7,3}", "--motif-on", "heptagon", "--size", "128x128", "--out", str(out)]) == 0
    assert out.stat().st_size > 0
    # the scene key round-trips, and is left out of a regular scene
    s = Scene.from_dict({"tiling": "t{7,3}", "motif_on": "triangle"})
    assert s.to_dict()["tiling"] == "t{7,3}" and "tiling" not in Scene().to_dict()
    with pytest.raises(ValueError, match="unknown tiling"):
        Scene.from_dict({"tiling": "t{7}"})
    with pytest.raises(ValueError, match="symmetry"):
        Scene.from_dict({"tiling": "t{7,3}", "symmetry": "rotation"})
    assert main(["still", "--tiling", "rr{7,3}", "--motif-on", "dodo", "--out", str(tmp_path / "x.png")]) == 2
    assert not (tmp_path / "x.png").exists()


def _klein(z):
    return 2 * z / (1 + np.abs(z) ** 2)


def _inside_convex(points, poly):
    """Points strictly inside a convex geodesic polygon (straight in the Klein model), counterclockwise."""
    k, v = _klein(points), _klein(poly)
    e = np.roll(v, -1) - v
    cross = (e[None, :].conj() * (k[:, None] - v[None, :])).imag
    return np.all(cross > 0, axis=1)


def test_motifs_on_all_kinds_each_inside_its_own_face(renderer):
    t = tiler.tiling("rr{7,3}", min_size=1 / 127)
    fg = face_instances(t, "all")
    assert [g.tiling.kinds[k].name for g, k in zip(fg.groups, fg.kinds)] == ["heptagon", "triangle", "square"]
    assert len(fg) == len(t)
    disc_motif = [np.tanh(0.8 * 0.5 * 0.566) * np.exp(2j * np.pi * np.arange(64) / 64)]  # inside the {7,3} incircle
    motifs = fg.fit(disc_motif)
    for k, curves in zip(fg.kinds, motifs.groups):
        kd = t.kinds[k]
        assert np.all(_inside_convex(curves[0], kd.polygon)), kd.name
        # and it is that face's own size: the fitted disc's radius over the kind's inradius is the
        # source's over the {7,3} tile's (not the heptagon's size on a square)
        from core.regular import inradius

        r = 2 * np.arctanh(np.abs(curves[0]).max())
        np.testing.assert_allclose(r / kind_inradius(kd), 0.8 * 0.5 * 0.566 * 2 / inradius(7, 3), rtol=1e-9)
    # a different motif on the squares (a per-kind pair): there, only
    square = [0.2 * np.exp(2j * np.pi * np.arange(4) / 4 + 0.3j)]
    mixed = fg.fit(disc_motif, per_kind={"square": square})
    assert len(mixed.groups[2][0]) == 4 and len(mixed.groups[0][0]) == 64
    img = renderer.frame(motifs, fg).astype(int)
    bg = np.array([0xFB, 0xF8, 0xF1])
    for k in range(3):  # the centre of the nearest face of every kind is filled (not the disc colour)
        c = t.centers[t.kind == k]
        y, x = _px(renderer, c[np.argmin(np.abs(c))])
        assert np.abs(img[y, x, :3] - bg).max() > 30, t.kinds[k].name
    assert renderer.stats.drawn > 0 and renderer.stats.tiles == len(t)
    # one motif for three groups is refused with one line
    with pytest.raises(ValueError, match="one motif per group"):
        renderer.frame(disc_motif, fg)
    # the same picture as SVG has a path per drawn face of every kind
    from tiler.render.svg import svg_frame

    svg = svg_frame(motifs, fg, size=(128, 128))
    assert svg.count("<path") > 3


def test_dual_edges_each_once_on_adjacent_face_centres():
    for name in ("dual t{7,3}", "dual rr{7,3}", "dual sr{5,4}", "dual tr{4,5}"):
        dual = tiler.tiling(name, radius=2.0)
        e = dual.edges()
        primal = tiler.tiling(name[5:], radius=5.0)
        # brute force: faces of the primal sharing a side (by the side's midpoint), their centres joined
        side, pairs = {}, []
        for i, poly in enumerate(primal.polygons()):
            for x, y in zip(poly, np.roll(poly, -1)):
                m = (x + y) / 2
                key = (round(m.real, 7), round(m.imag, 7))
                if key in side:
                    pairs.append((side.pop(key), i))
                else:
                    side[key] = i
        pu, pv = primal.centers[[a for a, _ in pairs]], primal.centers[[b for _, b in pairs]]
        R = 1.5
        from core.disc import dist

        inner = (dist(0, pu) < R) & (dist(0, pv) < R)
        mine = (dist(0, e.u) < R) & (dist(0, e.v) < R)
        assert np.count_nonzero(mine) == np.count_nonzero(inner), name
        got = {tuple(sorted([(round(u.real, 6), round(u.imag, 6)), (round(v.real, 6), round(v.imag, 6))]))
               for u, v in zip(e.u[mine], e.v[mine])}
        want = {tuple(sorted([(round(u.real, 6), round(u.imag, 6)), (round(v.real, 6), round(v.imag, 6))]))
                for u, v in zip(pu[inner], pv[inner])}
        assert got == want and len(got) == np.count_nonzero(mine), name  # the same edges, each once
        # the groups are the distinct lengths
        L = dist(e.u, e.v)
        for g in range(int(e.group.max()) + 1):
            assert np.ptp(L[e.group == g]) < 1e-9
        assert len({round(float(np.median(L[e.group == g])), 6) for g in range(int(e.group.max()) + 1)}) == e.group.max() + 1


def test_dual_edges_drawn_in_both_lengths(renderer):
    t = tiler.tiling("dual t{7,3}", min_size=1 / 127)
    fi = face_instances(t, 0)
    groups = fi.edge_groups()
    assert len(groups) == 2
    style = dataclasses.replace(renderer.style, edges=True, edge_width=2.0, fill=False, outlines=False)
    img = renderer.frame([0.05 * np.exp(2j * np.pi * np.arange(16) / 16)], fi, style=style).astype(int)
    assert 0 < renderer.stats.edges <= len(t.edges())
    e = t.edges()
    for g in range(2):  # halfway along the nearest edges of each length: the edge colour
        sel = np.flatnonzero(e.group == g)
        mid = (e.u[sel] + e.v[sel]) / 2  # (near the centre a geodesic's Euclidean midpoint is on it to << 1 px)
        for k in sel[np.argsort(np.abs(mid))[:3]]:
            from core.disc import geodesic

            y, x = _px(renderer, complex(geodesic(e.u[k], e.v[k], 0.5)))
            assert np.abs(img[y, x, :3] - np.array([0x8A, 0x8F, 0x99])).max() < 60, (g, img[y, x])
    # then a regular tiling on the same renderer draws what a fresh renderer draws: no stale dual edges
    regular = tiler.tiles(7, 3, min_size=1 / 127)
    dot = [0.05 * np.exp(2j * np.pi * np.arange(16) / 16)]
    img2 = renderer.frame(dot, regular, style=style)
    edges2 = renderer.stats.edges
    fresh = Renderer((256, 256), ctx=renderer.ctx)
    np.testing.assert_array_equal(img2, fresh.frame(dot, regular, style=style))
    assert edges2 == fresh.stats.edges > 0


def test_scene_faces_give_a_motif_pair_per_kind(tmp_path):
    from tiler.animate.animation import Animation
    from tiler.animate.motifs import motif_pair
    from tiler.animate.scene import Scene, load_scene, save_scene
    from tiler.render.uniform import MotifGroups

    s = Scene.from_dict({"tiling": "rr{7,3}", "motif_on": "all", "source": "circle", "target": "circle",
                         "faces": {"square": {"source": "square", "target": "square"}}})
    anim = Animation(s, (128, 128))
    m = anim.motif(0.0)
    assert isinstance(m, MotifGroups) and len(m) == 3
    kinds = {kd.name: kd for kd in anim.face_kinds}
    # the squares carry the square motif (fitted to the square), the others the circle
    sq_src, _ = motif_pair("square", "square", n=s.n, p=7, q=3)
    want = fit_motif(sq_src, 7, 3, kinds["square"])
    np.testing.assert_allclose(m.groups[2][0], want[0], atol=1e-9)
    ci_src, _ = motif_pair("circle", "circle", n=s.n, p=7, q=3)
    np.testing.assert_allclose(m.groups[0][0], fit_motif(ci_src, 7, 3, kinds["heptagon"])[0], atol=1e-9)
    assert len(anim.tiles(anim.view(0.0)).groups) == 3
    # round trip, and bad kinds or keys are one clear line
    path = save_scene(s, tmp_path / "s.toml")
    assert load_scene(path).faces == {"square": {"source": "square", "target": "square"}}
    with pytest.raises(ValueError, match="no face kind 'hexagon'"):
        Scene.from_dict({"tiling": "rr{7,3}", "faces": {"hexagon": {"source": "circle"}}})
    with pytest.raises(ValueError, match="unknown key 'colour'"):
        Scene.from_dict({"tiling": "rr{7,3}", "faces": {"square": {"colour": "red"}}})
    with pytest.raises(ValueError, match="needs a uniform tiling"):
        Scene.from_dict({"faces": {"square": {"source": "circle"}}})
    with pytest.raises(ValueError, match="or 'all'"):
        Scene.from_dict({"tiling": "rr{7,3}", "motif_on": "dodo"})


def test_render_bench_rows_for_uniform_tilings(renderer):
    from tiler.bench.render import _uniform_rows

    rows = _uniform_rows(renderer, ("rr{7,3}:heptagon", "dual rr{7,3}"), 1, renderer.size)
    radius, _ = renderer.geometry()
    t = tiler.tiling("rr{7,3}", min_size=1.0 / radius)
    assert rows[0]["tiling"] == "rr{7,3}" and rows[0]["kind"] == "heptagon"
    assert rows[0]["faces"] == np.count_nonzero(t.kind == [k.name for k in t.kinds].index("heptagon"))
    assert rows[1]["faces"] == len(tiler.tiling("dual rr{7,3}", min_size=1.0 / radius))  # its one kind
    assert all(r["fps"] > 0 and r["base_fps"] > 0 and r["ratio"] == pytest.approx(r["fps"] / r["base_fps"]) for r in rows)

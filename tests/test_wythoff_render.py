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
    with pytest.raises(ValueError, match="not supported"):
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

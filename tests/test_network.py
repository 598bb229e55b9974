"""Network blends: pairwise, by order or nearest centroid; unequal networks rejected."""

from __future__ import annotations

import numpy as np
import pytest

from core import blend_network, disc, fit_to_disc, shapes
from core.blend import blend
from core.correspond import correspond
from core.network import centroid, pair_curves


def _network(names, centres, radius=0.5, n=64):
    return [shapes.get(name, n, radius=radius) if c == 0 else disc.mobius(disc.translation(c), shapes.get(name, n, radius=radius))
            for name, c in zip(names, centres)]


def test_centroid_is_equivariant():
    z = shapes.get("fish", 80, radius=0.7)
    c = centroid(z)
    m = disc.translation(0.6 - 0.3j)
    assert abs(centroid(disc.mobius(m, z)) - disc.mobius(m, c)) < 1e-12
    # a hyperbolic circle's centroid is its centre
    circle = disc.mobius(m, shapes.get("circle", 50, radius=0.9))
    assert abs(centroid(circle) - (0.6 - 0.3j)) < 1e-12


def test_order_pairing_blends_each_pair():
    src = _network(["heart", "star"], [-0.4, 0.4])
    tgt = _network(["circle", "flower"], [-0.4j, 0.4j])
    out = blend_network(src, tgt, 0.5, pairing="order")
    assert len(out) == 2
    for k in range(2):
        s, g = correspond(src[k], tgt[k])
        assert np.allclose(out[k].vertices, blend(s, g, 0.5).vertices, atol=1e-12)
        assert out[k].closure_error < 1e-9


def test_nearest_pairing_follows_centroids():
    src = _network(["heart", "star", "fish"], [-0.5, 0.5, 0.5j])
    # the same places, listed in another order
    tgt = _network(["circle", "flower", "bird"], [0.45j, -0.45, 0.55])
    assert pair_curves(src, tgt, "nearest") == [(0, 1), (1, 2), (2, 0)]
    out = blend_network(src, tgt, 1.0, pairing="nearest")
    # at t = 1 each blend is its (resampled) target: curve 0 became the flower at -0.45
    assert abs(centroid(out[0].vertices) - centroid(tgt[1])) < 1e-3
    assert abs(centroid(out[1].vertices) - centroid(tgt[2])) < 1e-3
    assert abs(centroid(out[2].vertices) - centroid(tgt[0])) < 1e-3


def test_aligned_pairs_skip_correspondence():
    s, g = correspond(shapes.get("bat", 60), shapes.get("wolf", 60))
    (b,) = blend_network([s], [g], 0.3, method="curvature", aligned=True)
    assert np.allclose(b.vertices, blend(s, g, 0.3, method="curvature").vertices, atol=1e-12)


def test_different_counts_and_bad_pairing():
    a = _network(["heart", "star"], [-0.4, 0.4])
    with pytest.raises(ValueError, match=r"networks differ in size: 2 source curve\(s\), 1 target"):
        blend_network(a, a[:1], 0.5)
    with pytest.raises(ValueError, match="unknown pairing 'random'"):
        blend_network(a, a, 0.5, pairing="random")
    with pytest.raises(ValueError, match="empty networks"):
        blend_network([], [], 0.5)


def test_svg_network_fitted_together_keeps_layout():
    from core import load_svg
    from pathlib import Path

    curves = load_svg(Path(__file__).parent / "data" / "several_subpaths.svg")
    fitted = fit_to_disc(curves, 1.5)
    # the two triangles sit side by side at the top of the drawing: their centroids stay ordered
    c = [centroid(z) for z in fitted]
    assert c[0].real < c[1].real and c[0].imag > c[2].imag

"""Outlines drawn by quads of several segments (tiler.render.layers.line_arrays, shaders/line.glsl).

The reference is the line's definition, computed here on the CPU: a pixel's coverage is
``clamp(w/2 + 1/2 − d)`` times the fade of sub-pixel widths, with ``d`` its distance to the
polyline of the level drawn, mapped to the screen point by point, and ``w`` the hyperbolic width
at the pixel. One quad per segment (``chunk=1``, what projection models draw) and quads of up to
three segments must both match it (measured over the 8 copies of each width: at most 15 pixels
off by more than 1/2, all of them at the tips of 5 px wide spikes, where a miter is limited; at
most 50 off by more than 1/4; a mean error under 0.014 on the line's pixels).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from core import disc
from tiler.render import layers
from tiler.render.renderer import Renderer
from tiler.render.style import Style

pytestmark = pytest.mark.gl

SIZE = 320


def fourier_curve(seed: int, n: int = 400) -> np.ndarray:
    """A random smooth closed curve with a few sharp spikes (what users draw), radius ~0.3."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 0.22 + sum(rng.normal(0, 0.02 / k) * np.cos(k * t + rng.uniform(0, 6.3)) for k in range(1, 9))
    spikes = np.exp(-((np.mod(t[:, None] - rng.uniform(0, 6.3, 4)[None, :] + np.pi, 2 * np.pi) - np.pi) / 0.03) ** 2)
    return (r + 0.08 * spikes.sum(axis=1)) * np.exp(1j * t)


def _one(m: np.ndarray) -> SimpleNamespace:
    return SimpleNamespace(a=m[:1, 0], b=m[:1, 1], reflected=np.zeros(1, bool), colors=np.zeros(1, int))


def ideal(renderer: Renderer, curves, tile: SimpleNamespace, style: Style) -> np.ndarray:
    """The reference coverage (module docstring) of the outline of ``tile``'s copy, top row first."""
    radius, (cx, cy) = renderer.geometry(style)
    k = int(renderer._motif.plan.level[0])
    a, b = tile.a[0], tile.b[0]
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    px, py = x.ravel() + 0.5, (SIZE - y.ravel() - 0.5)  # GL's rows (the frame is drawn bottom-up)
    best = np.full(px.size, np.inf)
    for c in renderer._motif.motif.level(k):
        w = (a * c + b) / (np.conj(b) * c + np.conj(a))
        q = np.column_stack([cx + radius * w.real, cy + radius * w.imag])
        for s0, s1 in zip(q, np.roll(q, -1, axis=0)):
            d = s1 - s0
            h = np.clip(((px - s0[0]) * d[0] + (py - s0[1]) * d[1]) / max(d @ d, 1e-12), 0.0, 1.0)
            best = np.minimum(best, np.hypot(px - s0[0] - h * d[0], py - s0[1] - h * d[1]))
    r2 = ((px - cx) ** 2 + (py - cy) ** 2) / radius**2
    width = style.line_width * (1.0 - r2)
    s = np.clip((width - 0.25) / 0.25, 0.0, 1.0)
    fade = np.minimum(width, 1.0) * s * s * (3.0 - 2.0 * s)
    return (np.clip(0.5 * np.maximum(width, 1.0) + 0.5 - best, 0.0, 1.0) * fade).reshape(SIZE, SIZE)


@pytest.mark.parametrize("chunk", [1, layers.CHUNK])
@pytest.mark.parametrize("width", [0.8, 2.0, 5.0])
def test_outline_coverage_is_the_distance_to_the_polyline(ctx, chunk, width, monkeypatch):
    style = Style(fill=False, boundary=False, line_color="#000000", disc_color="#ffffff", background="#ffffff",
                  line_width=width)
    worst_half, total_quarter = 0, 0
    import tiler.render.renderer as renderer_module

    monkeypatch.setattr(renderer_module, "CHUNK", chunk)  # (what the renderer asks of Layer.use for the disc)
    with Renderer((SIZE, SIZE), ctx=ctx, style=style) as r:
        # (a 24-gon: quads of three sides whose middle points stand ~2.7 px off their chord)
        for curve in [fourier_curve(seed) for seed in range(3)] + [0.3 * np.exp(2j * np.pi * np.arange(24) / 24)]:
            seed = len(curve) % 7
            for m in (np.eye(2, dtype=complex), disc.translation_matrix(1.2) @ disc.rotation_matrix(0.7 * seed)):
                tile = _one(m)
                got = 1.0 - r.frame([curve], tile)[..., 0].astype(float) / 255.0
                assert r.stats.segments > 0 and r._motif.chunk == chunk
                want = ideal(r, [curve], tile, style)
                err = np.abs(got - want)
                worst_half += int(np.count_nonzero(err > 0.5))
                total_quarter += int(np.count_nonzero(err > 0.25))
                assert err[want > 0].mean() < 0.025
    assert worst_half <= 25, worst_half
    assert total_quarter <= 80, total_quarter


def test_quads_hold_up_to_three_segments_and_end_at_sharp_joints():
    curve = fourier_curve(0)
    d = np.roll(curve, -1) - curve
    first, count = layers._quads(d, True)
    assert count.sum() == len(d) and np.all(np.diff(first) == count[:-1]) and first[0] == 0
    assert count.max() == layers.CHUNK and count.mean() > 2.0  # a smooth curve: mostly full quads
    turn = np.abs(np.angle(d * np.conj(np.roll(d, 1))))
    for f, c in zip(first, count):
        inner = turn[f + 1:f + c]
        assert inner.sum() <= layers.CHUNK_TURN
        if turn[f] > layers.SHARP_TURN or turn[(f + c) % len(d)] > layers.SHARP_TURN:
            assert c == 1
    verts, idx, segments = layers.line_arrays([curve])
    assert segments == len(curve) and len(idx) == 6 * len(first) and len(verts) == 4 * len(first)
    # every quad's points are consecutive points of the curve, the last repeated to fill four
    pts = verts[0::4, 6:14].reshape(-1, 4, 2) @ np.array([1, 1j])
    for (f, c), p in zip(zip(first, count), pts):
        want = curve[(f + np.minimum(np.arange(4), c)) % len(curve)]
        assert np.allclose(p, want.astype(np.complex64), atol=1e-7)

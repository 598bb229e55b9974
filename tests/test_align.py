"""Feature-aligning correspondence (core.align): corners map to corners, curves still trace their inputs."""

from __future__ import annotations

import numpy as np
import pytest

import core
from core import disc, shapes
from core.align import at_fractions, corner_ratio, warp_path
from core.correspond import correspond

PAIRS = [("bat", "butterfly"), ("wolf", "bird"), ("fish", "bird"), ("wolf", "fish"), ("star", "heart")]


def on_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """For each point, how far it is from lying on a side: min_k d(z_k, w) + d(w, z_k+1) − d(z_k, z_k+1)."""
    a, b = polygon[None, :], np.roll(polygon, -1)[None, :]
    w = points[:, None]
    return np.min(disc.dist(a, w) + disc.dist(w, b) - disc.dist(a, b), axis=1)


def test_warp_path_is_monotone_and_pairs_shifted_spikes():
    m = 64
    da = np.zeros(m)
    db = np.zeros(m)
    da[[10, 40]] = 1.0
    db[[20, 45]] = 1.0  # the same two corners, the first one later on the second curve
    pi, pj = warp_path(da, db)
    assert pi[0] == pj[0] == 0 and pi[-1] == pj[-1] == m
    steps = np.stack([np.diff(pi), np.diff(pj)], 1)
    assert np.all(steps >= 0) and np.all(steps.sum(1) >= 1) and np.all(steps <= 1)
    pairs = set(zip(pi.tolist(), pj.tolist()))
    assert (10, 20) in pairs and (40, 45) in pairs


def test_corners_map_to_corners_on_a_kite():
    # a square and a kite whose corners sit at other fractions of the perimeter
    square = core.fit_to_disc([np.array([1, 1j, -1, -1j])], 1.5)[0]
    kite = core.fit_to_disc([np.array([1.0, 0.2 + 0.9j, -1.0, 0.2 - 0.9j])], 1.5)[0]
    dense = [core.resample(c, 400) for c in (square, kite)]
    s, t = correspond(dense[0], dense[1], 128, align="features")
    for k_corner in [np.argmin(np.abs(s - c)) for c in square]:
        assert np.min(np.abs(t[k_corner] - kite)) < 0.02  # the kite's vertex partners the square's
    shift_s, shift_t = correspond(dense[0], dense[1], 128)
    misses = [np.min(np.abs(shift_t[np.argmin(np.abs(shift_s - c))] - kite)) for c in square]
    assert max(misses) > 0.05  # equal arc-length samples do not pair them


def test_at_fractions_walks_the_perimeter():
    z = shapes.get("square", 4)
    pts = at_fractions(z, np.arange(8) / 8)
    np.testing.assert_allclose(pts[::2], z, atol=1e-12)
    assert np.max(on_polygon(pts, z)) < 1e-12


@pytest.mark.parametrize("a, b", PAIRS, ids=[f"{a}-{b}" for a, b in PAIRS])
def test_features_align_corners_and_trace_the_inputs(a, b):
    A, B = shapes.get(a, 256), shapes.get(b, 256)
    s, t = correspond(A, B, 256, align="features")
    assert s.shape == t.shape == (256,)
    assert np.max(on_polygon(s, A)) < 1e-9 and np.max(on_polygon(t, B)) < 1e-9
    assert np.all(disc.dist(s, np.roll(s, -1)) > 0) and np.all(disc.dist(t, np.roll(t, -1)) > 0)
    s0, t0 = correspond(A, B, 256)
    old = corner_ratio(A, B, core.blend(s0, t0, 0.5).vertices)
    new = corner_ratio(A, B, core.blend(s, t, 0.5).vertices)
    # the bound; measured 1.00, 0.87, 1.00, 0.80, 0.40 against shift's 1.33, 1.27, 1.40, 1.27, 0.50
    assert new <= 1.05 and new <= old


def test_shift_is_unchanged_and_bad_align_is_named():
    A, B = shapes.get("bat", 64), shapes.get("fish", 64)
    np.testing.assert_array_equal(correspond(A, B, 64)[1], correspond(A, B, 64, align="shift")[1])
    with pytest.raises(ValueError, match="unknown align 'corners'"):
        correspond(A, B, 64, align="corners")


def _fitted_pair(tiling: tuple[int, int] = (7, 3)) -> tuple[np.ndarray, np.ndarray]:
    from tiler.animate.motifs import fitted

    p, q = tiling
    return tuple(fitted(x, p=p, q=q, symmetry="tile")[0] for x in ("bat", "butterfly"))


def test_features_is_the_tilers_default_and_shift_still_reachable():
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene
    from tiler.cli import build_parser
    from tiler.defaults import DEFAULTS

    assert DEFAULTS["align"] == "features" and Scene().align is None  # unset: the tiler's default
    src, tgt = _fitted_pair()
    for scene, align in ((Scene(n=64), "features"), (Scene(n=64).with_overrides(align="shift"), "shift")):
        anim = Animation(scene, (64, 64))
        want = correspond(src, tgt, 64, align=align)
        np.testing.assert_allclose(anim.source_curves[0], want[0], atol=1e-12)
        np.testing.assert_allclose(anim.target_curves[0], want[1], atol=1e-12)
    # the two differ (else this test could not tell them apart)
    assert np.max(np.abs(correspond(src, tgt, 64)[1] - correspond(src, tgt, 64, align="features")[1])) > 1e-3
    args = build_parser().parse_args(["still", "--align", "shift", "--out", "x.png"])
    assert Scene().with_overrides(align=args.align).align == "shift"
    assert build_parser().parse_args(["blend", "--out", "x.svg"]).align == "features"


def test_scene_key_and_flag_reach_the_animation():
    from tiler.animate.scene import Scene
    from tiler.animate.sequence import Sequence

    def first_pair(scene):
        pair = Sequence.from_scene(scene, strict=True).segments[0]._blenders[0]._pair
        return np.asarray(pair.z0), np.asarray(pair.z1)

    # a sequence corresponds by shift unless told (a keyframe shared by two segments stays one polygon)
    for scene, align in ((Scene(n=64), "shift"), (Scene(n=64).with_overrides(align="features"), "features")):
        A, B = first_pair(scene)
        want = correspond(*_fitted_pair(), 64, align=align)
        np.testing.assert_allclose(A, want[0], atol=1e-12)
        np.testing.assert_allclose(B, want[1], atol=1e-12)
    assert Scene(n=64).with_overrides(align="features").version == 2
    with pytest.raises(ValueError, match=r"align must be 'shift' or 'features'"):
        Scene(align="corners")


def test_a_uniform_tiling_takes_the_default_alignment():
    # align = "features" used to be refused with a uniform tiling; as the default it must draw there
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    anim = Animation(Scene(n=64, tiling="rr{7,3}"), (64, 64))
    motif = anim.motif(0.5)
    d, delta, _ = core.invariants(motif[0])
    assert len(motif) == 1 and np.max(np.abs(motif[0])) < 1 and core.is_closed(d, delta, tol=1e-8)


def hausdorff(p: np.ndarray, q: np.ndarray) -> float:
    """Symmetric hyperbolic Hausdorff distance between two closed polygons (both densely resampled)."""
    p, q = core.resample(p, 1024), core.resample(q, 1024)
    d = disc.dist(p[:, None], q[None, :])
    return float(max(d.min(0).max(), d.min(1).max()))


@pytest.mark.parametrize("a, b, move", [("bat", "butterfly", 0), ("wolf", "fish", 0), ("star", "heart", 0), ("fish", "bird", 0.8 - 0.3j)])
def test_corresponded_curves_stay_within_one_edge_of_their_inputs(a, b, move):
    # a Möbius placement out toward the rim (|z| up to ~0.99) is what users bring as well
    A, B = (disc.to_origin(shapes.get(x, 256), -move) for x in (a, b))
    s, t = correspond(A, B, 256, align="features")
    for got, given in ((s, A), (t, B)):
        mean_edge = float(np.sum(disc.dist(given, np.roll(given, -1)))) / 256
        assert hausdorff(got, given) < mean_edge  # measured 0.2-0.7 of it at the origin


def test_large_n_aligns_on_a_bounded_grid():
    # n = 20,000 would need a 3.6 GB dynamic programme at full size; the map is found on
    # MAX_SAMPLES samples and still puts every vertex on its input polygon
    from core.align import MAX_SAMPLES

    A, B = shapes.get("bat", 256), shapes.get("butterfly", 256)
    s, t = correspond(A, B, 20_000, align="features")
    assert MAX_SAMPLES <= 4096 and s.shape == t.shape == (20_000,)
    assert np.max(on_polygon(s[::50], A)) < 1e-9 and np.max(on_polygon(t[::50], B)) < 1e-9
    assert np.all(disc.dist(s, np.roll(s, -1)) > 0) and np.all(disc.dist(t, np.roll(t, -1)) > 0)

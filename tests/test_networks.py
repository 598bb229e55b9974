"""Networks of different sizes: extra curves grow from (or shrink to) a point; built-in networks."""

from __future__ import annotations

import numpy as np
import pytest

from core import disc, shapes
from core.grow import POINT_RADIUS, pair_networks, point_curve
from tiler.animate.sequence import MotifKey, Sequence

N = 48


def sides(z: np.ndarray) -> np.ndarray:
    return disc.dist(z, np.roll(z, -1))


def test_point_curve_is_a_tiny_hyperbolic_circle():
    c = 0.3 - 0.4j
    z = point_curve(c, 40)
    np.testing.assert_allclose(disc.dist(c, z), POINT_RADIUS, rtol=1e-9)
    assert disc.centroid(z) == pytest.approx(c, abs=1e-12)


def test_pairing_leaves_the_extra_curves_unpaired():
    a = [point_curve(x, 8, 0.1) for x in (-0.5, 0.0, 0.5)]
    b = [point_curve(0.45, 8, 0.1)]
    assert pair_networks(a, b, "order") == [(0, 0), (1, None), (2, None)]
    assert pair_networks(a, b, "nearest") == [(2, 0), (0, None), (1, None)]
    assert pair_networks(b, a, "nearest") == [(0, 2), (None, 0), (None, 1)]
    with pytest.raises(ValueError, match="empty network"):
        pair_networks([], b)


def test_builtin_networks_have_their_curves():
    assert len(shapes.outline("wolf-face")) == 4
    assert len(shapes.outline("bat-body")) == 3


@pytest.mark.parametrize(
    "source, target, sizes",
    [("bat-body", "fish", (3, 1)), ("fish", "wolf-face", (1, 4))],
    ids=["3->1", "1->4"],
)
def test_unequal_networks_animate_closed(source, target, sizes):
    seq = Sequence([MotifKey(source), MotifKey(target)], loop="once", n=N, p=7, q=3, symmetry="tile", strict=True)
    assert [len(k) for k in seq.keyframes] == list(sizes)
    track = seq.segments[0]
    d0 = [sides(np.asarray(b._pair.z0)) for b in track._blenders]
    d1 = [sides(np.asarray(b._pair.z1)) for b in track._blenders]
    for t in np.linspace(0.0, 1.0, 11):
        motif = seq.at(float(t))
        assert len(motif) == max(sizes)
        for k, z in enumerate(motif):
            assert np.all(np.abs(z) < 1.0)
            # eq. 14: every side, the closing one included, has the interpolated length: closed
            np.testing.assert_allclose(sides(z), (1 - t) * d0[k] + t * d1[k], rtol=1e-7, atol=1e-12)
    # the curves without a partner are points at the side where they are missing
    lonely = range(min(sizes), max(sizes))
    small_end = seq.at(0.0) if sizes[0] < sizes[1] else seq.at(1.0)
    for k in lonely:
        assert np.max(disc.dist(small_end[k], np.mean(small_end[k]))) < 2 * POINT_RADIUS


def test_wolf_face_into_bat_by_nearest_pairs_features():
    seq = Sequence([MotifKey("wolf-face"), MotifKey("bat-body")], loop="once", n=N, p=7, q=3,
                   symmetry="tile", pairing="nearest", strict=True)
    # the head outline (curve 0) becomes the body (curve 2); the nose (curve 3) shrinks to a point
    end = seq.at(1.0)
    assert len(end) == 4
    bat = seq.keyframes[1]
    gaps = [min(np.max(np.abs(end[0] - np.roll(b, s))) for s in range(N)) for b in bat]
    assert int(np.argmin(gaps)) == 2 and min(gaps) < 1e-10
    assert np.max(disc.dist(end[3], np.mean(end[3]))) < 2 * POINT_RADIUS


@pytest.mark.gl
def test_cli_renders_a_growing_network(tmp_path, gl_context, capsys):
    from tiler.cli import main

    out = tmp_path / "frames"
    code = main(["render", "--sequence", "fish,wolf-face,bat-body", "--loop", "cycle", "--n", "32",
                 "--size", "64x64", "--duration", "0.4", "--fps", "10", "--out", f"{out}/"])
    assert code == 0, capsys.readouterr().err
    assert len(list(out.glob("*.png"))) == 4

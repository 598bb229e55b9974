"""Blending to infinity (paper §6, Fig. 8) from the scene and the CLI: closed, congruent, inside the disc."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core import disc
from tiler.animate.scene import Scene
from tiler.animate.sequence import INFINITY_REACH, MotifKey, Sequence

N = 48
ANGLE = 30.0


def edge_lengths(z: np.ndarray) -> np.ndarray:
    """Hyperbolic lengths of every side, the closing side z_{n-1} -> z_0 included."""
    return disc.dist(z, np.roll(z, -1))


@pytest.fixture(scope="module")
def travel():
    scene = Scene(n=N).with_overrides(to_infinity=ANGLE)
    assert scene.target == "infinity" and scene.direction == ANGLE
    seq = Sequence.from_scene(scene, strict=True)
    return seq, [(t, seq.at(t)) for t in np.linspace(0.0, 1.0, 41)]


def test_every_frame_is_a_closed_congruent_copy_inside_the_disc(travel):
    seq, frames = travel
    source = seq.keyframes[0][0]
    want = edge_lengths(source)
    for t, motif in frames:
        z = motif[0]
        assert np.max(np.abs(z)) < 1.0
        # an isometric image of the source: every side, the closing one too, keeps its length
        np.testing.assert_allclose(edge_lengths(z), want, rtol=1e-5, err_msg=f"t = {t}")
    far = frames[-1][1][0]
    assert 1.0 - np.max(np.abs(far)) == pytest.approx(1.0 - INFINITY_REACH, rel=1e-6)
    # the travel is steady in the Euclidean picture: the farthest point moves outward every frame
    reach = [np.max(np.abs(m[0])) for _, m in frames]
    assert np.all(np.diff(reach) > 0)


def test_every_tiles_copy_travels_to_its_own_boundary_point(travel):
    from tiler.group.tiles import tiles

    seq, frames = travel
    base = disc.centroid(seq.keyframes[0][0])
    # the end of the geodesic from the centroid in the direction: e^{i angle} seen from there
    zeta = disc.mobius(disc.translation(base), np.exp(1j * math.radians(ANGLE)))
    ts = tiles(7, 3, min_size=0.01)
    m = ts.matrices
    for t, motif in frames:
        copies = disc.mobius(m[:, None], motif[0][None, :])
        assert np.all(np.abs(copies) < 1.0), t
    copies = disc.mobius(m[:, None], frames[-1][1][0][None, :])
    ends = disc.mobius(m, np.full(len(m), zeta))
    assert np.max(np.abs(copies - ends[:, None])) < 1e-3


def test_scene_key_and_loops(tmp_path):
    from tiler.animate.scene import load_scene

    path = tmp_path / "inf.toml"
    path.write_text('version = 2\nsource = "fish"\ntarget = "infinity"\ndirection = -90.0\n[timeline]\nmode = "once"\n')
    scene = load_scene(path)
    seq = Sequence.from_scene(scene.with_overrides(n=N), strict=True)
    z = seq.at(1.0)[0]
    assert 1.0 - np.max(np.abs(z)) == pytest.approx(1e-9, rel=1e-6)
    zeta = disc.mobius(disc.translation(disc.centroid(seq.keyframes[0][0])), -1j)  # straight down from the centroid
    assert np.max(np.abs(z - zeta)) < 1e-3
    # a motif "infinity" in a sequence moves the motif before it; a cycle comes back from there
    back = Sequence([MotifKey("bat"), MotifKey("infinity", direction=180.0)], loop="cycle", n=N, strict=True)
    assert np.max(np.abs(back.at(0.5)[0])) == pytest.approx(INFINITY_REACH, abs=1e-12)
    np.testing.assert_allclose(back.at(1.0)[0], back.at(0.0)[0], atol=1e-9)
    with pytest.raises(ValueError, match=r"motif\[0\]: the first motif cannot be 'infinity'"):
        Sequence([MotifKey("infinity"), MotifKey("bat")], n=N)

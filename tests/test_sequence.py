"""Sequences of motifs (A → B → C, pingpong / once / cycle), scene version 2 and the --sequence flag."""

from __future__ import annotations

import numpy as np
import pytest

from core.correspond import counterclockwise
from core.resample import resample
from tiler.animate.clock import Timeline
from tiler.animate.motifs import fitted
from tiler.animate.scene import Scene
from tiler.animate.sequence import MotifKey, Sequence

N = 48
SHAPES = ("bat", "butterfly", "fish")


def roll_distance(a: list[np.ndarray], b: list[np.ndarray]) -> float:
    """Largest vertex distance between two networks, minimised over cyclic relabelling of each curve."""
    assert len(a) == len(b)
    worst = 0.0
    for x, y in zip(a, b):
        assert x.shape == y.shape
        worst = max(worst, min(float(np.max(np.abs(x - np.roll(y, s)))) for s in range(y.size)))
    return worst


def expected_keyframe(shape: str) -> list[np.ndarray]:
    """The shape as the tiler places it, computed here from the pieces (fit, orient, resample)."""
    return [resample(counterclockwise(c), N) for c in fitted(shape, p=7, q=3, symmetry="tile")]


@pytest.fixture(scope="module", params=["once", "pingpong", "cycle"])
def seq(request) -> Sequence:
    return Sequence([MotifKey(s) for s in SHAPES], loop=request.param, n=N, p=7, q=3, symmetry="tile", strict=True)


def test_motif_at_each_keyframe_is_that_shape(seq):
    for k, shape in enumerate(SHAPES):
        want = expected_keyframe(shape)
        got = seq.at(seq.times[k])
        assert len(got) == len(want)
        if k < len(seq.segments):  # where a segment starts, even vertex for vertex
            for g, w in zip(got, want):
                np.testing.assert_allclose(g, w, rtol=0, atol=1e-10)
        assert roll_distance(got, want) < 1e-10
    # arriving at each keyframe from the segment before it shows the same curve (relabelled)
    for i, segment in enumerate(seq.segments):
        j = (i + 1) % len(SHAPES)
        assert roll_distance(segment.at(1.0), expected_keyframe(SHAPES[j])) < 1e-10


def test_motion_is_continuous_across_keyframes_and_the_loop(seq):
    # interior keyframes, and in a cycle the wrap from the last segment into the first
    marks = list(seq.times[1:-1]) + ([seq.times[-1], 1.0] if seq.loop == "cycle" else [])
    for mark in marks:
        gaps = []
        for h in (1e-3, 1e-4):
            left = seq.at(mark - h)
            right = seq.at(min(mark + h, 1.0)) if mark < 1.0 else seq.at(0.0 + h)
            gaps.append(roll_distance(left, right))
        # the motion is Lipschitz in t: the jump across the keyframe shrinks with the step
        assert gaps[0] < 0.05 and gaps[1] < 0.25 * gaps[0] + 1e-12, (mark, gaps)
    # the loop: the frame after the last is the first again
    tl = Timeline(duration=2.0, fps=20.0, mode=seq.loop if seq.loop != "once" else "pingpong")
    ts = tl.frame_t()
    first, last, wrap = seq.at(ts[0]), seq.at(ts[-1]), seq.at(float(tl.t_at(tl.duration)))
    assert roll_distance(first, wrap) < 1e-10
    assert roll_distance(last, first) < 0.1  # one frame's step, not a jump to another shape


def test_sequence_visits_the_middle_shape_in_each_mode():
    times = {}
    for loop in ("once", "pingpong", "cycle"):
        times[loop] = Sequence([MotifKey(s) for s in SHAPES], loop=loop, n=N, p=7, q=3, symmetry="tile").times
    assert times["once"] == times["pingpong"] == [0.0, 0.5, 1.0]
    assert times["cycle"] == pytest.approx([0.0, 1 / 3, 2 / 3])


def test_hold_keeps_the_keyframe_still():
    keys = [MotifKey("bat", hold=0.2), MotifKey("fish", at=1.0)]
    seq = Sequence(keys, loop="once", n=N, p=7, q=3, symmetry="tile")
    for t in (0.0, 0.1, 0.2):
        np.testing.assert_allclose(seq.at(t)[0], expected_keyframe("bat")[0], atol=1e-10)
    assert roll_distance(seq.at(0.21), expected_keyframe("bat")) > 1e-3


def test_cycle_timeline_wraps_without_a_jump():
    tl = Timeline(duration=4.0, fps=10.0, mode="cycle", easing="linear", hold=0.5)
    assert float(tl.t_at(0.0)) == 0.0 and float(tl.t_at(0.5)) == 0.0
    assert float(tl.t_at(4.0 - 1e-9)) == pytest.approx(1.0, abs=1e-8)
    assert float(tl.t_at(4.0)) == 0.0
    assert np.all(np.diff(tl.frame_t()) >= 0)


# -- scene files -------------------------------------------------------------------------------


def test_version_2_scene_loads_and_round_trips(tmp_path):
    from tiler.animate.scene import load_scene, save_scene

    path = tmp_path / "seq.toml"
    path.write_text(
        'version = 2\npairing = "nearest"\n'
        '[[motif]]\nat = 0.0\nshape = "bat"\nhold = 0.1\n'
        '[[motif]]\nat = 0.6\nshape = "butterfly"\nmethod = "curvature"\n'
        '[[motif]]\nshape = "fish"\nat = 1.0\n'
    )
    scene = load_scene(path)
    assert scene.version == 2 and scene.pairing == "nearest"
    assert [k.shape for k in scene.motifs] == list(SHAPES)
    assert scene.motifs[0].hold == 0.1 and scene.motifs[1].method == "curvature"
    again = load_scene(save_scene(scene, tmp_path / "again.toml"))
    assert again == scene


def test_version_1_files_load_as_before_and_v2_keys_name_their_version(tmp_path):
    from tiler.animate.scene import load_scene

    v1 = tmp_path / "v1.toml"
    v1.write_text('source = "heart"\ntarget = "star"\n')
    scene = load_scene(v1)
    assert scene.version == 1 and scene.motifs == () and "version" not in scene.to_dict()
    bad = tmp_path / "bad.toml"
    bad.write_text('[[motif]]\nshape = "bat"\n[[motif]]\nshape = "fish"\n')
    with pytest.raises(ValueError, match=r"bad\.toml: key 'motif' needs version = 2 .*version 1"):
        load_scene(bad)
    bad.write_text('version = 2\nmotifs = 3\n')
    with pytest.raises(ValueError, match=r"unknown key 'motifs'; did you mean 'motif'"):
        load_scene(bad)
    bad.write_text('version = 3\n')
    with pytest.raises(ValueError, match=r"version must be one of 1, 2, got 3"):
        load_scene(bad)
    bad.write_text('version = 2\n[[motif]]\nshape = "bat"\nwhen = 0\n[[motif]]\nshape = "fish"\n')
    with pytest.raises(ValueError, match=r"unknown key 'motif\[0\]\.when'"):
        load_scene(bad)
    bad.write_text('version = 2\n[[motif]]\nshape = "bat"\n[[motif]]\nshape = "fish"\nat = 0.0\n')
    with pytest.raises(ValueError, match=r"motif\[0\]: at = 0 plus hold = 0 must come before"):
        load_scene(bad)
    bad.write_text('version = 2\n[[motif]]\nshape = "bat"\n')
    with pytest.raises(ValueError, match=r"a sequence needs at least 2 motifs"):
        load_scene(bad)


def test_sequence_flag_overrides_the_scene():
    scene = Scene().with_overrides(sequence="bat, butterfly,fish", loop="cycle")
    assert scene.version == 2 and [k.shape for k in scene.motifs] == list(SHAPES)
    assert scene.timeline.mode == "cycle"


def test_animation_uses_the_sequence(tmp_path):
    from tiler.animate.animation import Animation

    anim = Animation(Scene(n=N).with_overrides(sequence="bat,butterfly,fish", loop="once"), (64, 64), strict=True)
    for k, shape in enumerate(SHAPES):
        assert roll_distance(anim.motif(anim.track.times[k]), expected_keyframe(shape)) < 1e-10


def test_unknown_shape_in_a_sequence_is_one_clear_error():
    with pytest.raises(ValueError, match=r"motif 1 'dragon': unknown shape"):
        Sequence([MotifKey("bat"), MotifKey("dragon")], n=N)


@pytest.mark.parametrize(
    "argv, message",
    [
        (("--sequence", "bat"), r"a sequence needs at least 2 motifs, got 1"),
        (("--sequence", "bat,dragon"), r"motif 1 'dragon': unknown shape"),
        (("--sequence", "infinity,bat"), r"the first motif cannot be 'infinity'"),
    ],
)
def test_bad_sequences_on_the_command_line_exit_2(tmp_path, capsys, argv, message):
    import re

    from tiler.cli import main

    out = tmp_path / "x.png"
    code = main(["still", *argv, "--n", "32", "--size", "32x32", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and re.search(message, err), err
    assert err.startswith("tiler: error: ") and err.count("\n") == 1
    assert not any(tmp_path.iterdir())

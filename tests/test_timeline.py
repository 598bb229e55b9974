"""Timeline: t over a seamless loop, easing, holds, the camera path and the per-frame motif."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core import disc
from tiler.animate.camera import Keyframe, ViewPath, view_matrix, view_parameters
from tiler.animate.clock import EASINGS, Timeline
from tiler.animate.track import BlendFailure, BlendTrack


@pytest.mark.parametrize("easing", sorted(EASINGS))
def test_easings_fix_ends_and_are_symmetric(easing):
    f = EASINGS[easing]
    x = np.linspace(0, 1, 101)
    y = f(x)
    assert y[0] == 0 and y[-1] == 1
    assert np.all(np.diff(y) >= 0)
    np.testing.assert_allclose(f(1 - x), 1 - y, atol=1e-15)


def test_smoothstep_starts_and_stops_at_rest():
    h = 1e-4
    assert EASINGS["smoothstep"](np.array(h)) / h < 1e-3  # speed ~ 6h at the end, vs 1 for linear
    assert (1 - EASINGS["smoothstep"](np.array(1 - h))) / h < 1e-3


@pytest.mark.parametrize("easing", sorted(EASINGS))
def test_pingpong_loops_seamlessly_and_is_a_palindrome(easing):
    tl = Timeline(duration=3.0, fps=20, hold=0.4, easing=easing)
    assert tl.n_frames == 60
    # The frame after the last is the first again: t is periodic with the duration.
    s = np.linspace(0, 3, 257)
    np.testing.assert_allclose(tl.t_at(s + 3.0), tl.t_at(s), atol=1e-12)
    assert tl.t_at(3.0) == tl.t_at(0.0) == 0.0
    # Going up and coming back visit the same values: t(H + x) = t(D − x) for x in [0, ramp].
    ramp = 0.5 * (3.0 - 2 * 0.4)
    x = np.linspace(0, ramp, 50)
    np.testing.assert_allclose(tl.t_at(0.4 + x), tl.t_at(3.0 - x), atol=1e-12)
    t = tl.frame_t()
    assert t.min() == 0.0 and t.max() == 1.0
    # Holds: 0.4 s at each end at 20 fps = 8 frames at t = 0 and at t = 1 (plus the ramp's own end frame).
    assert np.count_nonzero(t == 0.0) in (8, 9)
    assert np.count_nonzero(t == 1.0) in (8, 9)
    # The largest step between consecutive frames, wrap-around included, is the ramp's own.
    steps = np.abs(np.diff(np.append(t, t[0])))
    expected_max = {"linear": 1 / (ramp * 20), "smoothstep": 1.5 / (ramp * 20)}[easing]
    assert steps.max() <= expected_max + 1e-9


def test_once_ends_exactly_at_end_and_never_goes_back():
    tl = Timeline(duration=2.0, fps=15, mode="once", hold=0.2, start=0.25, end=0.75)
    t = tl.frame_t()
    assert len(t) == 30
    assert t[0] == 0.25 and t[-1] == 0.75
    assert np.all(np.diff(t) >= 0)


def test_single_frame_timeline():
    tl = Timeline(duration=0.01, fps=30, hold=0.0, mode="once")
    assert tl.n_frames == 1
    np.testing.assert_array_equal(tl.frame_t(), [0.0])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"hold": 2.0}, "timeline.hold"),
        ({"duration": 0}, "timeline.duration"),
        ({"fps": -1}, "timeline.fps"),
        ({"easing": "bounce"}, "timeline.easing must be one of linear, smoothstep"),
        ({"mode": "loop"}, "timeline.mode"),
        ({"start": float("nan")}, "timeline.start"),
    ],
)
def test_timeline_validation_names_the_key(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Timeline(**kwargs)


def test_view_matrix_moves_center_to_origin_and_round_trips():
    rng = np.random.default_rng(3)
    for _ in range(20):
        c = complex(*rng.uniform(-0.6, 0.6, 2))
        a = float(rng.uniform(-3, 3))
        m = view_matrix(c, a)
        assert abs(disc.mobius(m, c)) < 1e-14
        # The rotation part: a direction at the centre turns by the angle.
        eps = 1e-7
        w = disc.mobius(m, disc.exp(eps * (1 - abs(c) ** 2), c))  # a step along +x from c
        assert abs(math.remainder(np.angle(w) - a, 2 * math.pi)) < 1e-5
        c2, a2 = view_parameters(m)
        assert abs(c2 - c) < 1e-12
        assert abs(math.remainder(a2 - a, 2 * math.pi)) < 1e-12


def test_view_path_follows_the_geodesic_between_keyframes():
    k0 = Keyframe(at=0.0, center=0.1 + 0.2j, angle=0.0)
    k1 = Keyframe(at=0.5, center=-0.4 + 0.3j, angle=1.0)
    k2 = Keyframe(at=1.0, center=0.1 + 0.2j, angle=0.0)
    path = ViewPath((k0, k1, k2))
    assert path.pose(0.0) == (k0.center, 0.0)
    c, a = path.pose(0.5)
    assert abs(c - k1.center) < 1e-14 and a == 1.0
    d = disc.dist(k0.center, k1.center)
    for f in (0.1, 0.25, 0.4):
        c, a = path.pose(f)
        # On the geodesic: the two distances add up, in proportion f / 0.5.
        np.testing.assert_allclose(disc.dist(k0.center, c), d * f / 0.5, rtol=1e-12)
        np.testing.assert_allclose(disc.dist(c, k1.center), d * (1 - f / 0.5), rtol=1e-12, atol=1e-14)
        assert a == pytest.approx(f / 0.5)
    # Seamless loop when the path ends where it started.
    np.testing.assert_allclose(path.at(1.0), path.at(0.0), atol=1e-14)


def test_view_path_validation():
    with pytest.raises(ValueError, match="increasing order"):
        ViewPath((Keyframe(at=0.5), Keyframe(at=0.2)))
    with pytest.raises(ValueError, match=r"view\[1\].center"):
        ViewPath((Keyframe(), Keyframe(at=1.0, center=1.2)))
    with pytest.raises(ValueError, match="at least one"):
        ViewPath(())


# -- BlendTrack -------------------------------------------------------------------------------


class _FlakyBlender:
    """Stand-in for core.Blender that cannot close given values of t (the real one almost always can)."""

    instances: list["_FlakyBlender"] = []

    def __init__(self, source, target, method="angle", fail_at=()):
        self.source, self.target = np.asarray(source), np.asarray(target)
        self.fail_at = set(fail_at)
        self.calls: list[float] = []

    def at(self, t):
        import core

        self.calls.append(t)
        if round(t, 6) in self.fail_at:
            raise core.BlendError(f"closure residual 1e-2 at t={t}")

        class _Blend:
            vertices = (1 - t) * self.source + t * self.target

        return _Blend()


@pytest.fixture
def flaky(monkeypatch):
    import core

    fail_at = {0.3, 0.4}
    monkeypatch.setattr(core, "Blender", lambda s, t, method="angle": _FlakyBlender(s, t, method, fail_at))
    src = [np.array([0.1, 0.1j, -0.1]), np.array([0.2, 0.2j, -0.2])]
    tgt = [np.array([0.3, 0.3j, -0.3]), np.array([0.4, 0.4j, -0.4])]
    return src, tgt


def test_unclosable_frames_hold_the_last_closed_motif(flaky):
    src, tgt = flaky
    messages: list[str] = []
    track = BlendTrack(src, tgt, warn=messages.append)
    ts = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    motifs = [track.at(t) for t in ts]
    for k in (3, 4):  # t = 0.3 and 0.4 show t = 0.2's motif
        for curve, held in zip(motifs[k], motifs[2]):
            np.testing.assert_array_equal(curve, held)
    np.testing.assert_allclose(motifs[5][0], 0.5 * src[0] + 0.5 * tgt[0])
    assert track.failures == [0.3, 0.4]
    # one run of failed frames, told once at its first frame
    assert len(messages) == 1 and "t = 0.3000" in messages[0] and "until a frame closes again" in messages[0]
    summary = track.summary(total=len(ts))
    assert summary.startswith("2 of 6 frames could not be closed (t = 0.300, 0.400)")


def test_a_failed_t_is_not_solved_again_and_each_run_is_told_once(flaky):
    src, tgt = flaky
    messages: list[str] = []
    track = BlendTrack(src, tgt, warn=messages.append)
    there_and_back = [0.2, 0.3, 0.4, 0.5, 0.4, 0.3, 0.2, 0.3]
    motifs = [track.at(t) for t in there_and_back]
    calls = track._blenders[0].calls
    assert sorted(round(t, 6) for t in calls) == [0.2, 0.3, 0.4, 0.5]  # each t solved once
    assert track.failures == [0.3, 0.4, 0.4, 0.3, 0.3]
    # three runs of failed frames (0.3-0.4 there, 0.4-0.3 back, 0.3 again): three lines, each at the run's first t
    assert [m.split(":")[0] for m in messages] == ["t = 0.3000", "t = 0.4000", "t = 0.3000"]
    for k in (4, 5):  # on the way back the held motif is t = 0.5's
        for curve, held in zip(motifs[k], motifs[3]):
            np.testing.assert_array_equal(curve, held)
    for curve, held in zip(motifs[7], motifs[6]):  # and then t = 0.2's
        np.testing.assert_array_equal(curve, held)
    strict = BlendTrack(src, tgt, strict=True)
    strict.at(0.2)
    for _ in range(2):  # the second time from the record of the first
        with pytest.raises(BlendFailure, match=r"t = 0\.3 cannot be closed \(closure residual"):
            strict.at(0.3)


def test_strict_stops_naming_t(flaky):
    src, tgt = flaky
    track = BlendTrack(src, tgt, strict=True)
    track.at(0.2)
    with pytest.raises(BlendFailure, match=r"t = 0\.3 cannot be closed"):
        track.at(0.3)


def test_cache_returns_the_same_motif_without_solving_again(flaky):
    src, tgt = flaky
    track = BlendTrack(src, tgt)
    first = track.at(0.25)
    calls = len(track._blenders[0].calls)
    again = track.at(0.25 + 1e-15)  # a ping-pong's way back lands on the same t up to rounding
    assert len(track._blenders[0].calls) == calls
    assert again is first
    assert track.summary() is None


def _real_pair(n=64):

    from tiler.animate.motifs import motif_pair

    return motif_pair("bat", "butterfly", n=n, p=7, q=3, symmetry="tile")


def test_real_blend_track_is_deterministic_and_closed():
    src, tgt = _real_pair()
    tl = Timeline(duration=1.0, fps=12, hold=0.1)
    ts = tl.frame_t()
    a = BlendTrack(src, tgt)
    b = BlendTrack(src, tgt)
    for t in ts:
        for ca, cb in zip(a.at(t), b.at(t)):
            np.testing.assert_array_equal(ca, cb)
    assert a.failures == []
    # t = 0 is the source motif itself.
    for curve, source in zip(a.at(0.0), src):
        np.testing.assert_allclose(np.asarray(curve), np.asarray(source), atol=1e-9)


def test_cli_holds_warns_and_counts_or_stops_with_strict(flaky, tmp_path, capsys):
    """`tiler render` over frames that cannot close: warnings and a count, or --strict's one-line error."""
    import imageio.v3 as iio

    from tiler.cli import main

    args = ["render", "--size", "64x64", "--n", "32", "--duration", "2", "--fps", "10", "--hold", "0", "--easing", "linear"]
    assert main([*args, "--out", f"{tmp_path}/a/"]) == 0
    err = capsys.readouterr().err
    # Linear ping-pong at 10 fps over 2 s: t = 0, 0.1, ..., 1, 0.9, ..., 0.1 — t = 0.3 and 0.4 come up
    # on the way there and back: four frames in two runs, a warning at each run's first frame, and
    # the count at the end.
    assert err.count("tiler: warning: t = 0.3000") == 1 and err.count("tiler: warning: t = 0.4000") == 1
    assert err.index("t = 0.3000") < err.index("t = 0.4000")
    assert "4 of 20 frames could not be closed (t = 0.300, 0.400)" in err
    frames = [iio.imread(tmp_path / "a" / f"frame-{k:05d}.png") for k in range(20)]
    np.testing.assert_array_equal(frames[3], frames[2])  # t = 0.3 shows t = 0.2's motif
    np.testing.assert_array_equal(frames[4], frames[2])
    np.testing.assert_array_equal(frames[16], frames[15])  # on the way back, t = 0.5's
    np.testing.assert_array_equal(frames[17], frames[15])
    assert np.abs(frames[5].astype(int) - frames[2]).max() > 0
    assert np.abs(frames[15].astype(int) - frames[2]).max() > 0

    assert main([*args, "--strict", "--out", str(tmp_path / "b.gif")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [err[0]] and err[0].startswith("tiler: error: the in-between motif at t = 0.3 cannot be closed")
    assert not (tmp_path / "b.gif").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_a_fold_is_told_once_naming_its_t(monkeypatch):
    # a pair whose blend has a branch switch (core.Blender.folds) warns once, on the first frame
    import core

    class _Folding(_FlakyBlender):
        folds = (0.4022,)

    monkeypatch.setattr(core, "Blender", lambda s, t, method="angle": _Folding(s, t, method))
    src = [np.array([0.1, 0.1j, -0.1])]
    tgt = [np.array([0.3, 0.3j, -0.3])]
    messages: list[str] = []
    track = BlendTrack(src, tgt, warn=messages.append)
    assert track.folds == [(0, 0.4022)]
    for t in np.linspace(0, 1, 7):
        track.at(t)
    assert len(messages) == 1 and "jumps at t = 0.4022" in messages[0] and "--method curvature" in messages[0]
    # a pair without folds says nothing
    monkeypatch.setattr(core, "Blender", lambda s, t, method="angle": _FlakyBlender(s, t, method))
    quiet: list[str] = []
    track = BlendTrack(src, tgt, warn=quiet.append)
    track.at(0.5)
    assert quiet == [] and track.folds == []

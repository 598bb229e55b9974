"""Video output: frames read back match what was written, and nothing half-written ever appears."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from tiler.animate.video import FRAME_PATTERN, VideoWriter, check_output, output_kind, write_video

W, H = 96, 64


def synthetic(k: int, channels: int = 4) -> np.ndarray:
    """Frame k: a flat grey level 20 + 10 k, with a white square moving right by 4 px per frame."""
    frame = np.zeros((H, W, channels), np.uint8)
    frame[..., :3] = 20 + 10 * k
    frame[16:32, 4 * k : 4 * k + 16, :3] = 255
    if channels == 4:
        frame[..., 3] = 255
    return frame


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_output_kind_from_path(tmp_path):
    assert output_kind("a.mp4") == "mp4"
    assert output_kind("a.GIF") == "gif"
    assert output_kind("frames/") == "png"
    assert output_kind(tmp_path) == "png"  # an existing folder, no slash
    with pytest.raises(ValueError, match=r"\.mp4 or \.gif"):
        output_kind("a.avi")


def test_mp4_frames_read_back(tmp_path):
    import imageio.v3 as iio

    path = tmp_path / "clip.mp4"
    n = 12
    write_video((synthetic(k) for k in range(n)), path, (W, H), fps=24)
    frames = iio.imread(path, plugin="pyav")
    assert frames.shape == (n, H, W, 3)
    for k in range(n):
        expected = synthetic(k, 3).astype(int)
        # H.264 at crf 20 in yuv420p: flat areas within a few levels, the square's edges blur.
        background = np.abs(frames[k, 40:, :, :].astype(int) - expected[40:, :, :])
        assert background.mean() < 3, k
        square = frames[k, 18:30, 4 * k + 2 : 4 * k + 14].astype(int)
        assert square.min() > 200, k
    # The finished file has the usual permissions, not the temporary file's private 0600.
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask
    meta = iio.immeta(path, plugin="pyav")
    assert meta["codec"] == "h264"
    assert abs(meta["fps"] - 24) < 1e-6
    assert leftovers(tmp_path) == []


def test_gif_frames_read_back(tmp_path):
    import imageio.v3 as iio

    path = tmp_path / "clip.gif"
    n = 8
    write_video((synthetic(k, 3) for k in range(n)), path, (W, H), fps=10)
    frames = iio.imread(path, index=None)
    assert frames.shape[0] == n
    for k in range(n):
        # One palette for the loop: flat greys come back within a few levels (dithering).
        assert abs(frames[k, 40:, :, :3].astype(int).mean() - (20 + 10 * k)) < 6, k
    assert leftovers(tmp_path) == []


def test_png_sequence_exact(tmp_path):
    import imageio.v3 as iio

    folder = tmp_path / "frames"
    write_video((synthetic(k) for k in range(5)), f"{folder}/", (W, H), fps=30)
    names = sorted(os.listdir(folder))
    assert names == [FRAME_PATTERN.format(k) for k in range(5)]
    for k, name in enumerate(names):
        np.testing.assert_array_equal(iio.imread(folder / name), synthetic(k))
    # A second run replaces the earlier sequence as a whole (3 frames now, not 5).
    write_video((synthetic(k) for k in range(3)), folder, (W, H), fps=30)
    assert sorted(os.listdir(folder)) == [FRAME_PATTERN.format(k) for k in range(3)]
    assert leftovers(tmp_path) == []


def test_png_sequence_refuses_folder_with_other_files(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(FileExistsError, match="other files"):
        check_output(f"{tmp_path}/", (W, H))
    assert (tmp_path / "notes.txt").read_text() == "mine"


def test_error_midway_leaves_no_file_and_keeps_old_one(tmp_path):
    path = tmp_path / "clip.mp4"
    path.write_bytes(b"earlier video")

    def frames():
        for k in range(6):
            yield synthetic(k)
        raise RuntimeError("renderer crashed")

    with pytest.raises(RuntimeError, match="renderer crashed"):
        write_video(frames(), path, (W, H), fps=24)
    assert path.read_bytes() == b"earlier video"
    assert leftovers(tmp_path) == []


def test_keyboard_interrupt_midway_leaves_no_file(tmp_path):
    path = tmp_path / "clip.gif"

    def frames():
        yield synthetic(0)
        yield synthetic(1)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_video(frames(), path, (W, H), fps=24)
    assert not path.exists()
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize(
    "make_path, error, match",
    [
        (lambda d: d / "missing" / "clip.mp4", FileNotFoundError, "does not exist"),
        (lambda d: d / "file.txt" / "clip.mp4", NotADirectoryError, "not a folder"),
        (lambda d: d / "folder.mp4", IsADirectoryError, "it is a folder"),
    ],
)
def test_unwritable_output_fails_before_rendering(tmp_path, make_path, error, match):
    (tmp_path / "file.txt").write_text("x")
    (tmp_path / "folder.mp4").mkdir()
    with pytest.raises(error, match=match):
        VideoWriter(make_path(tmp_path), (W, H), fps=24)


def test_read_only_folder(tmp_path):
    if os.geteuid() == 0:
        # root writes into chmod 555 folders; sysfs refuses new files even to root.
        if not os.path.isdir("/sys/kernel"):
            pytest.skip("running as root and no sysfs to try")
        with pytest.raises(PermissionError, match="cannot write '/sys/kernel/clip.mp4'"):
            check_output("/sys/kernel/clip.mp4", (W, H))
        return
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        with pytest.raises(PermissionError, match="cannot write"):
            check_output(folder / "clip.mp4", (W, H))
    finally:
        folder.chmod(0o755)


def test_odd_size_mp4_rejected_and_wrong_frames(tmp_path):
    with pytest.raises(ValueError, match="even width and height"):
        check_output(tmp_path / "clip.mp4", (W + 1, H))
    with VideoWriter(tmp_path / "clip.gif", (W, H), fps=10) as video:
        with pytest.raises(ValueError, match=r"\(64, 96, 3 or 4\) uint8"):
            video.write(np.zeros((H, W + 2, 4), np.uint8))
        video.write(synthetic(0))
    assert (tmp_path / "clip.gif").exists()


def test_sigint_during_encoding_leaves_no_file(tmp_path):
    """A real Ctrl-C (SIGINT) in a process that is streaming frames: no file, no temporary left."""
    script = textwrap.dedent(
        f"""
        import sys, time
        import numpy as np
        from tiler.animate.video import VideoWriter
        frame = np.full(({H}, {W}, 4), 128, np.uint8)
        with VideoWriter(sys.argv[1], ({W}, {H}), fps=30) as video:
            for k in range(10_000):
                video.write(frame)
                if k == 5:
                    print("streaming", flush=True)
                time.sleep(0.01)
        """
    )
    path = tmp_path / "clip.mp4"
    proc = subprocess.Popen([sys.executable, "-c", script, str(path)], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "streaming"
        assert leftovers(tmp_path), "the temporary file should exist while streaming"
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode != 0
    assert not path.exists()
    assert leftovers(tmp_path) == []


# -- tiler render, end to end ---------------------------------------------------------------------


def run_tiler(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(["tiler", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_render_png_frames_are_the_timelines_frames(tmp_path):
    """Every frame of `tiler render --out DIR/` is the offscreen render of that frame's t; reruns are identical."""
    import imageio.v3 as iio

    from tiler import Renderer
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    args = ["render", "--size", "128x96", "--duration", "1", "--fps", "8", "--n", "96"]
    proc = run_tiler(*args, "--out", "a/", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "wrote a (8 frames, 128x96, 8 fps)" in proc.stdout
    names = sorted(os.listdir(tmp_path / "a"))
    assert names == [FRAME_PATTERN.format(k) for k in range(8)]
    scene = Scene(size=(128, 96), n=96).with_overrides(duration=1.0, fps=8.0)
    ts = scene.timeline.frame_t()
    assert ts[0] == 0 and ts.max() == 1.0  # the loop goes all the way to the target and back
    anim = Animation(scene, scene.size)
    view = anim.view(0.0)
    with Renderer(scene.size, style=anim.style) as renderer:
        for k in (0, 3, 5):
            expected = renderer.frame(anim.motif(ts[k]), anim.tiles(view), view=view.matrix)
            np.testing.assert_array_equal(iio.imread(tmp_path / "a" / names[k]), expected)
    assert np.abs(iio.imread(tmp_path / "a" / names[0]).astype(int) - iio.imread(tmp_path / "a" / names[4])).mean() > 5
    proc = run_tiler(*args, "--out", "b/", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for name in names:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_render_gif_loops(tmp_path):
    import imageio.v3 as iio

    proc = run_tiler("render", "--size", "96x96", "--duration", "1.2", "--fps", "10", "--n", "64", "--out", "x.gif", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    frames = iio.imread(tmp_path / "x.gif", index=None).astype(int)
    assert len(frames) == 12
    # Seamless: the last frame is as close to the first as neighbouring frames are to each other.
    step = np.mean([np.abs(frames[k + 1] - frames[k]).mean() for k in range(len(frames) - 1)])
    assert np.abs(frames[-1] - frames[0]).mean() <= 1.5 * step + 1
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize(
    "args, message",
    [
        (["--source", "unicorn"], "unknown shape"),
        (["--p", "4", "--q", "4"], "{4,4} is not a hyperbolic tiling"),
        (["--source", "missing.svg"], "missing.svg"),
        (["--out", "nowhere/x.mp4"], "folder 'nowhere' does not exist"),
        (["--out", "x.avi"], "use a name ending in .mp4 or .gif"),
        (["--size", "101x100"], "even width and height"),
        (["--scene", "nope.toml"], "scene file 'nope.toml' does not exist"),
        (["--hold", "3"], "timeline.hold"),
    ],
)
def test_render_errors_are_one_line_exit_2(tmp_path, args, message):
    full = ["render", "--out", "x.mp4", *args] if "--out" not in args else ["render", *args]
    proc = run_tiler(*full, cwd=tmp_path)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tiler: error: "), proc.stderr
    assert message in lines[0]
    assert not any(tmp_path.iterdir())  # nothing written, not even a temporary


def test_ctrl_c_during_tiler_render_leaves_no_file(tmp_path):
    proc = subprocess.Popen(
        ["tiler", "render", "--size", "320x240", "--duration", "30", "--out", "long.mp4"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        import time

        deadline = time.monotonic() + 60
        while not leftovers(tmp_path) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert leftovers(tmp_path), "the render never started writing"
        time.sleep(0.5)  # some frames into the encoder
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "tiler: interrupted" in err
    assert not (tmp_path / "long.mp4").exists()
    assert leftovers(tmp_path) == []

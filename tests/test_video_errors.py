"""The video writer's error paths: a full disk, a failing rename, Ctrl-C while the encoder
finishes, odd output folders. Never success over a corrupt file, never a temporary left."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from tiler.animate.video import FRAME_PATTERN, VideoWriter, check_output, write_video

W, H = 320, 240


def noise(k: int, channels: int = 4) -> np.ndarray:
    """Frames that compress badly, so that a few of them fill a small disk."""
    frame = np.random.default_rng(k).integers(0, 256, (H, W, channels), dtype=np.uint8)
    if channels == 4:
        frame[..., 3] = 255
    return frame


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@pytest.fixture
def full_disk(tmp_path):
    """A 300 KB tmpfs (needs root and mount); skipped where it cannot be made."""
    folder = tmp_path / "full"
    folder.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", str(folder)], capture_output=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {proc.stderr.decode().strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", "-l", str(folder)], capture_output=True)


@pytest.mark.parametrize("name, options", [("a.mp4", {}), ("a.gif", {}), ("a.mov", {}), ("frames/", {}), ("p.mp4", {"backend": "pipe"})])
def test_disk_full_is_named_and_leaves_nothing(full_disk, name, options):
    """Disk full while encoding: an OSError naming the cause, no file under the name, no temporary."""
    channels = 3 if name.endswith(".gif") else 4
    with pytest.raises(OSError, match="no space left on device") as info:
        write_video((noise(k, channels) for k in range(40)), f"{full_disk}/{name}", (W, H), fps=30, **options)
    assert "Broken pipe" not in str(info.value)
    assert str(full_disk / name.rstrip("/")) in str(info.value)
    assert os.listdir(full_disk) == []


def test_failing_rename_leaves_no_temporary(tmp_path, monkeypatch):
    """An immutable target: the rename fails, the error names it, the temporary goes."""
    import tiler.animate.video as video

    real = os.replace

    def refuse(src, dst, *args, **kwargs):
        if Path(dst).name == "clip.mp4":
            raise PermissionError(errno.EPERM, os.strerror(errno.EPERM), str(dst))
        return real(src, dst, *args, **kwargs)

    monkeypatch.setattr(video.os, "replace", refuse)
    with pytest.raises(OSError, match="cannot write .*clip.mp4.*operation not permitted"):
        write_video((noise(k) for k in range(3)), tmp_path / "clip.mp4", (W, H), fps=30)
    monkeypatch.undo()
    assert os.listdir(tmp_path) == []


def test_exit_discards_when_close_raises(tmp_path, monkeypatch):
    """``__exit__`` runs ``close()``; when the read-back check fails, the temporary is removed."""
    import tiler.animate.video as video

    def corrupt(self):
        raise OSError("cannot write 'x': the encoded file does not read back")

    monkeypatch.setattr(video.VideoWriter, "_verify", corrupt)
    with pytest.raises(OSError, match="does not read back"):
        with VideoWriter(tmp_path / "clip.webm", (W, H), fps=30) as writer:
            writer.write(noise(0))
    assert os.listdir(tmp_path) == []


def test_truncated_file_is_not_reported_as_success(tmp_path, monkeypatch):
    """An encoder that 'finishes' without its trailer (as on a full disk): the read-back check refuses it."""
    import tiler.animate.video as video

    def lose_trailer(self):
        encoder, self._encoder = self._encoder, None
        for packet in encoder.stream.encode():
            encoder.container.mux(packet)
        encoder.container.close()
        with open(self._tmp, "r+b") as f:  # cut the file short, as a full disk would
            f.truncate(os.path.getsize(self._tmp) // 3)

    monkeypatch.setattr(video.VideoWriter, "_finish", lose_trailer)
    with pytest.raises(OSError, match="clip.mp4.*(does not read back|holds)"):
        write_video((noise(k) for k in range(10)), tmp_path / "clip.mp4", (W, H), fps=30)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("delay", [0.0, 0.02, 0.08, 0.2])
def test_sigint_while_the_encoder_finishes(tmp_path, delay):
    """A real Ctrl-C just after the last frame, while the encoder flushes and the file is moved:
    either a complete file and nothing else, or nothing at all."""
    script = textwrap.dedent(
        """
        import sys
        import numpy as np
        from tiler.animate.video import VideoWriter
        rng = np.random.default_rng(0)
        frames = [rng.integers(0, 256, (480, 640, 4), dtype=np.uint8) for _ in range(4)]
        # as the renderer uses it: a with block, so an interrupt landing between the last statement
        # and __exit__ still reaches the writer (a bare __exit__ call could be pre-empted)
        with VideoWriter(sys.argv[1], (640, 480), fps=30, queue_size=60) as video:
            for k in range(60):
                video.write(frames[k % 4])
            print("closing", flush=True)
        print("closed", flush=True)
        """
    )
    path = tmp_path / "clip.mp4"
    proc = subprocess.Popen([sys.executable, "-c", script, str(path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "closing"
        if delay:
            import time

            time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert leftovers(tmp_path) == [], err
    if path.exists():
        import av

        with av.open(str(path)) as container:
            assert sum(1 for _ in container.decode(video=0)) == 60
    else:
        assert proc.returncode != 0 and "KeyboardInterrupt" in err


def test_empty_output_path_is_refused():
    with pytest.raises(ValueError, match="output path is empty"):
        check_output("", (W, H))


@pytest.mark.parametrize("out", [".", "./"])
def test_current_folder_gets_the_frames(tmp_path, monkeypatch, out):
    """``--out .`` writes the frames into the (empty) current folder as ``DIR/`` promises."""
    import imageio.v3 as iio

    monkeypatch.chdir(tmp_path)
    frames = [noise(k) for k in range(3)]
    write_video(frames, out, (W, H), fps=30)
    assert sorted(os.listdir(tmp_path)) == [FRAME_PATTERN.format(k) for k in range(3)]
    np.testing.assert_array_equal(iio.imread(tmp_path / FRAME_PATTERN.format(2)), frames[2])
    # A rerun with fewer frames replaces the sequence in place, in the same folder.
    write_video(frames[:2], out, (W, H), fps=30)
    assert sorted(os.listdir(tmp_path)) == [FRAME_PATTERN.format(k) for k in range(2)]
    assert not [p for p in tmp_path.parent.iterdir() if p.name.endswith((".part", ".old"))]


def test_current_folder_with_other_files_and_root_are_refused(tmp_path, monkeypatch):
    (tmp_path / "notes.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    for out in (".", "./"):
        with pytest.raises(FileExistsError, match="other files"):
            check_output(out, (W, H))
    with pytest.raises(FileExistsError, match="cannot write frames into '/'"):
        check_output("/", (W, H))
    assert os.listdir(tmp_path) == ["notes.txt"]


def test_old_frame_that_cannot_be_removed_is_an_error(tmp_path, monkeypatch):
    """Replacing a 5-frame sequence by 3: an old frame that cannot go is reported, not hidden."""
    folder = tmp_path / "fr"
    write_video((noise(k) for k in range(5)), f"{folder}/", (W, H), fps=30)
    real = os.unlink

    def stuck(path, *args, **kwargs):
        if Path(path).name == FRAME_PATTERN.format(4):
            raise PermissionError(errno.EPERM, os.strerror(errno.EPERM), str(path))
        return real(path, *args, **kwargs)

    monkeypatch.setattr(os, "unlink", stuck)
    with pytest.raises(OSError, match="operation not permitted.*frame-00004.png"):
        write_video((noise(k) for k in range(3)), folder, (W, H), fps=30)
    monkeypatch.undo()
    assert leftovers(folder) == [] and leftovers(tmp_path) == []


def test_tiler_render_on_a_full_disk_is_one_line_exit_2(full_disk):
    """The issue's reproduction through the command line: no "wrote", no file, the cause named."""
    (full_disk / "filler").write_bytes(bytes(280 * 1024))  # leave a few KB: a short render fills them
    proc = subprocess.run(
        ["tiler", "render", "--size", "320x240", "--duration", "1", "--fps", "10", "--n", "96", "--out", f"{full_disk}/a.mp4"],
        capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tiler: error: cannot write "), proc.stderr
    assert lines[0].endswith("a.mp4': no space left on device")
    assert "wrote" not in proc.stdout
    assert os.listdir(full_disk) == ["filler"]


def test_tiler_render_empty_out_refused(tmp_path):
    proc = subprocess.run(["tiler", "render", "--out", ""], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "tiler: error: the output path is empty: name a file such as out.mp4 or a folder such as frames/"
    assert list(tmp_path.iterdir()) == []

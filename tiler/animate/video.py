"""Offscreen video output: frames stream to an encoder, the file appears only when complete.

Three kinds of output, chosen by the path:

- ``FILE.mp4``: H.264 in yuv420p (plays everywhere; width and height must be even), encoded by
  the ffmpeg that ships with imageio-ffmpeg through its ``write_frames`` pipe — frames are
  streamed, never collected in memory, and ffmpeg encodes in its own process while the next
  frame renders;
- ``FILE.gif``: the same pipe through ffmpeg's palettegen/paletteuse (one palette for the loop);
- ``DIR/`` (a trailing slash, or an existing directory): numbered PNGs ``frame-00000.png`` ….

Everything is written under a temporary name beside the target and renamed onto it with
:func:`os.replace` only after the last frame, so a crash or Ctrl-C never leaves a truncated file
under the asked name. :func:`check_output` runs the same checks up front so that an unwritable
output is reported before any rendering starts.
"""

from __future__ import annotations

import os
import queue
import shutil
import tempfile
import threading
from pathlib import Path
from typing import Iterable, Literal

import numpy as np

from tiler.atomic import usual_permissions
from tiler.paths import check_folder

__all__ = ["VideoWriter", "check_output", "output_kind", "write_video", "FRAME_PATTERN"]

Kind = Literal["mp4", "gif", "png"]

#: File names of a PNG sequence.
FRAME_PATTERN = "frame-{:05d}.png"

#: x264 settings: "veryfast" keeps encoding ahead of the renderer on two cores at 1280x720.
X264_PRESET = "veryfast"
X264_CRF = 20


def output_kind(path: str | os.PathLike) -> Kind:
    """``"mp4"``, ``"gif"`` or ``"png"`` (a directory of numbered PNGs) from the output path."""
    text = os.fspath(path)
    if text.endswith(("/", os.sep)):
        return "png"
    suffix = Path(text).suffix.lower()
    if suffix == ".mp4":
        return "mp4"
    if suffix == ".gif":
        return "gif"
    if Path(text).is_dir():
        return "png"
    raise ValueError(
        f"cannot tell the video format of {text!r}: use a name ending in .mp4 or .gif, "
        f"or a directory ending in / for numbered PNGs"
    )


def check_output(path: str | os.PathLike, size: tuple[int, int] | None = None) -> tuple[Path, Kind]:
    """Check that ``path`` can be written, before rendering anything.

    Returns the target path and its kind. Raises ValueError for an unknown format or an odd MP4
    size, and OSError (naming the path) when the folder is missing or not writable.
    """
    kind = output_kind(path)
    target = Path(os.fspath(path).rstrip("/" + os.sep) or ".")
    if kind == "mp4" and size is not None and (size[0] % 2 or size[1] % 2):
        raise ValueError(
            f"an MP4 (H.264, yuv420p) needs an even width and height, got {size[0]}x{size[1]}"
        )
    parent = target.parent if str(target.parent) else Path(".")
    if kind != "png" and target.is_dir():
        raise IsADirectoryError(f"cannot write {str(path)!r}: it is a folder")
    if kind == "png" and target.exists() and not target.is_dir():
        raise NotADirectoryError(f"cannot write frames into {str(path)!r}: it is a file")
    if kind == "png" and target.is_dir():
        # The finished sequence replaces the folder, so it may only hold an earlier sequence.
        other = [p.name for p in target.iterdir() if not _is_frame_name(p.name)]
        if other:
            raise FileExistsError(
                f"cannot write frames into {str(path)!r}: the folder holds other files "
                f"({', '.join(sorted(other)[:3])}{', ...' if len(other) > 3 else ''}); use an empty or new folder"
            )
    check_folder(path, parent)
    return target, kind


def _is_frame_name(name: str) -> bool:
    return name.startswith("frame-") and name.endswith(".png") and name[6:-4].isdigit()


class VideoWriter:
    """Stream frames into a video file, atomically.

    Parameters
    ----------
    path : str or PathLike
        ``FILE.mp4``, ``FILE.gif`` or ``DIR/``.
    size : (int, int)
        Frame width and height in pixels; every frame must be ``(height, width, 3 or 4)`` uint8.
    fps : float
        Frames per second.
    queue_size : int
        Frames buffered between the caller and the encoder thread.

    Examples
    --------
    >>> with VideoWriter("out.mp4", (640, 360), fps=30) as video:  # doctest: +SKIP
    ...     for frame in frames:
    ...         video.write(frame)

    The file ``out.mp4`` exists only after the ``with`` block ends without an exception.
    """

    def __init__(self, path: str | os.PathLike, size: tuple[int, int], fps: float, *, queue_size: int = 4) -> None:
        self.target, self.kind = check_output(path, size)
        self.size = (int(size[0]), int(size[1]))
        self.fps = float(fps)
        self.frames_written = 0
        self._queue: queue.Queue = queue.Queue(maxsize=queue_size)
        self._error: BaseException | None = None
        self._closed = False
        self._channels: int | None = None
        parent = self.target.parent
        if self.kind == "png":
            self._tmp = Path(tempfile.mkdtemp(prefix=f".{self.target.name}.", suffix=".part", dir=parent))
        else:
            fd, tmp = tempfile.mkstemp(prefix=f".{self.target.name}.", suffix=".part", dir=parent)
            os.close(fd)
            self._tmp = Path(tmp)
        self._gen = None
        self._thread = threading.Thread(target=self._run, name="tiler-video-encoder", daemon=True)
        self._thread.start()

    # -- public -------------------------------------------------------------------------------

    def write(self, frame: np.ndarray) -> None:
        """Queue one frame (blocks while the encoder is ``queue_size`` frames behind)."""
        if self._closed:
            raise RuntimeError("video writer is closed")
        self._raise_encoder_error()
        frame = np.asarray(frame)
        w, h = self.size
        if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[:2] != (h, w) or frame.shape[2] not in (3, 4):
            raise ValueError(
                f"video frame must be a ({h}, {w}, 3 or 4) uint8 array, got {frame.shape} {frame.dtype}"
            )
        if self._channels is None:
            self._channels = frame.shape[2]
        elif frame.shape[2] != self._channels:
            raise ValueError("every video frame must have the same number of channels")
        frame = np.ascontiguousarray(frame)
        while True:
            try:
                self._queue.put(frame, timeout=0.2)
                break
            except queue.Full:
                self._raise_encoder_error()
                if not self._thread.is_alive():
                    raise RuntimeError("video encoder stopped unexpectedly")
        self.frames_written += 1

    def close(self) -> Path:
        """Finish encoding and rename the file onto the target; returns the target path."""
        if self._closed:
            return self.target
        self._closed = True
        self._queue.put(None)
        self._thread.join()
        if self._error is not None:
            self._discard()
            raise self._as_user_error(self._error)
        if self.frames_written == 0:
            self._discard()
            raise ValueError("no frames were written")
        self._commit()
        return self.target

    def abort(self) -> None:
        """Stop the encoder and remove the temporary output; the target is left untouched."""
        if not self._closed:
            self._closed = True
            self._abort_requested = True
            # Unblock the thread whether it waits for a frame or the queue is full.
            while True:
                try:
                    self._queue.get_nowait()
                except queue.Empty:
                    break
            self._queue.put(None)
            self._thread.join(timeout=10)
        self._discard()

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

    # -- encoder thread -----------------------------------------------------------------------

    _abort_requested = False

    def _run(self) -> None:
        try:
            while True:
                frame = self._queue.get()
                if frame is None or self._abort_requested:
                    break
                self._encode(frame)
            if self._abort_requested:
                self._kill()
            else:
                self._finish()
        except BaseException as exc:  # reported to the caller on its next write()/close()
            self._error = exc
            self._kill()

    def _encode(self, frame: np.ndarray) -> None:
        if self.kind == "png":
            import imageio.v3 as iio

            iio.imwrite(self._tmp / FRAME_PATTERN.format(self._png_index), frame, extension=".png")
            self._png_index += 1
            return
        if self._gen is None:
            self._gen = self._open_ffmpeg(frame.shape[2])
        self._gen.send(frame)

    _png_index = 0

    def _open_ffmpeg(self, channels: int):
        import imageio_ffmpeg

        pix_in = "rgba" if channels == 4 else "rgb24"
        if self.kind == "mp4":
            gen = imageio_ffmpeg.write_frames(
                str(self._tmp),
                self.size,
                pix_fmt_in=pix_in,
                pix_fmt_out="yuv420p",
                fps=self.fps,
                codec="libx264",
                quality=None,
                macro_block_size=1,  # even sizes are checked up front; never rescale
                output_params=["-preset", X264_PRESET, "-crf", str(X264_CRF), "-movflags", "+faststart", "-f", "mp4"],
            )
        else:
            gen = imageio_ffmpeg.write_frames(
                str(self._tmp),
                self.size,
                pix_fmt_in=pix_in,
                pix_fmt_out="pal8",
                fps=self.fps,
                codec="gif",
                quality=None,
                macro_block_size=1,
                ffmpeg_log_level="error",  # palettegen reports every duplicate colour as a warning
                output_params=[
                    "-filter_complex",
                    "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=bayer:bayer_scale=4",
                    "-loop",
                    "0",
                    "-f",
                    "gif",
                ],
            )
        gen.send(None)
        return gen

    def _finish(self) -> None:
        if self._gen is not None:
            self._gen.close()  # waits for ffmpeg to write the trailer
            self._gen = None

    def _kill(self) -> None:
        gen, self._gen = self._gen, None
        if gen is not None:
            try:
                gen.throw(_Abort())  # imageio-ffmpeg kills ffmpeg on a BaseException
            except BaseException:
                pass

    # -- files --------------------------------------------------------------------------------

    def _commit(self) -> None:
        usual_permissions(self._tmp)
        if self.kind != "png":
            os.replace(self._tmp, self.target)
            return
        if self.target.exists():
            # A directory cannot be replaced atomically while it has entries: move the old one
            # aside, rename the new one in, then delete the old.
            old = Path(tempfile.mkdtemp(prefix=f".{self.target.name}.", suffix=".old", dir=self.target.parent))
            os.replace(self.target, old / "d")
            os.replace(self._tmp, self.target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(self._tmp, self.target)

    def _discard(self) -> None:
        if self._tmp.is_dir():
            shutil.rmtree(self._tmp, ignore_errors=True)
        else:
            try:
                self._tmp.unlink()
            except FileNotFoundError:
                pass

    def _raise_encoder_error(self) -> None:
        if self._error is not None:
            self.abort()
            raise self._as_user_error(self._error)

    def _as_user_error(self, exc: BaseException) -> BaseException:
        if isinstance(exc, (OSError, ValueError, RuntimeError)):
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            return RuntimeError(f"encoding {str(self.target)!r} failed: {first}")
        return exc


class _Abort(BaseException):
    """Thrown into imageio-ffmpeg's generator so that it kills ffmpeg instead of waiting."""


def write_video(
    frames: Iterable[np.ndarray], path: str | os.PathLike, size: tuple[int, int], fps: float
) -> Path:
    """Write an iterable of frames to ``path`` (see :class:`VideoWriter`); returns the path."""
    with VideoWriter(path, size, fps) as video:
        for frame in frames:
            video.write(frame)
    return video.target

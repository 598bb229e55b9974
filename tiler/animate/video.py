"""Offscreen video output: frames stream to an encoder, the file appears only when complete.

The output's kind is chosen by its path (see :data:`FORMATS`):

- ``FILE.mp4``: H.264 in yuv420p (plays everywhere; width and height must be even);
- ``FILE.webm``: VP9; ``FILE.webp``: animated WebP; ``FILE.apng``: animated PNG (lossless);
- ``FILE.mov``: ProRes 4444 with alpha, for video editors;
- ``FILE.gif``: one palette (``colors`` entries, from the first frame) for the loop, dithered;
- ``DIR/`` (a trailing slash, or an existing folder): numbered PNGs ``frame-00000.png`` ….

Files are encoded in this process by FFmpeg's libraries through PyAV, on an encoder thread fed
by a small queue, so encoding overlaps drawing and frames are never collected in memory. The
older route, a pipe into the ffmpeg program of imageio-ffmpeg (``backend="pipe"``, MP4 only), is
kept as the measured baseline of ``tiler bench video``.

Everything is written under a temporary name beside the target (for an existing folder: a
staging folder inside it) and moved onto the target only after the last frame, once the encoder
has finished without an error and the file opens again as a video, so a full disk, a crash or
Ctrl-C never leaves a truncated file under the asked name, nor a temporary beside it.
:func:`check_output` runs the same checks up front so that an unwritable output is reported
before any rendering starts.
"""

from __future__ import annotations

import errno as _errno
import os
import queue
import shutil
import subprocess
import tempfile
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Literal

import numpy as np

from tiler.atomic import usual_permissions
from tiler.paths import check_folder

__all__ = [
    "FORMATS",
    "QUALITIES",
    "Format",
    "VideoWriter",
    "check_output",
    "output_kind",
    "write_video",
    "FRAME_PATTERN",
]

Kind = Literal["mp4", "webm", "webp", "apng", "mov", "gif", "png"]

#: File names of a PNG sequence.
FRAME_PATTERN = "frame-{:05d}.png"

#: Quality presets, worst (smallest file) to best.
QUALITIES = ("low", "medium", "high")

#: x264 settings: "veryfast" keeps encoding ahead of the renderer on two cores at 1280x720.
X264_PRESET = "veryfast"
X264_CRF = 20

#: Largest video frame side (frames are drawn whole; H.264 also stops here).
VIDEO_MAX_SIDE = 16384


@dataclass(frozen=True)
class Format:
    """One output format: the container and codec FFmpeg writes, and what it can hold."""

    kind: str
    container: str
    codec: str
    pix_fmt: str
    alpha: bool
    even: bool
    crf: dict[str, int] | None
    description: str


#: Every video format by file extension; ``DIR/`` (PNG frames) is the one without an extension.
FORMATS: dict[str, Format] = {
    ".mp4": Format("mp4", "mp4", "libx264", "yuv420p", False, True, {"low": 28, "medium": X264_CRF, "high": 16}, "H.264, yuv420p: plays everywhere"),
    ".webm": Format("webm", "webm", "libvpx-vp9", "yuv420p", False, True, {"low": 42, "medium": 34, "high": 24}, "VP9: smaller files for the web"),
    ".webp": Format("webp", "webp", "libwebp_anim", "yuva420p", True, False, None, "animated WebP, lossy, with alpha"),
    ".apng": Format("apng", "apng", "apng", "rgba", True, False, None, "animated PNG, lossless, with alpha"),
    ".mov": Format("mov", "mov", "prores_ks", "yuva444p10le", True, False, None, "ProRes 4444 with alpha, for video editors"),
    ".gif": Format("gif", "gif", "gif", "pal8", False, False, None, "GIF, one palette of up to --colors entries"),
}

#: WebP quality (0..100) per preset.
WEBP_QUALITY = {"low": 60, "medium": 80, "high": 95}
#: VP9 speed per preset (libvpx ``cpu-used`` at the realtime deadline: higher is faster).
VP9_SPEED = {"low": 8, "medium": 8, "high": 6}


def _fail(path: str | os.PathLike, message: str) -> OSError:
    return OSError(f"cannot write {os.fspath(path)!r}: {message}")


def output_kind(path: str | os.PathLike) -> Kind:
    """The kind of output (a key of :data:`FORMATS` without the dot, or ``"png"`` for a folder)."""
    text = os.fspath(path)
    if not text.strip():
        raise ValueError("the output path is empty: name a file such as out.mp4 or a folder such as frames/")
    if text.endswith(("/", os.sep)):
        return "png"
    suffix = Path(text).suffix.lower()
    if suffix in FORMATS:
        return FORMATS[suffix].kind  # type: ignore[return-value]
    if Path(text).is_dir():
        return "png"
    others = ", ".join(s for s in FORMATS if s not in (".mp4", ".gif"))
    raise ValueError(
        f"cannot tell the video format of {text!r}: use a name ending in .mp4 or .gif ({others} also work), "
        f"or a folder ending in / for numbered PNGs"
    )


def _format(kind: str) -> Format | None:
    return FORMATS.get("." + kind)


def check_output(
    path: str | os.PathLike,
    size: tuple[int, int] | None = None,
    *,
    quality: str = "medium",
    crf: int | None = None,
    colors: int | None = None,
) -> tuple[Path, Kind]:
    """Check that ``path`` can be written with these settings, before rendering anything.

    Returns the target path and its kind. Raises ValueError for an unknown format, an odd size
    where the codec needs even ones, or settings the format does not take, and OSError (naming
    the path) when the folder is missing or not writable.
    """
    kind = output_kind(path)
    fmt = _format(kind)
    target = Path(os.fspath(path).rstrip("/" + os.sep) or os.sep)
    if quality not in QUALITIES:
        raise ValueError(f"quality must be one of {', '.join(QUALITIES)}, got {quality!r}")
    if crf is not None:
        if fmt is None or fmt.crf is None:
            raise ValueError(f"--crf applies to .mp4 and .webm only, not to {os.fspath(path)!r}")
        top = 51 if kind == "mp4" else 63
        if not 0 <= int(crf) <= top:
            raise ValueError(f"crf for .{kind} must lie in 0..{top}, got {crf}")
    if colors is not None:
        if kind != "gif":
            raise ValueError(f"--colors (the palette size) applies to .gif only, not to {os.fspath(path)!r}")
        if not 2 <= int(colors) <= 256:
            raise ValueError(f"a GIF palette has 2..256 colours, got {colors}")
    if fmt is not None and fmt.even and size is not None and (size[0] % 2 or size[1] % 2):
        codec = "an MP4 (H.264, yuv420p)" if kind == "mp4" else f"a .{kind} ({fmt.codec}, {fmt.pix_fmt})"
        raise ValueError(f"{codec} needs an even width and height, got {size[0]}x{size[1]}")
    if fmt is not None and size is not None and max(size) > VIDEO_MAX_SIDE:
        raise ValueError(
            f"video frames are drawn in one piece, at most {VIDEO_MAX_SIDE} px a side, got {size[0]}x{size[1]} "
            f"(larger stills: tiler still)"
        )
    parent = target.parent if str(target.parent) else Path(".")
    if kind != "png" and target.is_dir():
        raise IsADirectoryError(f"cannot write {os.fspath(path)!r}: it is a folder")
    if kind == "png" and target.exists() and not target.is_dir():
        raise NotADirectoryError(f"cannot write frames into {os.fspath(path)!r}: it is a file")
    if kind == "png" and target.is_dir():
        # Frames are written into the folder itself: it may only hold an earlier sequence.
        other = [p.name for p in target.iterdir() if not _is_frame_name(p.name)]
        if other:
            raise FileExistsError(
                f"cannot write frames into {os.fspath(path)!r}: the folder holds other files "
                f"({', '.join(sorted(other)[:3])}{', ...' if len(other) > 3 else ''}); use an empty or new folder"
            )
        check_folder(path, target)
    else:
        check_folder(path, parent)
    return target, kind


def _is_frame_name(name: str) -> bool:
    return name.startswith("frame-") and name.endswith(".png") and name[6:-4].isdigit()


def _cause(exc: BaseException) -> str:
    """The cause of an encoder failure in a few lowercase words ("no space left on device")."""
    code = getattr(exc, "errno", None)
    if isinstance(code, int) and code in _errno.errorcode:
        text = os.strerror(code)
    else:
        text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text[:1].lower() + text[1:]


class VideoWriter:
    """Stream frames into a video file, atomically.

    Parameters
    ----------
    path : str or PathLike
        ``FILE.mp4``, ``.webm``, ``.webp``, ``.apng``, ``.mov``, ``.gif`` or ``DIR/``.
    size : (int, int)
        Frame width and height in pixels; every frame must be ``(height, width, 3 or 4)`` uint8.
    fps : float
        Frames per second.
    queue_size : int
        Frames buffered between the caller and the encoder thread.
    quality : {"low", "medium", "high"}
        Preset of the lossy codecs (H.264 and VP9 crf, WebP quality); lossless formats ignore it.
    crf : int, optional
        Constant rate factor of H.264 (0..51) or VP9 (0..63), overriding ``quality``.
    colors : int, optional
        GIF palette size, 2..256 (default 256).
    backend : {"av", "pipe"}
        ``"av"``: PyAV in this process; ``"pipe"``: the ffmpeg program of imageio-ffmpeg (MP4 only).

    Examples
    --------
    >>> with VideoWriter("out.mp4", (640, 360), fps=30) as video:  # doctest: +SKIP
    ...     for frame in frames:
    ...         video.write(frame)

    The file ``out.mp4`` exists only after the ``with`` block ends without an exception.
    """

    def __init__(
        self,
        path: str | os.PathLike,
        size: tuple[int, int],
        fps: float,
        *,
        queue_size: int = 4,
        quality: str = "medium",
        crf: int | None = None,
        colors: int | None = None,
        backend: Literal["av", "pipe"] = "av",
    ) -> None:
        self.target, self.kind = check_output(path, size, quality=quality, crf=crf, colors=colors)
        if backend not in ("av", "pipe"):
            raise ValueError(f"backend must be 'av' or 'pipe', got {backend!r}")
        if backend == "pipe" and self.kind != "mp4":
            raise ValueError("the ffmpeg pipe backend writes .mp4 only")
        self.path = os.fspath(path)
        self.size = (int(size[0]), int(size[1]))
        self.fps = float(fps)
        self.quality = quality
        self.crf = crf
        self.colors = 256 if colors is None else int(colors)
        self.backend = backend
        self.frames_written = 0
        self._queue: queue.Queue = queue.Queue(maxsize=queue_size)
        self._error: BaseException | None = None
        self._closed = False
        self._abort_requested = False
        self._channels: int | None = None
        self._encoder = None
        self._png_index = 0
        # The temporary name is short whatever the target's (a 254-byte name is legal, its
        # temporary twin with a prefix and suffix would not be).
        stem = self.target.name[:64]
        if self.kind == "png":
            # An existing folder (".", "frames") is filled in place through a staging folder
            # inside it; a new one is staged beside it and renamed.
            self._in_place = self.target.is_dir()
            where = self.target if self._in_place else self.target.parent
            try:
                self._tmp = Path(tempfile.mkdtemp(prefix=f".{stem}.", suffix=".part", dir=where))
            except OSError as exc:
                raise _fail(path, _cause(exc)) from None
        else:
            self._in_place = False
            try:
                fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=".part", dir=self.target.parent)
            except OSError as exc:
                raise _fail(path, _cause(exc)) from None
            os.close(fd)
            self._tmp = Path(tmp)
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
                    self.abort()
                    raise RuntimeError(f"encoding {self.path!r} stopped unexpectedly")
        self.frames_written += 1

    def close(self) -> Path:
        """Finish encoding and move the file onto the target; returns the target path.

        On any failure (the encoder's, the check of the finished file, the rename, or an
        interrupt while waiting) the temporary output is removed and the error propagates.
        """
        if self._closed:
            return self.target
        try:
            self._closed = True  # inside the try: an interrupt landing here still discards
            while self._thread.is_alive():  # an encoder that died leaves a full queue behind
                try:
                    self._queue.put(None, timeout=0.2)
                    break
                except queue.Full:
                    pass
            self._thread.join()
            if self._error is not None:
                raise self._as_user_error(self._error)
            if self.frames_written == 0:
                raise ValueError("no frames were written")
            self._verify()
            self._commit()
        except BaseException:
            self._stop_thread()
            self._discard()
            raise
        return self.target

    def abort(self) -> None:
        """Stop the encoder and remove the temporary output; the target is left untouched."""
        self._closed = True
        self._stop_thread()
        self._discard()

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()  # discards on its own failure
        else:
            self.abort()

    # -- encoder thread -----------------------------------------------------------------------

    def _stop_thread(self) -> None:
        if not self._thread.is_alive():
            return
        self._abort_requested = True
        # Unblock the thread whether it waits for a frame or the queue is full.
        while True:
            try:
                self._queue.get_nowait()
            except queue.Empty:
                break
        try:
            self._queue.put_nowait(None)
        except queue.Full:
            pass
        # The encoder may be writing a trailer; wait for it so the temporary can be removed.
        self._thread.join(timeout=30)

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
        if self._encoder is None:
            self._encoder = (_PipeEncoder if self.backend == "pipe" else _AvEncoder)(self)
        self._encoder.send(frame)

    def _finish(self) -> None:
        if self._encoder is not None:
            encoder, self._encoder = self._encoder, None
            encoder.finish()

    def _kill(self) -> None:
        encoder, self._encoder = self._encoder, None
        if encoder is not None:
            try:
                encoder.kill()
            except BaseException:
                pass

    # -- files --------------------------------------------------------------------------------

    def _verify(self) -> None:
        """The finished temporary file must read back with every frame: its packets are counted
        (demuxed, not decoded), which catches a lost trailer or index and a file cut short."""
        if self.kind in ("png", "webp"):  # FFmpeg cannot read animated WebP; libwebp checked its writes
            return
        import av

        try:
            with av.open(str(self._tmp), "r", format=_format(self.kind).container) as probe:
                stream = probe.streams.video[0]
                packets = sum(1 for packet in probe.demux(stream) if packet.size)
        except (OSError, IndexError, ValueError, av.FFmpegError) as exc:
            raise _fail(self.path, f"the encoded file does not read back ({_cause(exc)})") from None
        if packets != self.frames_written:
            raise _fail(self.path, f"the encoded file holds {packets} of {self.frames_written} frames")

    def _commit(self) -> None:
        if not self._in_place:
            usual_permissions(self._tmp)
            if self.kind == "png":
                for name in os.listdir(self._tmp):
                    usual_permissions(self._tmp / name)
            try:
                os.replace(self._tmp, self.target)
            except OSError as exc:
                raise _fail(self.path, _cause(exc)) from None
            return
        # Into an existing folder: move each new frame over its old namesake, then remove the
        # earlier sequence's frames past the new end; any failure is an error, never success.
        names = sorted(os.listdir(self._tmp))
        try:
            for name in names:
                usual_permissions(self._tmp / name)
                os.replace(self._tmp / name, self.target / name)
            keep = set(names)
            for old in sorted(os.listdir(self.target)):
                if _is_frame_name(old) and old not in keep:
                    os.unlink(self.target / old)
            os.rmdir(self._tmp)
        except OSError as exc:
            where = f" ({exc.filename})" if exc.filename else ""
            raise _fail(self.path, f"{_cause(exc)}{where}") from None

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
        if isinstance(exc, OSError):
            return _fail(self.path, _cause(exc))
        if isinstance(exc, (ValueError, RuntimeError)):
            return RuntimeError(f"encoding {self.path!r} failed: {_cause(exc)}")
        return exc


class _AvEncoder:
    """One output container written by PyAV (FFmpeg's libraries in this process)."""

    def __init__(self, writer: VideoWriter) -> None:
        import av
        from fractions import Fraction

        self.writer = writer
        fmt = _format(writer.kind)
        self.fmt = fmt
        options: dict[str, str] = {}
        container_options: dict[str, str] = {}
        level = writer.quality
        if fmt.codec == "libx264":
            options = {"preset": X264_PRESET, "crf": str(writer.crf if writer.crf is not None else fmt.crf[level])}
            container_options = {"movflags": "+faststart"}
        elif fmt.codec == "libvpx-vp9":
            options = {
                "crf": str(writer.crf if writer.crf is not None else fmt.crf[level]),
                "b": "0",
                "deadline": "realtime",
                "cpu-used": str(VP9_SPEED[level]),
                "row-mt": "1",
            }
        elif fmt.codec == "libwebp_anim":
            options = {"quality": str(WEBP_QUALITY[level])}
            container_options = {"loop": "0"}
        elif fmt.codec == "apng":
            container_options = {"plays": "0"}
        elif fmt.codec == "prores_ks":
            options = {"profile": "4444", "vendor": "apl0"}
        self.container = av.open(str(writer._tmp), "w", format=fmt.container, options=container_options)
        rate = Fraction(writer.fps).limit_denominator(1001)
        self.stream = self.container.add_stream(fmt.codec, rate=rate, options=options)
        self.stream.width, self.stream.height = writer.size
        self.stream.pix_fmt = fmt.pix_fmt
        if fmt.codec == "libx264":
            # As the ffmpeg program does: frame threads (PyAV's default, slice threads, makes
            # x264 use sliced threading, which encodes more slowly).
            self.stream.codec_context.thread_type = "FRAME"
        self.palette: np.ndarray | None = None
        self._av = av

    def send(self, frame: np.ndarray) -> None:
        av = self._av
        if self.fmt.kind == "gif":
            video_frame = self._paletted(frame)
        else:
            # Wrapped, not copied (from_ndarray copies row by row holding the GIL, which would
            # stall the drawing thread); the conversion to the codec's pixel format and the
            # encoding then run without the GIL.
            video_frame = av.VideoFrame.from_numpy_buffer(frame, format="rgba" if frame.shape[2] == 4 else "rgb24")
        for packet in self.stream.encode(video_frame):
            self.container.mux(packet)

    def _paletted(self, frame: np.ndarray):
        """A pal8 frame: the first frame's palette (median cut), every frame dithered onto it.

        One palette for the loop keeps colours from flickering; taking it from the first frame
        keeps memory flat however long the video (ffmpeg's palettegen holds every frame).
        """
        from PIL import Image

        rgb = Image.fromarray(np.ascontiguousarray(frame[:, :, :3]))
        if self.palette is None:
            self.palette = _loop_palette(rgb, self.writer.colors)
        indices = np.asarray(rgb.quantize(palette=self.palette, dither=Image.Dither.FLOYDSTEINBERG))
        rgb_palette = np.zeros((256, 3), np.uint8)
        entries = np.asarray(self.palette.getpalette()[: 3 * 256], np.uint8).reshape(-1, 3)
        rgb_palette[: len(entries)] = entries
        # PyAV takes the pal8 palette as rows of A, R, G, B.
        argb = np.empty((256, 4), np.uint8)
        argb[:, 0], argb[:, 1:] = 255, rgb_palette
        return self._av.VideoFrame.from_ndarray([np.ascontiguousarray(indices), argb], format="pal8")

    def finish(self) -> None:
        try:
            for packet in self.stream.encode():
                self.container.mux(packet)
        finally:
            self.container.close()

    def kill(self) -> None:
        self.container.close()


def _loop_palette(first, colors: int):
    """A GIF palette of ``colors`` entries: a median cut of the first frame, and where there is
    room (a quarter, at most 64 entries) a uniform colour cube, so that colours which appear only
    later are dithered from nearby entries rather than snapped to the first frame's."""
    from PIL import Image

    levels = 1
    while (levels + 1) ** 3 <= min(64, colors // 4):
        levels += 1
    cube = [] if levels < 2 else [
        (r, g, b) for r in np.linspace(0, 255, levels) for g in np.linspace(0, 255, levels) for b in np.linspace(0, 255, levels)
    ]
    main = first.quantize(colors=colors - len(cube), method=Image.Quantize.MEDIANCUT)
    used = len(set(np.asarray(main).ravel().tolist()))
    entries = list(main.getpalette()[: 3 * used]) + [int(round(v)) for rgb in cube for v in rgb]
    palette = Image.new("P", (1, 1))
    palette.putpalette(entries)  # exactly these entries: padding would add black to the choice
    return palette


class _PipeEncoder:
    """H.264 through a pipe into the ffmpeg program that ships with imageio-ffmpeg.

    Its exit status and the end of its stderr are checked, so that a full disk is reported as
    such rather than as the broken pipe it causes.
    """

    def __init__(self, writer: VideoWriter) -> None:
        import imageio_ffmpeg

        self.writer = writer
        w, h = writer.size
        self.channels: int | None = None
        self.cmd_head = [imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-v", "error", "-f", "rawvideo", "-s", f"{w}x{h}", "-r", f"{writer.fps:g}"]
        crf = writer.crf if writer.crf is not None else FORMATS[".mp4"].crf[writer.quality]
        self.cmd_tail = ["-i", "-", "-an", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", X264_PRESET, "-crf", str(crf), "-movflags", "+faststart", "-f", "mp4", str(writer._tmp)]
        self.proc: subprocess.Popen | None = None
        self.log = tempfile.TemporaryFile()

    def _start(self, channels: int) -> None:
        pix = "rgba" if channels == 4 else "rgb24"
        self.proc = subprocess.Popen(
            self.cmd_head + ["-pix_fmt", pix] + self.cmd_tail, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self.log
        )

    def send(self, frame: np.ndarray) -> None:
        if self.proc is None:
            self._start(frame.shape[2])
        try:
            self.proc.stdin.write(frame.data)
        except BrokenPipeError:
            self.proc.wait()
            raise self._error() from None

    def _error(self) -> OSError:
        self.log.seek(0)
        text = self.log.read().decode("utf-8", "replace")
        if "No space left on device" in text:
            return OSError(_errno.ENOSPC, os.strerror(_errno.ENOSPC))
        lines = [line.strip() for line in text.splitlines() if line.strip()]
        return OSError(f"ffmpeg exited with status {self.proc.returncode}" + (f": {lines[-1]}" if lines else ""))

    def finish(self) -> None:
        try:
            self.proc.stdin.close()
        except BrokenPipeError:
            pass
        self.proc.wait()
        if self.proc.returncode != 0:
            raise self._error()
        self.log.close()

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self.log.close()


def write_video(
    frames: Iterable[np.ndarray],
    path: str | os.PathLike,
    size: tuple[int, int],
    fps: float,
    **options,
) -> Path:
    """Write an iterable of frames to ``path`` (see :class:`VideoWriter` for ``options``); returns the path."""
    with VideoWriter(path, size, fps, **options) as video:
        for frame in frames:
            video.write(frame)
    return video.target

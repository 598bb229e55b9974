"""Bounds on the work one command may ask for, checked before any of it is done.

Each limit is a named constant, and each refusal is one line naming the user's option, the limit
and this module's constant, so a request the machine cannot do (a million-vertex curve, a hundred
thousand blend frames, a frame ffmpeg cannot encode) fails in milliseconds instead of after
minutes of work or an out-of-memory kill.
"""

from __future__ import annotations

import os

__all__ = ["MAX_N", "MAX_BLEND_VERTICES", "check_n", "check_blend_work", "check_video_size"]

#: Vertices per curve at most: blending, correspondence and the fill's triangulation of one ring
#: grow faster than linearly (n = 65536 stills take ~25 s here; 10⁶ took minutes per frame).
MAX_N = 65_536
#: Frames × curves × vertices of one ``tiler blend`` at most: every frame is kept and written as
#: text (~100 bytes per vertex in JSON), so this bounds its memory to about half a gigabyte.
MAX_BLEND_VERTICES = 5_000_000
#: Steps × vertices of a ripple's loop at most (every motif of the loop is kept on the GPU at
#: every level of detail, ~110 bytes per vertex: about 450 MB).
MAX_LOOP_VERTICES = 4_000_000
#: ffmpeg refuses frames with (width + 128) · (height + 128) ≥ 2³¹ / 8 (``av_image_check_size``),
#: and libx264 frames wider or taller than 16384.
_FFMPEG_AREA = (1 << 31) // 8
MAX_H264_SIDE = 16_384


def check_n(n: int, *, what: str = "--n") -> int:
    """Refuse a vertex count above :data:`MAX_N`; returns ``n``."""
    if n > MAX_N:
        raise ValueError(
            f"{what} {n:,} is more than the {MAX_N:,} vertices a curve may have (tiler.limits.MAX_N)"
        )
    return n


def check_blend_work(frames: int, curves: int, n: int) -> None:
    """Refuse a blend whose frames × curves × n exceeds :data:`MAX_BLEND_VERTICES`."""
    total = frames * curves * n
    if total > MAX_BLEND_VERTICES:
        most = max(1, MAX_BLEND_VERTICES // max(1, curves * n))
        raise ValueError(
            f"--frames {frames:,} x {curves} curve(s) x --n {n:,} = {total:,} vertices, more than the "
            f"{MAX_BLEND_VERTICES:,} one blend may write (tiler.limits.MAX_BLEND_VERTICES); "
            f"at this --n use at most --frames {most:,}"
        )


def check_video_size(path: str | os.PathLike, size: tuple[int, int], *, what: str = "--size") -> None:
    """Refuse an MP4 frame size that ffmpeg or H.264 cannot encode, before any frame is rendered."""
    if not os.fspath(path).lower().endswith(".mp4"):
        return
    w, h = size
    if w > MAX_H264_SIDE or h > MAX_H264_SIDE or (w + 128) * (h + 128) >= _FFMPEG_AREA:
        raise ValueError(
            f"{what} {w}x{h} is too large for an MP4: ffmpeg's H.264 encoder takes sides up to "
            f"{MAX_H264_SIDE} and (width + 128) x (height + 128) below {_FFMPEG_AREA:,} pixels "
            "(e.g. 16384x8192); render numbered PNGs (--out DIR/) or a smaller size"
        )


def check_loop_work(steps: int, vertices: int) -> None:
    """Refuse a ripple loop whose steps × vertices per motif exceeds :data:`MAX_LOOP_VERTICES`."""
    total = steps * vertices
    if total > MAX_LOOP_VERTICES:
        most = max(1, MAX_LOOP_VERTICES // max(1, vertices))
        raise ValueError(
            f"a ripple loop of {steps:,} steps x {vertices:,} vertices = {total:,} vertices is more than the "
            f"{MAX_LOOP_VERTICES:,} kept on the GPU (tiler.limits.MAX_LOOP_VERTICES); use --ripple-steps {most:,} "
            "or fewer, or a smaller --n"
        )

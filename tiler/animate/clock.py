"""The animation's clock: blend parameter t over a loop.

A :class:`Timeline` maps time in seconds to the blend parameter t of §5 (lengths
``d^t = (1 − t) d^0 + t d^1``). The default loop is ping-pong, ``0 → 1 → 0``, so that a video
played on repeat has no jump; easing shapes each half and ``hold`` keeps t still for a moment at
both ends. The camera moves over the same loop (:mod:`tiler.animate.camera`) and the motif
follows t (:mod:`tiler.animate.track`).

Everything here is deterministic: the same timeline gives the same t for every frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np


__all__ = ["EASINGS", "MODES", "Timeline"]


def _linear(x: np.ndarray) -> np.ndarray:
    return x


def _smoothstep(x: np.ndarray) -> np.ndarray:
    return x * x * (3.0 - 2.0 * x)


#: Easing functions of [0, 1] onto [0, 1], fixing both ends.
EASINGS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "linear": _linear,
    "smoothstep": _smoothstep,
}

#: pingpong: 0 → 1 → 0 over one loop (seamless on repeat); once: 0 → 1, ending exactly at 1;
#: cycle: 0 → 1 and wrapping to 0 (seamless where t = 1 shows what t = 0 does: a sequence's
#: closing segment, :mod:`tiler.animate.sequence`).
MODES = ("pingpong", "once", "cycle")


#: Frames in one loop at most (9.3 hours at 30 fps): their times are arrays of this length, and a
#: render or a recording of more is not something one command should start.
MAX_FRAMES = 1_000_000


@dataclass(frozen=True)
class Timeline:
    """Blend parameter t as a function of time.

    Parameters
    ----------
    duration : float
        Length of one loop in seconds.
    fps : float
        Frames per second of a rendered video (and of the window's fixed step).
    mode : {"pingpong", "once", "cycle"}
        ``pingpong``: hold at ``start``, ease to ``end``, hold, ease back; the frame after the last
        is the first again. ``once``: hold, ease from ``start`` to ``end``, hold; the last frame is
        exactly at ``end``. ``cycle``: hold at ``start``, ease to ``end``; the frame after the last
        is the first again (for sequences that close, A → B → C → A).
    easing : {"linear", "smoothstep"}
        Shape of each transition (smoothstep starts and stops with zero speed).
    hold : float, optional
        Seconds t stays at each end of the loop (default: 0.5 s, at most an eighth of the
        duration).
    start, end : float
        The values of t at the two ends (0 and 1: source and target curves).
    """

    duration: float = 4.0
    fps: float = 30.0
    mode: str = "pingpong"
    easing: str = "smoothstep"
    hold: float | None = None
    start: float = 0.0
    end: float = 1.0

    def __post_init__(self) -> None:
        for name in ("duration", "fps", "hold", "start", "end"):
            value = getattr(self, name)
            if name == "hold" and value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"timeline.{name} must be a finite number, got {value!r}")
        if self.duration <= 0:
            raise ValueError(f"timeline.duration must be positive, got {self.duration!r}")
        if not 0 < self.fps <= 1000:
            raise ValueError(f"timeline.fps must be in (0, 1000], got {self.fps!r}")
        if self.mode not in MODES:
            raise ValueError(f"timeline.mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if self.easing not in EASINGS:
            raise ValueError(f"timeline.easing must be one of {', '.join(EASINGS)}, got {self.easing!r}")
        frames = self.duration * self.fps
        if round(frames) > MAX_FRAMES:
            raise ValueError(
                f"timeline.duration {self.duration:g} s x timeline.fps {self.fps:g} = {frames:.3g} frames, more "
                f"than the {MAX_FRAMES:,} of one loop (tiler.animate.clock.MAX_FRAMES); shorten the duration "
                "(--duration) or lower the fps (--fps)"
            )
        for name in ("start", "end"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(
                    f"timeline.{name} must lie in [0, 1] (0 = source, 1 = target), got {getattr(self, name)!r}"
                )
        if self.hold is not None and (self.hold < 0 or 2 * self.hold >= self.duration):
            raise ValueError(
                f"timeline.hold must be >= 0 and less than half the duration "
                f"({self.duration:g} s), got {self.hold!r}"
            )

    @property
    def hold_seconds(self) -> float:
        """The hold actually used: ``hold``, or by default 0.5 s but at most duration / 8."""
        return min(0.5, self.duration / 8) if self.hold is None else float(self.hold)

    @property
    def n_frames(self) -> int:
        """Frames in one loop: ``round(duration · fps)``, at least 1."""
        return max(1, int(round(self.duration * self.fps)))

    def frame_seconds(self, k: int | np.ndarray) -> np.ndarray:
        """Time in seconds of frame ``k``.

        Ping-pong frames are ``k / fps`` apart (frame ``n_frames`` would be frame 0 again).
        ``once`` spreads the frames over ``[0, duration]`` so that the last one lands on ``end``.
        """
        k = np.asarray(k, dtype=np.float64)
        if self.mode == "once":
            n = self.n_frames
            return k * (self.duration / (n - 1)) if n > 1 else np.zeros_like(k)
        return k / self.fps

    def phase(self, seconds: float | np.ndarray) -> np.ndarray:
        """Fraction of the loop in [0, 1) (ping-pong, wrapping) or [0, 1] (once, clamped)."""
        s = np.asarray(seconds, dtype=np.float64)
        if self.mode == "once":
            return np.clip(s / self.duration, 0.0, 1.0)
        return np.mod(s, self.duration) / self.duration

    def progress(self, seconds: float | np.ndarray) -> np.ndarray:
        """The un-eased position between ``start`` (0) and ``end`` (1) at the given time."""
        s = np.asarray(seconds, dtype=np.float64)
        h = self.hold_seconds
        if self.mode == "once":
            u = np.clip(s, 0.0, self.duration)
            ramp = self.duration - 2 * h
            return np.clip((u - h) / ramp, 0.0, 1.0)
        u = np.mod(s, self.duration)
        if self.mode == "cycle":
            return np.clip((u - h) / (self.duration - h), 0.0, 1.0)
        ramp = 0.5 * (self.duration - 2 * h)
        rise = np.clip((u - h) / ramp, 0.0, 1.0)
        fall = np.clip((u - (2 * h + ramp)) / ramp, 0.0, 1.0)
        return np.where(u < h + ramp + h, rise, 1.0 - fall)

    def t_at(self, seconds: float | np.ndarray) -> np.ndarray:
        """Blend parameter t at the given time (vectorized)."""
        x = EASINGS[self.easing](self.progress(seconds))
        return self.start + (self.end - self.start) * x

    def frame_t(self) -> np.ndarray:
        """t of every frame of one loop, shape ``(n_frames,)``."""
        return self.t_at(self.frame_seconds(np.arange(self.n_frames)))

"""The animation's clock: blend parameter t over a loop, the view path, and the motif per frame.

A :class:`Timeline` maps time in seconds to the blend parameter t of §5 (lengths
``d^t = (1 − t) d^0 + t d^1``). The default loop is ping-pong, ``0 → 1 → 0``, so that a video
played on repeat has no jump; easing shapes each half and ``hold`` keeps t still for a moment at
both ends. A :class:`ViewPath` moves the camera (an SU(1,1) matrix) along keyframes over the
same loop. A :class:`BlendTrack` solves the in-between motif for each t with core's Blender
(warm-started frame to frame) and, where a frame cannot be closed, holds the last closed motif.

Everything here is deterministic: the same timeline gives the same t for every frame, and the
same sequence of t gives the same motifs.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from core import disc

__all__ = [
    "EASINGS",
    "MODES",
    "Timeline",
    "Keyframe",
    "ViewPath",
    "BlendTrack",
    "BlendFailure",
    "view_matrix",
    "view_parameters",
]


def _linear(x: np.ndarray) -> np.ndarray:
    return x


def _smoothstep(x: np.ndarray) -> np.ndarray:
    return x * x * (3.0 - 2.0 * x)


#: Easing functions of [0, 1] onto [0, 1], fixing both ends.
EASINGS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "linear": _linear,
    "smoothstep": _smoothstep,
}

#: pingpong: 0 → 1 → 0 over one loop (seamless on repeat); once: 0 → 1, ending exactly at 1.
MODES = ("pingpong", "once")


@dataclass(frozen=True)
class Timeline:
    """Blend parameter t as a function of time.

    Parameters
    ----------
    duration : float
        Length of one loop in seconds.
    fps : float
        Frames per second of a rendered video (and of the window's fixed step).
    mode : {"pingpong", "once"}
        ``pingpong``: hold at ``start``, ease to ``end``, hold, ease back; the frame after the last
        is the first again. ``once``: hold, ease from ``start`` to ``end``, hold; the last frame is
        exactly at ``end``.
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


def view_matrix(center: complex, angle: float = 0.0) -> np.ndarray:
    """The camera ``R(angle) ∘ T(center)⁻¹``: moves ``center`` to the origin, then rotates by ``angle``."""
    center = complex(center)
    if not abs(center) < 1.0:
        raise ValueError(f"view center must lie inside the unit disc, got {center!r}")
    return disc.compose(disc.rotation_matrix(angle), disc.inverse(disc.translation(center)))


def view_parameters(view: np.ndarray) -> tuple[complex, float]:
    """Inverse of :func:`view_matrix`: the ``(center, angle)`` of an SU(1,1) camera matrix."""
    view = disc.renormalize(np.asarray(view, dtype=np.complex128))
    center = complex(disc.mobius(disc.inverse(view), 0.0))
    rot = disc.compose(view, disc.translation(center))  # = ±R(angle)
    angle = 2.0 * math.atan2(rot[0, 0].imag, rot[0, 0].real)
    angle = math.remainder(angle, 2 * math.pi)
    return center, angle


@dataclass(frozen=True)
class Keyframe:
    """A camera pose at fraction ``at`` of the loop: the disc point shown at the centre, and a rotation."""

    at: float = 0.0
    center: complex = 0j
    angle: float = 0.0


@dataclass(frozen=True)
class ViewPath:
    """The camera over one loop, through keyframes.

    Between two keyframes the centre moves along the hyperbolic geodesic joining theirs and the
    angle changes linearly; before the first and after the last keyframe the camera holds still.
    To loop seamlessly, end with the first keyframe again at ``at = 1``.
    """

    keyframes: tuple[Keyframe, ...] = field(default_factory=lambda: (Keyframe(),))

    def __post_init__(self) -> None:
        if not self.keyframes:
            raise ValueError("view path needs at least one keyframe")
        last = -math.inf
        for i, key in enumerate(self.keyframes):
            if not 0.0 <= key.at <= 1.0:
                raise ValueError(f"view[{i}].at must be in [0, 1], got {key.at!r}")
            if key.at < last:
                raise ValueError(f"view keyframes must be in increasing order of 'at' (view[{i}].at = {key.at!r})")
            if not abs(key.center) < 1.0:
                raise ValueError(f"view[{i}].center must lie inside the unit disc, got {key.center!r}")
            last = key.at

    @property
    def is_static(self) -> bool:
        first = self.keyframes[0]
        return all(k.center == first.center and k.angle == first.angle for k in self.keyframes)

    def pose(self, phase: float) -> tuple[complex, float]:
        """``(center, angle)`` at a fraction of the loop."""
        keys = self.keyframes
        phase = float(phase)
        if phase <= keys[0].at:
            return keys[0].center, keys[0].angle
        for a, b in zip(keys, keys[1:]):
            if phase <= b.at:
                span = b.at - a.at
                f = 1.0 if span == 0 else (phase - a.at) / span
                center = complex(disc.geodesic(a.center, b.center, f))
                return center, a.angle + f * (b.angle - a.angle)
        return keys[-1].center, keys[-1].angle

    def at(self, phase: float) -> np.ndarray:
        """The SU(1,1) camera matrix at a fraction of the loop."""
        return view_matrix(*self.pose(phase))


class BlendFailure(RuntimeError):
    """A frame's in-between polygon could not be closed and ``strict`` was asked for."""


class BlendTrack:
    """The in-between motif for each t: one core Blender per curve of the motif network.

    Parameters
    ----------
    source_curves, target_curves : sequence of ndarray
        The motif networks at t = 0 and t = 1 (matched curve by curve, as
        :func:`tiler.motifs.motif_pair` returns them).
    method : {"angle", "curvature"}
        Algorithm 1 (lengths + exterior angles) or Algorithm 2 (lengths + geodesic curvature).
    strict : bool
        Raise :class:`BlendFailure` naming t when a frame cannot be closed, instead of holding the
        last closed motif.
    warn : callable, optional
        Called with a message for each frame that could not be closed (default: ``warnings.warn``).

    Notes
    -----
    Each Blender keeps its last solution as the starting point of the next solve, so frames are
    solved in timeline order. Motifs are cached by t (a ping-pong loop visits every t twice), which
    keeps the result independent of whether a t was solved or looked up.
    """

    def __init__(
        self,
        source_curves: Sequence[np.ndarray],
        target_curves: Sequence[np.ndarray],
        method: str = "angle",
        *,
        strict: bool = False,
        warn: Callable[[str], None] | None = None,
        cache_size: int = 4096,
    ) -> None:
        import core

        if len(source_curves) != len(target_curves):
            raise ValueError(
                f"source and target motifs have different numbers of curves "
                f"({len(source_curves)} and {len(target_curves)})"
            )
        if not source_curves:
            raise ValueError("the motif has no curves")
        self.method = method
        self.strict = strict
        self._warn = warn or (lambda msg: warnings.warn(msg, RuntimeWarning, stacklevel=3))
        self._blend_error = core.BlendError
        self._blenders = [core.Blender(s, t, method=method) for s, t in zip(source_curves, target_curves)]
        self._cache: dict[float, list[np.ndarray]] = {}
        self._cache_size = cache_size
        self._last: list[np.ndarray] | None = None
        #: t of every frame that could not be closed (and showed the last closed motif instead).
        self.failures: list[float] = []

    def at(self, t: float) -> list[np.ndarray]:
        """Vertices (complex arrays) of every curve of the motif at ``t``."""
        t = float(t)
        key = round(t, 12)
        cached = self._cache.get(key)
        if cached is not None:
            self._last = cached
            return cached
        try:
            motif = [np.asarray(b.at(t).vertices) for b in self._blenders]
        except self._blend_error as exc:
            if self.strict:
                raise BlendFailure(f"the in-between motif at t = {t:.6g} cannot be closed ({exc})") from exc
            self.failures.append(t)
            if self._last is None:
                raise BlendFailure(
                    f"the in-between motif at t = {t:.6g} cannot be closed and no earlier frame was ({exc})"
                ) from exc
            self._warn(f"t = {t:.4f}: the in-between motif cannot be closed ({exc}); holding the last closed motif")
            return self._last
        if len(self._cache) < self._cache_size:
            self._cache[key] = motif
        self._last = motif
        return motif

    def summary(self, total: int | None = None) -> str | None:
        """One line counting the frames that could not be closed, or None if every frame closed."""
        if not self.failures:
            return None
        distinct = sorted({round(t, 9) for t in self.failures})
        shown = ", ".join(f"{t:.3f}" for t in distinct[:5]) + (", …" if len(distinct) > 5 else "")
        of = f" of {total}" if total is not None else ""
        return (
            f"{len(self.failures)}{of} frames could not be closed (t = {shown}); "
            f"they show the last closed motif (use --strict to stop instead)"
        )

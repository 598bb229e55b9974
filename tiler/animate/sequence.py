"""Sequences of motifs: A → B → C …, each consecutive pair blended by its own warm-started Blender.

A sequence is a list of :class:`MotifKey` keyframes on the axis of the timeline's blend
parameter t ∈ [0, 1] (:class:`tiler.animate.clock.Timeline`): keyframe k sits at ``at_k`` and is
held until ``at_k + hold_k``; between that and ``at_{k+1}`` the motif is the blend of motifs k and
k+1 at the local time ``(t − at_k − hold_k) / (at_{k+1} − at_k − hold_k)``. With the timeline's
loop modes:

- ``pingpong``: t goes 0 → 1 → 0, so A → B → C → B → A (seamless on repeat);
- ``once``: t goes 0 → 1, A → B → C;
- ``cycle``: t goes 0 → 1 and wraps, and a closing segment blends the last motif back into the
  first, A → B → C → A (seamless on repeat).

Keyframes without ``at`` are spaced evenly (over [0, 1] for pingpong and once, over [0, 1) for
cycle). Each segment is a :class:`~tiler.animate.track.BlendTrack` of its own (one warm-started
:class:`core.Blender` per curve pair; networks of different sizes grow and shrink curves, see
:func:`tiler.animate.motifs.corresponded`).

The shape ``"infinity"`` stands for the previous keyframe's motif moved toward the boundary point
in the direction ``direction`` (degrees, seen from the motif's centroid) until its farthest point
is at ``|z| =`` :data:`INFINITY_REACH` — blending to infinity, paper §6 (Fig. 8). A scene with
``target = "infinity"`` is the sequence source → infinity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence as Seq

import numpy as np

from tiler.animate.track import BlendTrack

__all__ = ["MotifKey", "Sequence", "INFINITY", "INFINITY_REACH", "keyframe_times", "motifs_from", "motifs_to_list", "validate_keys"]

#: The shape name that means "the previous motif, moved to infinity".
INFINITY = "infinity"
#: Largest |z| of a motif blended to infinity: the curve at the end of its travel.
INFINITY_REACH = 1.0 - 1e-9

_KEY_FIELDS = ("shape", "at", "method", "hold", "direction")


@dataclass(frozen=True)
class MotifKey:
    """One keyframe of a sequence.

    Parameters
    ----------
    shape : str
        A built-in shape name, an SVG file, or ``"infinity"`` (the previous motif moved to the
        boundary).
    at : float, optional
        Position on the t axis in [0, 1] (default: evenly spaced).
    method : {"angle", "curvature"}, optional
        Blend method of the segment leaving this keyframe (default: the scene's ``method``).
    hold : float
        Length of t during which the motif is held still, from ``at`` on.
    direction : float, optional
        For ``shape = "infinity"``: direction of travel in degrees (default: the scene's).
    """

    shape: str
    at: float | None = None
    method: str | None = None
    hold: float = 0.0
    direction: float | None = None


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def keyframe_times(keys: Seq[MotifKey], loop: str) -> list[float]:
    """The ``at`` of every keyframe, evenly spaced where not given (module docstring)."""
    k = len(keys)
    slots = k if loop == "cycle" else k - 1
    return [float(key.at) if key.at is not None else i / max(slots, 1) for i, key in enumerate(keys)]


def validate_keys(keys: Seq[MotifKey], loop: str, *, where: str = "motif") -> None:
    """ValueError naming the keyframe for any inconsistent sequence."""
    from tiler.defaults import METHODS

    if len(keys) < 2:
        raise ValueError(f"{where}: a sequence needs at least 2 motifs, got {len(keys)}")
    for i, key in enumerate(keys):
        name = f"{where}[{i}]"
        if not isinstance(key.shape, str) or not key.shape:
            raise ValueError(f"{name}.shape must be a shape name or an SVG file path, got {key.shape!r}")
        if key.at is not None and not (_is_number(key.at) and 0.0 <= key.at <= 1.0):
            raise ValueError(f"{name}.at must be a number in [0, 1], got {key.at!r}")
        if key.method is not None and key.method not in METHODS:
            raise ValueError(f"{name}.method must be {' or '.join(repr(m) for m in METHODS)}, got {key.method!r}")
        if not (_is_number(key.hold) and key.hold >= 0.0):
            raise ValueError(f"{name}.hold must be a number >= 0 (a length of t), got {key.hold!r}")
        if key.direction is not None and not _is_number(key.direction):
            raise ValueError(f"{name}.direction must be a number (degrees), got {key.direction!r}")
    if keys[0].shape == INFINITY:
        raise ValueError(f"{where}[0]: the first motif cannot be {INFINITY!r} (it moves the previous motif)")
    for i in range(1, len(keys)):
        if keys[i].shape == INFINITY and keys[i - 1].shape == INFINITY:
            raise ValueError(f"{where}[{i}]: two 'infinity' motifs in a row (the first is already at the boundary)")
    ats = keyframe_times(keys, loop)
    if ats[0] != 0.0:
        raise ValueError(f"{where}[0].at must be 0 (the loop starts at the first motif), got {ats[0]!r}")
    ends = ats[1:] + [1.0]
    for i, (a, key, b) in enumerate(zip(ats, keys, ends)):
        last = i == len(keys) - 1
        if a + key.hold > b or (not last and a >= b):
            raise ValueError(
                f"{where}[{i}]: at = {a:g} plus hold = {key.hold:g} must come before the next motif's at = {b:g}"
            )
    if loop == "cycle" and ats[-1] >= 1.0:
        raise ValueError(f"{where}[{len(keys) - 1}].at must be < 1 in a cycle (t = 1 is the first motif again)")


def motifs_from(data: Any, where: str, resolve: Callable[[str], str] = lambda s: s) -> tuple[MotifKey, ...]:
    """The ``[[motif]]`` tables of a scene file as keyframes (``resolve`` maps SVG paths)."""
    from tiler.animate.tables import keyframe_tables

    keys = []
    for i, name, item in keyframe_tables(data, where, "motif", _KEY_FIELDS, at_least="two"):
        if "shape" not in item:
            raise ValueError(f"{where}: {name} needs a shape (a built-in name, an SVG file or \"infinity\")")
        shape = item["shape"]
        if isinstance(shape, str) and shape != INFINITY:
            shape = resolve(shape)
        keys.append(
            MotifKey(
                shape=shape,
                at=item.get("at"),
                method=item.get("method"),
                hold=item.get("hold", 0.0),
                direction=item.get("direction"),
            )
        )
    return tuple(keys)


def motifs_to_list(keys: Seq[MotifKey]) -> list[dict[str, Any]]:
    """Keyframes as TOML-ready ``[[motif]]`` tables (unset fields left out)."""
    out = []
    for key in keys:
        item: dict[str, Any] = {"shape": key.shape}
        if key.at is not None:
            item["at"] = key.at
        if key.method is not None:
            item["method"] = key.method
        if key.hold:
            item["hold"] = key.hold
        if key.direction is not None:
            item["direction"] = key.direction
        out.append(item)
    return out


def to_infinity_network(
    curves: Seq[np.ndarray], direction_deg: float, reach: float = INFINITY_REACH
) -> tuple[list[np.ndarray], float]:
    """Every curve moved by the same hyperbolic translation toward ``e^{i direction}`` from the network's centroid.

    Returns the moved curves and the move ``(angle, distance, base)`` of
    :func:`core.boundary.translate_along`; the distance is the one that puts the network's
    farthest point at ``|z| = reach``.
    """
    from core.boundary import reach_distance, translate_along
    from core.disc import centroid

    allz = np.concatenate([np.asarray(c) for c in curves])
    base = centroid(allz)
    angle = math.radians(direction_deg)
    d = reach_distance(allz, angle, reach, base)
    return [translate_along(c, angle, d, base) for c in curves], (angle, d, base)


def steady_warp(distance: float) -> Callable[[float], float]:
    """Blend time for a travel of hyperbolic ``distance`` so that the Euclidean motion is steady.

    The blend moves the start vertex a hyperbolic distance ``s · distance`` at blend time s: the
    curve would reach the rim's neighbourhood within the first few per cent of the loop. Mapping
    the animation's x to ``s = 2 atanh(x tanh(distance/2)) / distance`` makes the translation's
    parameter ``tanh(s · distance / 2)`` (a Euclidean radius) grow linearly in x; both ends stay
    fixed (s(0) = 0, s(1) = 1).
    """
    r = math.tanh(0.5 * distance)

    def warp(x: float) -> float:
        if x >= 1.0:
            return 1.0
        return 2.0 * math.atanh(x * r) / distance if distance > 0 else x

    return warp


class Sequence:
    """The motif at each t of a sequence of keyframes (module docstring).

    Has the interface of :class:`~tiler.animate.track.BlendTrack` (``at``, ``failures``,
    ``summary``), so the animation, the video writer and the window use either.

    Parameters
    ----------
    keys : sequence of MotifKey
    loop : {"pingpong", "once", "cycle"}
    n : int
        Vertices per curve.
    p, q, symmetry
        The tiling the motifs are fitted into (:func:`tiler.animate.motifs.fitted`).
    method : {"angle", "curvature"}
        Default blend method of every segment.
    direction : float
        Default direction (degrees) of ``"infinity"`` keyframes.
    pairing : {"order", "nearest"}
        How the curves of consecutive networks are paired.
    align : {"shift", "features"}, optional
        How each pair of curves is corresponded (:func:`core.correspond`); default ``"shift"``:
        each keyframe is then the same polygon (its uniform resample) in the segment arriving, the
        hold and the segment leaving. ``"features"`` samples each curve along its partner's
        corners, so a keyframe shared by two segments is two different polygons inscribed in
        the same curve and the motion jumps there by up to a sampling step.
    strict, warn
        As for :class:`~tiler.animate.track.BlendTrack`.
    """

    def __init__(
        self,
        keys: Seq[MotifKey],
        *,
        loop: str = "pingpong",
        n: int = 256,
        p: int | None = None,
        q: int | None = None,
        symmetry: str | None = None,
        method: str = "angle",
        direction: float = 0.0,
        pairing: str = "order",
        align: str = "shift",
        strict: bool = False,
        warn: Callable[[str], None] | None = None,
    ) -> None:
        from core.correspond import counterclockwise
        from core.resample import resample
        from tiler.animate.motifs import corresponded, fitted

        keys = tuple(keys)
        validate_keys(keys, loop)
        self.keys = keys
        self.loop = loop
        self.times = keyframe_times(keys, loop)
        #: The motif of every keyframe: its curves fitted, counterclockwise, resampled to n.
        self.keyframes: list[list[np.ndarray]] = []
        warps: dict[int, Callable[[float], float]] = {}  # segment -> blend time warp (travels to infinity)
        moves: dict[int, tuple[float, float, complex]] = {}
        drawings = []  # what the segments correspond: the dense fitted curves (resampled once, in correspond)
        for i, key in enumerate(keys):
            if key.shape == INFINITY:
                d = direction if key.direction is None else key.direction
                moved, move = to_infinity_network(self.keyframes[-1], d)
                self.keyframes.append(moved)
                warps[i - 1] = steady_warp(move[1])
                moves[i] = move
                drawings.append(drawings[-1])  # corresponded before the move, moved after (exact keyframe)
                continue
            curves = fitted(key.shape, p=p, q=q, symmetry=symmetry, role=f"motif {i}")
            drawings.append(curves)
            self.keyframes.append(
                [resample(counterclockwise(c), n, label=f"motif {i} ({key.shape!r})") for c in curves]
            )
        ends = list(range(1, len(keys))) + ([0] if loop == "cycle" else [])
        self.segments: list[BlendTrack] = []
        self._warps = [warps.get(i, lambda x: x) for i in range(len(ends))]
        #: (start, end) of each segment's blend on the t axis.
        self.spans: list[tuple[float, float]] = []
        for i, j in zip(range(len(ends)), ends):
            a, b = drawings[i], drawings[j]
            if keys[j].shape == INFINITY:
                # the same curves moved: vertex k travels to vertex k
                src, tgt = list(self.keyframes[i]), list(self.keyframes[j])
            else:
                try:
                    src, tgt = corresponded(a, b, n=n, pairing=pairing, align=align)
                except ValueError as exc:
                    raise ValueError(f"motifs {i} ({keys[i].shape!r}) and {j} ({keys[j].shape!r}): {exc}") from None
                if i in moves:
                    from core.boundary import translate_along

                    src = [translate_along(c, *moves[i]) for c in src]
            seg_method = keys[i].method or method
            self.segments.append(BlendTrack(src, tgt, seg_method, strict=strict, warn=warn))
            end = self.times[j] if j > 0 else 1.0
            self.spans.append((self.times[i] + keys[i].hold, end))

    # -- BlendTrack's interface -----------------------------------------------------------------

    def locate(self, t: float) -> tuple[int, float] | tuple[None, int]:
        """``(segment, local t)`` at ``t``, or ``(None, keyframe)`` where a keyframe is held."""
        t = min(max(float(t), 0.0), 1.0)
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        if k < len(self.spans):
            start, end = self.spans[k]
            if t < start:
                return None, k
            return k, (t - start) / (end - start)
        return None, k  # past the last keyframe (once / pingpong): held

    def at(self, t: float) -> list[np.ndarray]:
        """Vertices of every curve of the motif at ``t``."""
        seg, x = self.locate(t)
        if seg is None:
            # held: the segment's own end, so that curves grown from a point keep their count
            return self.segments[x].at(0.0) if x < len(self.segments) else self.segments[-1].at(1.0)
        return self.segments[seg].at(self._warps[seg](min(max(x, 0.0), 1.0)))

    @property
    def failures(self) -> list[float]:
        return [f for s in self.segments for f in s.failures]

    def summary(self, total: int | None = None) -> str | None:
        """One line counting the frames that could not be closed, or None if every frame closed."""
        for s in self.segments:
            s_sum = s.summary(total)
            if s_sum:
                n = len(self.failures)
                of = f" of {total}" if total is not None else ""
                return f"{n}{of} frames could not be closed; they show the last closed motif (use --strict to stop instead)"
        return None

    @classmethod
    def from_scene(cls, scene: Any, *, strict: bool = False, warn: Callable[[str], None] | None = None) -> "Sequence":
        """The sequence of a scene: its ``[[motif]]`` keyframes, else source → target (→ source in a cycle)."""
        keys = tuple(scene.motifs) or (MotifKey(scene.source), MotifKey(scene.target))
        return cls(
            keys,
            loop=scene.timeline.mode,
            n=scene.n,
            p=scene.p,
            q=scene.q,
            symmetry=scene.symmetry,
            method=scene.method,
            direction=scene.direction,
            pairing=scene.pairing,
            align=scene.align or "shift",
            strict=strict,
            warn=warn,
        )

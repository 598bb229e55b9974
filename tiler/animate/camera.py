"""The camera over the loop: a view (an SU(1,1) matrix) moving along keyframes.

A :class:`ViewPath` goes through its :class:`Keyframe` poses (the disc point shown at the image
centre, and a turn) along geodesics, at the loop phase each keyframe names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from core import disc

__all__ = ["Keyframe", "ViewPath", "view_matrix", "view_parameters"]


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

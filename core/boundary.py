"""Blending to infinity (paper §6): moving a curve along a geodesic toward the boundary circle.

The move is the hyperbolic translation along the geodesic through ``base`` in the direction
``angle``: conjugate of the translation along the real axis, ``T = M R(angle) L(d) R(−angle) M⁻¹``
with ``M`` the translation taking 0 to ``base``. It is an isometry, so the curve keeps its shape
(lengths, angles, curvature) while its Euclidean image shrinks toward the boundary point the
geodesic ends at. Applied in closed form ``w ↦ (w + b)/(1 + conj(b) w)`` with ``b = tanh(d/2) e^{iθ}``
(about 0) so that ``1 − |w|`` keeps its relative accuracy down to ``1 − |w| ≈ 1e−12``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core import disc
from core.resample import BOUNDARY_GAP, as_curve

__all__ = ["translate_along", "to_infinity", "reach_distance"]

Complex = NDArray[np.complex128]


def translate_along(curve: ArrayLike, angle: float, distance: float, base: complex = 0j) -> Complex:
    """Translate a curve by hyperbolic ``distance`` along the geodesic through ``base`` in direction ``angle``.

    Parameters
    ----------
    curve : array_like of complex
        Points inside the disc.
    angle : float
        Euclidean direction (radians) of the geodesic's tangent at ``base``.
    distance : float
        Hyperbolic distance moved (negative moves the other way).
    base : complex
        A point of the geodesic (default 0: the diameter at ``angle``).
    """
    z = np.asarray(curve, dtype=np.complex128)
    base = complex(base)
    b = math.tanh(0.5 * distance) * complex(math.cos(angle), math.sin(angle))
    w = disc.to_origin(z, base)
    w = (w + b) / (1.0 + np.conj(b) * w)
    return disc.mobius(disc.translation(base), w)


def reach_distance(curve: ArrayLike, angle: float, reach: float, base: complex = 0j) -> float:
    """Smallest translation distance (bisection, to float precision) after which ``max |z| = reach``."""
    z = as_curve(curve, label="curve")
    if not (0.0 < reach < 1.0) or 1.0 - reach < BOUNDARY_GAP:
        raise ValueError(f"reach must lie in (0, 1 − 1e−15), got {reach!r}")
    gap_target = 1.0 - reach

    def gap(d: float) -> float:
        return float(np.min(1.0 - np.abs(translate_along(z, angle, d, base))))

    if gap(0.0) <= gap_target:
        return 0.0
    lo, hi = 0.0, 1.0
    while gap(hi) > gap_target:
        lo, hi = hi, 2.0 * hi
        if hi > 80.0:  # tanh(40) rounds to 1: float64 cannot go further
            raise ValueError(f"cannot reach |z| = {float(reach):.17g} in float64 along this geodesic")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if gap(mid) > gap_target:
            lo = mid
        else:
            hi = mid
    return hi


def to_infinity(
    curve: ArrayLike,
    angle: float,
    *,
    distance: float | None = None,
    reach: float | None = None,
    base: complex = 0j,
) -> Complex:
    """Move a curve toward the boundary point ``e^{i angle}`` (seen from ``base``) by a hyperbolic translation.

    Give exactly one of ``distance`` (hyperbolic distance moved) or ``reach`` (the largest ``|z|``
    the moved curve should have, e.g. ``1 − 1e−9``: the curve "at infinity").

    Raises
    ------
    ValueError
        If neither or both are given, or the result would touch the unit circle in float64.
    """
    if (distance is None) == (reach is None):
        raise ValueError("give exactly one of distance= or reach=")
    z = as_curve(curve, label="curve")
    if reach is not None:
        distance = reach_distance(z, angle, reach, base)
    out = translate_along(z, angle, float(distance), base)
    if not np.all(np.isfinite(out)) or float(np.min(1.0 - np.abs(out))) < BOUNDARY_GAP:
        raise ValueError(f"moving the curve by {distance:g} reaches the unit circle in float64")
    return out

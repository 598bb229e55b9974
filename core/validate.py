"""Input checks for the blending API: one clear ``ValueError`` per kind of bad input."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

__all__ = ["METHODS", "SOLVERS", "STARTS", "polygon", "pair", "blend_time", "method", "solver", "start"]

METHODS = ("angle", "curvature")
SOLVERS = ("sqp", "slsqp")
STARTS = ("transport", "paper")


def polygon(z: ArrayLike, name: str = "polygon") -> NDArray[np.complex128]:
    """Check one closed polygon (n complex vertices, closed implicitly) and return it as complex128.

    Raises
    ------
    ValueError
        If it is not 1-D, has fewer than 3 vertices, is not numeric, holds NaN or inf, has a
        vertex on or outside the unit circle, all vertices equal, or a repeated consecutive
        vertex (a zero-length edge; a last vertex equal to the first counts).
    """
    try:
        arr = np.asarray(z)
    except Exception as exc:  # ragged lists and the like
        raise ValueError(f"{name} must be a 1-D array of complex vertices: {exc}") from None
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array of complex vertices, got an array of shape {arr.shape}")
    if arr.dtype != np.complex128 and not np.issubdtype(arr.dtype, np.number):  # (the common case first: fast)
        raise ValueError(f"{name} must hold complex numbers, got dtype {arr.dtype}")
    if arr.size < 3:
        raise ValueError(f"{name} has {arr.size} vertices; a closed polygon needs at least 3")
    arr = np.ascontiguousarray(arr, dtype=np.complex128)
    code, k = _first_problem(arr)
    if code == _NONFINITE:
        raise ValueError(f"{name} contains NaN or inf (vertex {k} = {arr[k]})")
    if code == _OUTSIDE:
        raise ValueError(
            f"{name} vertex {k} = {arr[k]} lies on or outside the unit circle (|z| = {float(abs(arr[k])):.17g}); "
            "vertices must be strictly inside the Poincaré disc"
        )
    if code == _ALL_EQUAL:
        raise ValueError(f"all vertices of {name} are equal ({arr[0]}); a polygon needs distinct vertices")
    if code == _CLOSING_DUPLICATE:
        raise ValueError(
            f"{name}'s last vertex equals its first (a zero-length closing edge): polygons are closed "
            f"implicitly, so drop the closing duplicate ({name}[:-1])"
        )
    if code == _REPEATED:
        raise ValueError(
            f"{name} vertices {k} and {k + 1} coincide ({arr[k]}): a repeated consecutive vertex makes a "
            "zero-length edge; remove the duplicate"
        )
    return arr


_OK, _NONFINITE, _OUTSIDE, _ALL_EQUAL, _CLOSING_DUPLICATE, _REPEATED = range(6)


@njit(cache=True)
def _first_problem(z):
    """``(code, index)`` of the first problem in this order: NaN/inf, |z| >= 1, all equal,
    last == first, a repeated consecutive vertex; ``(_OK, -1)`` if none (one pass)."""
    n = z.size
    nonfinite = -1
    outside = -1
    repeated = -1
    distinct = False
    for k in range(n):
        v = z[k]
        if nonfinite < 0 and not (np.isfinite(v.real) and np.isfinite(v.imag)):
            nonfinite = k
        elif outside < 0 and v.real * v.real + v.imag * v.imag >= 0.999 and abs(v) >= 1.0:  # (hypot only near 1)
            outside = k
        if k > 0:
            if v != z[0]:
                distinct = True
            if repeated < 0 and v == z[k - 1]:
                repeated = k - 1
    if nonfinite >= 0:
        return _NONFINITE, nonfinite
    if outside >= 0:
        return _OUTSIDE, outside
    if not distinct:
        return _ALL_EQUAL, 0
    if z[n - 1] == z[0]:
        return _CLOSING_DUPLICATE, n - 1
    if repeated >= 0:
        return _REPEATED, repeated
    return _OK, -1


def pair(source: ArrayLike, target: ArrayLike) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Check source and target polygons and that they have the same number of vertices."""
    z0 = polygon(source, "source")
    z1 = polygon(target, "target")
    if z0.size != z1.size:
        raise ValueError(
            f"source has {z0.size} vertices and target {z1.size}; blending needs equal counts: "
            "resample both with core.resample / core.correspond"
        )
    return z0, z1


def blend_time(t: object) -> float:
    """Check that ``t`` is a finite real number in [0, 1]."""
    try:
        value = float(t)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"t must be a finite number in [0, 1], got {t!r}") from None
    if isinstance(t, (complex, np.complexfloating)) or isinstance(t, bool):
        raise ValueError(f"t must be a finite number in [0, 1], got {t!r}")
    if not math.isfinite(value) or not 0.0 <= value <= 1.0:
        raise ValueError(f"t must be a finite number in [0, 1], got {t!r}")
    return value


def method(name: object) -> str:
    """Check the blending method name."""
    if not isinstance(name, str) or name not in METHODS:
        raise ValueError(f"unknown method {name!r}: expected 'angle' (Algorithm 1) or 'curvature' (Algorithm 2)")
    return str(name)


def solver(name: object) -> str:
    """Check the solver name."""
    if not isinstance(name, str) or name not in SOLVERS:
        raise ValueError(f"unknown solver {name!r}: expected 'sqp' (fast, default) or 'slsqp' (scipy reference)")
    return str(name)


def start(name: object) -> str:
    """Check the start-direction rule name."""
    if not isinstance(name, str) or name not in STARTS:
        raise ValueError(
            f"unknown start {name!r}: expected 'transport' (parallel transport, default) or 'paper' (eq. 18)"
        )
    return str(name)

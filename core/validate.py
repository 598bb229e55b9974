"""Input checks for the blending API: one clear ``ValueError`` per kind of bad input."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["METHODS", "SOLVERS", "polygon", "pair", "blend_time", "method", "solver"]

METHODS = ("angle", "curvature")
SOLVERS = ("sqp", "slsqp")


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
    if not np.issubdtype(arr.dtype, np.number):
        raise ValueError(f"{name} must hold complex numbers, got dtype {arr.dtype}")
    if arr.size < 3:
        raise ValueError(f"{name} has {arr.size} vertices; a closed polygon needs at least 3")
    arr = arr.astype(np.complex128)
    bad = ~np.isfinite(arr)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise ValueError(f"{name} contains NaN or inf (vertex {k} = {arr[k]})")
    r = np.abs(arr)
    if np.any(r >= 1.0):
        k = int(np.argmax(r >= 1.0))
        raise ValueError(
            f"{name} vertex {k} = {arr[k]} lies on or outside the unit circle (|z| = {r[k]!r}); "
            "vertices must be strictly inside the Poincaré disc"
        )
    if np.all(arr == arr[0]):
        raise ValueError(f"all vertices of {name} are equal ({arr[0]}); a polygon needs distinct vertices")
    if arr[-1] == arr[0]:
        raise ValueError(
            f"{name}'s last vertex equals its first (a zero-length closing edge): polygons are closed "
            f"implicitly, so drop the closing duplicate ({name}[:-1])"
        )
    same = arr[:-1] == arr[1:]
    if np.any(same):
        k = int(np.argmax(same))
        raise ValueError(
            f"{name} vertices {k} and {k + 1} coincide ({arr[k]}): a repeated consecutive vertex makes a "
            "zero-length edge; remove the duplicate"
        )
    return arr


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

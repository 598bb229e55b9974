"""Approximation of curves by hyperbolic polygons (paper §6): resampling by hyperbolic arc length.

A curve is a complex array of its points ``z_0 … z_{m−1}`` in the open unit disc, read as a closed
polygon whose edges are geodesic arcs (the edge ``z_{m−1} → z_0`` closes it). Dense input (SVG
Bézier segments sampled finely, see :mod:`core.svg`) makes the polygon the curve itself to within
the sampling error; :func:`resample` then places ``n`` new vertices *on* that polygon, equally
spaced in hyperbolic arc length.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core import disc

__all__ = ["resample", "as_curve", "arc_lengths"]

Complex = NDArray[np.complex128]

#: Points with ``1 − |z|`` below this count as touching the unit circle.
BOUNDARY_GAP = 1e-15


def as_curve(curve: ArrayLike, *, label: str = "curve", inside: bool = True) -> Complex:
    """Validate a closed curve and return it as a float64 complex array without duplicate points.

    Consecutive repeated points and a closing duplicate of the first point are dropped.

    Parameters
    ----------
    curve : array_like of complex, shape (m,)
        Points of the curve; a real array of shape (m, 2) is read as ``x + i y``.
    label : str
        How error messages name the curve (a file name and path index, a shape name …).
    inside : bool
        Also require every point to lie strictly inside the unit disc.

    Raises
    ------
    ValueError
        If the curve is not finite, has fewer than 3 distinct points, or (``inside``) touches or
        leaves the unit disc.
    """
    z = np.asarray(curve)
    if z.ndim == 2 and z.shape[1] == 2 and not np.iscomplexobj(z):
        z = z[:, 0] + 1j * z[:, 1]
    z = np.asarray(z, dtype=np.complex128).reshape(-1)
    if not np.all(np.isfinite(z)):
        raise ValueError(f"{label}: has non-finite points")
    if z.size:
        keep = np.ones(z.size, dtype=bool)
        keep[1:] = z[1:] != z[:-1]
        z = z[keep]
    while z.size > 1 and z[-1] == z[0]:
        z = z[:-1]
    if np.unique(z).size < 3:
        raise ValueError(f"{label}: degenerate curve, fewer than 3 distinct points ({np.unique(z).size})")
    if inside:
        gap = 1.0 - np.abs(z)
        k = int(np.argmin(gap))
        if gap[k] < BOUNDARY_GAP:
            raise ValueError(
                f"{label}: touches or leaves the unit disc at point {k} (|z| = {abs(z[k]):.17g})"
            )
    return z


def arc_lengths(curve: ArrayLike) -> NDArray[np.float64]:
    """Hyperbolic lengths of the closed polygon's edges ``d_k = d(z_k, z_{k+1})`` (last edge closes it)."""
    z = np.asarray(curve, dtype=np.complex128)
    return disc.dist(z, np.roll(z, -1))


def resample(curve: ArrayLike, n: int, *, label: str = "curve") -> Complex:
    """Resample a closed curve to ``n`` vertices equally spaced in hyperbolic arc length.

    Vertex ``j`` is the point at arc length ``j L / n`` from ``z_0`` along the polygon (``L`` its
    hyperbolic perimeter), found on the geodesic edge that contains it. Every output vertex lies
    on the input polygon, and consecutive output vertices are ``L / n`` apart *along the input*
    (their chords are shorter where a corner is cut).

    Parameters
    ----------
    curve : array_like of complex, shape (m,)
        A closed curve inside the disc (see :func:`as_curve`); a closing duplicate of the first
        point is dropped.
    n : int
        Number of output vertices, ``n >= 3``.
    label : str
        How error messages name the curve.

    Returns
    -------
    ndarray of complex, shape (n,)
        The new vertices, starting at ``z_0`` and in the input's orientation.
    """
    if int(n) != n or n < 3:
        raise ValueError(f"{label}: need n >= 3 vertices, got {n!r}")
    n = int(n)
    z = as_curve(curve, label=label)
    d = arc_lengths(z)
    cum = np.concatenate(([0.0], np.cumsum(d)))
    total = cum[-1]
    s = total * (np.arange(n) / n)
    idx = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, z.size - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(d[idx] > 0, (s - cum[idx]) / d[idx], 0.0)
    frac = np.clip(frac, 0.0, 1.0)
    out = disc.geodesic(z[idx], np.roll(z, -1)[idx], frac)
    out[0] = z[0]
    return out

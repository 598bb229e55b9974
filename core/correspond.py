"""Automatic correspondence between two closed curves: common vertex count, orientation, start vertex.

:func:`core.blend` blends vertex ``k`` of the source into vertex ``k`` of the target, so both
polygons need the same ``n``, the same orientation and a start vertex that matches. This module
resamples both by hyperbolic arc length (:func:`core.resample`), turns both counterclockwise and
picks the target's start vertex by the cyclic shift ``s`` minimizing a distortion ``D(s)``. Every
criterion below is a sum of squares whose cross term is a cyclic cross-correlation, so all n
shifts cost one FFT, O(n log n):

- ``"position"`` (default): ``D(s) = Σ_k |ŵ⁰_k − ŵ¹_{k+s}|²`` where ``ŵ`` is the curve moved by
  the isometry taking its hyperboloid centroid (:func:`core.disc.centroid`) to 0. Matching
  points by where they lie around their centre keeps the in-betweens from spinning: the blend
  interpolates the start vertex and start direction, so a start vertex on the "same side" of both
  curves is what a viewer expects; centring takes out where each curve sits (one may be out near
  infinity) up to a rotation: moving a curve along a geodesic that misses its centroid and back to
  0 along another turns it (holonomy).
- ``"turning"``: the L2 distance between turning functions (Arkin et al. 1991, with hyperbolic
  exterior angles), ``min_c Σ_k (Θ⁰_k − Θ¹_{k+s} − c)²`` with
  ``Θ_k = Σ_{j≤k} δ_j − T σ_k`` (``T = Σ δ``, ``σ_k`` the arc-length fraction): shape only,
  blind to where and how the curves are turned.
- ``"curvature"``: ``Σ_k (κ⁰_k − κ¹_{k+s})²``, the L2 distance of the discrete geodesic
  curvature profiles (eq. 6).

Measured on the built-in shapes (n = 256): ``"position"`` matches symmetric drawings head to head
(bat → butterfly, heart → star: shift 0); the shape-only criteria are dominated by the corners'
curvature spikes and pick shifts far from it (bat → butterfly: ``"curvature"`` 122,
``"turning"`` 154, within 2 % and 10 % of shift 0's value), which makes the blends swing round.
Near-ties (rotational symmetry, a circle) go to the shift whose start vertex lies nearest the
source's in hyperbolic distance.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.resample import as_curve, resample

__all__ = [
    "correspond",
    "best_shift",
    "distortion",
    "CRITERIA",
    "turning_function",
    "curvature_profile",
    "centred",
    "signed_area",
    "counterclockwise",
]

Complex = NDArray[np.complex128]
Real = NDArray[np.float64]

CRITERIA = ("position", "turning", "curvature")

#: Shifts whose distortion is within this fraction of the profiles' energy of the best count as ties.
TIE_TOLERANCE = 1e-9


def signed_area(curve: ArrayLike) -> float:
    """Euclidean signed area of the closed polygon in the disc (shoelace); > 0 for counterclockwise.

    The disc model is conformal and orientation-preserving, so the sign is the curve's hyperbolic
    orientation for a simple curve. The sum is taken about the first vertex: the area does not
    change, but near the rim raw products ``conj(z_k) z_{k+1}`` are ~1 and cancel to noise.
    """
    z = np.asarray(curve, dtype=np.complex128)
    w = z - z[0]
    return 0.5 * float(np.sum(np.imag(np.conj(w) * np.roll(w, -1))))


def counterclockwise(curve: ArrayLike) -> Complex:
    """The curve oriented counterclockwise, keeping its start vertex ``z_0``."""
    z = np.asarray(curve, dtype=np.complex128)
    if signed_area(z) < 0:
        z = np.roll(z[::-1], 1)
    return z


def _invariants(z: Complex) -> tuple[Real, Real, Real]:
    from core.polygon import invariants  # the solver's definition, so both modules agree on δ's sign

    d, delta, kappa = invariants(z)
    return np.asarray(d), np.asarray(delta), np.asarray(kappa)


def curvature_profile(curve: ArrayLike) -> Real:
    """Discrete geodesic curvature ``κ_k = 2 δ_k / (d_{k−1} + d_k)`` at each vertex of a closed polygon."""
    return _invariants(np.asarray(curve, dtype=np.complex128))[2]


def turning_function(curve: ArrayLike) -> Real:
    """Periodic turning function ``Θ_k = Σ_{j≤k} δ_j − T σ_k`` (module docstring), one value per vertex.

    ``σ_k`` is the arc-length fraction at the end of edge k (``d_0 + … + d_k`` over the perimeter).
    """
    d, delta, _ = _invariants(np.asarray(curve, dtype=np.complex128))
    return np.cumsum(delta) - delta.sum() * (np.cumsum(d) / d.sum())


def centred(curve: ArrayLike) -> Complex:
    """The curve moved by the isometry ``w ↦ (w − c)/(1 − conj(c) w)`` taking its centroid c to 0."""
    from core.disc import centroid, to_origin

    z = np.asarray(curve, dtype=np.complex128)
    return to_origin(z, centroid(z))


def _correlate(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``out[s] = Σ_k conj(a_k) b_{k+s}`` (indices mod n) by FFT."""
    return np.fft.ifft(np.conj(np.fft.fft(a)) * np.fft.fft(b))


def distortion(source: ArrayLike, target: ArrayLike, criterion: str = "position") -> Real:
    """``D(s)`` for every cyclic shift s of the target (module docstring); equal vertex counts."""
    z0 = np.asarray(source, dtype=np.complex128)
    z1 = np.asarray(target, dtype=np.complex128)
    if z0.shape != z1.shape:
        raise ValueError(f"shift matching needs equal vertex counts, got {z0.size} and {z1.size}")
    if criterion == "position":
        a, b = centred(z0), centred(z1)
    elif criterion == "turning":
        a, b = turning_function(z0), turning_function(z1)
        a, b = a - a.mean(), b - b.mean()  # the best constant c is the mean difference
    elif criterion == "curvature":
        a, b = curvature_profile(z0), curvature_profile(z1)
    else:
        raise ValueError(f"unknown criterion {criterion!r}; choose one of {', '.join(CRITERIA)}")
    energy = float(np.vdot(a, a).real + np.vdot(b, b).real)
    return energy - 2.0 * _correlate(a, b).real


def best_shift(source: ArrayLike, target: ArrayLike, criterion: str = "position") -> int:
    """The cyclic shift ``s`` minimizing :func:`distortion` for two curves of equal vertex count.

    ``np.roll(target, -s)`` then starts at the target vertex matched to the source's ``z_0``.
    """
    z0 = np.asarray(source, dtype=np.complex128)
    z1 = np.asarray(target, dtype=np.complex128)
    dd = distortion(z0, z1, criterion)
    scale = float(np.max(np.abs(dd)))
    ties = np.flatnonzero(dd <= dd.min() + TIE_TOLERANCE * max(scale, 1e-300))
    if ties.size == 1:
        return int(ties[0])
    from core.disc import dist

    return int(ties[np.argmin(dist(z0[0], z1[ties]))])


def correspond(
    source: ArrayLike, target: ArrayLike, n: int | None = None, *, criterion: str = "position", align: str = "shift"
) -> tuple[Complex, Complex]:
    """Resample two closed curves to a common ``n``, orient both counterclockwise and align the start.

    Parameters
    ----------
    source, target : array_like of complex
        Closed curves inside the disc, any vertex counts (dense polylines are best: resampling is
        exact on the given polygon).
    n : int, optional
        Common vertex count; default the larger of the two input counts.
    criterion : {"position", "turning", "curvature"}
        The distortion the target's start vertex minimizes (module docstring).
    align : {"shift", "features"}
        ``"shift"`` (core's default): equal arc-length samples, one cyclic shift (this module).
        ``"features"`` (the tiler's default): a monotone reparametrisation found by dynamic
        programming over the corner profiles, so that corners map to corners (:mod:`core.align`;
        it starts from the ``criterion``'s shift; samples are not equally spaced, and every
        vertex lies on its input polygon).

    Returns
    -------
    source, target : ndarray of complex, shape (n,)
        Both counterclockwise, equally spaced in hyperbolic arc length (``"shift"``); the source
        keeps its start vertex, the target starts at the vertex minimizing the distortion
        (:func:`best_shift`).
    """
    s = as_curve(source, label="source")
    t = as_curve(target, label="target")
    if n is None:
        n = max(s.size, t.size)
    if align == "features":
        from core.align import feature_correspond

        return feature_correspond(
            counterclockwise(s), counterclockwise(t), n, shift=lambda a, b: best_shift(a, b, criterion)
        )
    if align != "shift":
        raise ValueError(f"unknown align {align!r}; choose 'shift' or 'features'")
    s = resample(counterclockwise(s), n, label="source")
    t = resample(counterclockwise(t), n, label="target")
    shift = best_shift(s, t, criterion)
    return s, np.roll(t, -shift)

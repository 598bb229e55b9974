"""Automatic correspondence between two closed curves: common vertex count, orientation, start vertex.

:func:`core.blend` blends vertex ``k`` of the source into vertex ``k`` of the target, so both
polygons need the same ``n``, the same orientation and a start vertex that matches. This module
resamples both by hyperbolic arc length (:func:`core.resample`), turns both counterclockwise and
picks the target's start vertex by the cyclic shift ``s`` that minimizes the distortion

    D(s) = Σ_k (κ⁰_k − κ¹_{k+s})²,

the L2 difference of the two discrete geodesic curvature profiles (paper eq. 6). With equal arc
length spacing on both curves this compares curvature against arc-length fraction; the sum
expands to ``‖κ⁰‖² + ‖κ¹‖² − 2 (κ⁰ ⋆ κ¹)(s)``, so all n shifts cost one FFT cross-correlation,
O(n log n). Near-ties (curves with rotational symmetry, a circle) go to the shift whose start
vertex lies nearest the source's in hyperbolic distance.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.resample import as_curve, resample

__all__ = ["correspond", "best_shift", "signed_area", "counterclockwise", "curvature_profile"]

Complex = NDArray[np.complex128]
Real = NDArray[np.float64]

#: Shifts whose distortion is within this fraction of the profiles' energy of the best count as ties.
TIE_TOLERANCE = 1e-9


def signed_area(curve: ArrayLike) -> float:
    """Euclidean signed area of the closed polygon in the disc (shoelace); > 0 for counterclockwise.

    The disc model is conformal and orientation-preserving, so the sign is the curve's hyperbolic
    orientation for a simple curve.
    """
    z = np.asarray(curve, dtype=np.complex128)
    return 0.5 * float(np.sum(np.imag(np.conj(z) * np.roll(z, -1))))


def counterclockwise(curve: ArrayLike) -> Complex:
    """The curve oriented counterclockwise, keeping its start vertex ``z_0``."""
    z = np.asarray(curve, dtype=np.complex128)
    if signed_area(z) < 0:
        z = np.roll(z[::-1], 1)
    return z


def curvature_profile(curve: ArrayLike) -> Real:
    """Discrete geodesic curvature ``κ_k = 2 δ_k / (d_{k−1} + d_k)`` at each vertex of a closed polygon."""
    z = np.asarray(curve, dtype=np.complex128)
    try:
        from core import invariants  # the solver's definition, so both modules agree on δ's sign
    except ImportError:  # solver not landed yet
        return _curvature(z)
    return np.asarray(invariants(z)[2], dtype=np.float64)


def _curvature(z: Complex) -> Real:
    from core import disc

    nxt, prv = np.roll(z, -1), np.roll(z, 1)
    out_dir = disc.log(nxt, z)
    in_dir = -disc.log(prv, z)
    delta = np.angle(out_dir / in_dir)
    d = disc.dist(z, nxt)
    return 2.0 * delta / (np.roll(d, 1) + d)


def best_shift(source: ArrayLike, target: ArrayLike) -> int:
    """The cyclic shift ``s`` minimizing ``Σ_k (κ⁰_k − κ¹_{k+s})²`` for two curves of equal vertex count.

    ``np.roll(target, -s)`` then starts at the target vertex matched to the source's ``z_0``.
    """
    z0 = np.asarray(source, dtype=np.complex128)
    z1 = np.asarray(target, dtype=np.complex128)
    if z0.shape != z1.shape:
        raise ValueError(f"best_shift needs equal vertex counts, got {z0.size} and {z1.size}")
    k0 = curvature_profile(z0)
    k1 = curvature_profile(z1)
    corr = np.fft.irfft(np.conj(np.fft.rfft(k0)) * np.fft.rfft(k1), n=k0.size)  # corr[s] = Σ κ⁰_k κ¹_{k+s}
    distortion = float(np.dot(k0, k0) + np.dot(k1, k1)) - 2.0 * corr
    energy = float(np.dot(k0, k0) + np.dot(k1, k1))
    ties = np.flatnonzero(distortion <= distortion.min() + TIE_TOLERANCE * max(energy, 1e-300))
    if ties.size == 1:
        return int(ties[0])
    from core.disc import dist

    return int(ties[np.argmin(dist(z0[0], z1[ties]))])


def correspond(source: ArrayLike, target: ArrayLike, n: int | None = None) -> tuple[Complex, Complex]:
    """Resample two closed curves to a common ``n``, orient both counterclockwise and align the start.

    Parameters
    ----------
    source, target : array_like of complex
        Closed curves inside the disc, any vertex counts (dense polylines are best: resampling is
        exact on the given polygon).
    n : int, optional
        Common vertex count; default the larger of the two input counts.

    Returns
    -------
    source, target : ndarray of complex, shape (n,)
        Both equally spaced in hyperbolic arc length and counterclockwise; the source keeps its
        start vertex, the target starts at the vertex minimizing the curvature distortion
        (:func:`best_shift`).
    """
    s = as_curve(source, label="source")
    t = as_curve(target, label="target")
    if n is None:
        n = max(s.size, t.size)
    s = resample(counterclockwise(s), n, label="source")
    t = resample(counterclockwise(t), n, label="target")
    shift = best_shift(s, t)
    return s, np.roll(t, -shift)

"""Poincaré disc geometry (paper §3), vectorized and careful near the boundary.

The metric is ``4 |dz|² / (1 − |z|²)²`` (curvature −1). Every function accepts
numpy arrays (or scalars) of complex points and broadcasts. ``1 − |z|²`` is always
formed as ``(1 − |z|)(1 + |z|)``, which loses no digits as ``|z| → 1``.

SU(1,1) matrices are complex arrays of shape ``(..., 2, 2)`` of the form
``[[a, b], [conj(b), conj(a)]]`` with ``|a|² − |b|² = 1``; they act by
``z ↦ (a z + b) / (conj(b) z + conj(a))`` and ``±M`` act the same.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "one_minus_abs2",
    "conformal_factor",
    "dist",
    "exp",
    "log",
    "geodesic",
    "mobius",
    "compose",
    "compose_rows",
    "mobius_rows",
    "inverse",
    "renormalize",
    "translation",
    "involution",
    "rotation_matrix",
    "translation_matrix",
    "to_origin",
    "centroid",
    "enclosing_centre",
]

Complex = NDArray[np.complex128]
Real = NDArray[np.float64]


def one_minus_abs2(z: ArrayLike) -> Real:
    """``1 − |z|²`` computed as ``(1 − |z|)(1 + |z|)`` (no cancellation near the boundary)."""
    r = np.abs(np.asarray(z, dtype=np.complex128))
    return (1.0 - r) * (1.0 + r)


def conformal_factor(z: ArrayLike) -> Real:
    """The metric's conformal factor ``λ(z) = 2 / (1 − |z|²)``.

    A Euclidean length ``ℓ`` at ``z`` has hyperbolic length ``λ(z) ℓ``.
    """
    return 2.0 / one_minus_abs2(z)


def _one_minus_conj_mul(a: Complex, b: Complex) -> Complex:
    """``1 − conj(a) b`` written as ``(1 − |a|²) + conj(a)(a − b)``.

    For nearby points close to the boundary the direct form cancels almost every
    digit; here both terms are formed from exactly representable differences.
    """
    return one_minus_abs2(a) + np.conj(a) * (a - b)


def dist(a: ArrayLike, b: ArrayLike) -> Real:
    """Hyperbolic distance ``2 asinh(|a − b| / √((1 − |a|²)(1 − |b|²)))``.

    Accurate for tiny distances (no ``arccosh(1 + …)``) and finite up to
    ``|z| = 1 − 1e−12`` (no ``artanh`` of a number rounded to 1).
    """
    a = np.asarray(a, dtype=np.complex128)
    b = np.asarray(b, dtype=np.complex128)
    return 2.0 * np.arcsinh(np.abs(a - b) / np.sqrt(one_minus_abs2(a) * one_minus_abs2(b)))


def to_origin(point: ArrayLike, base_point: ArrayLike) -> Complex:
    """The isometry ``w ↦ (w − p)/(1 − conj(p) w)`` moving ``base_point`` p to 0, applied to ``point``."""
    p = np.asarray(base_point, dtype=np.complex128)
    w = np.asarray(point, dtype=np.complex128)
    return (w - p) / _one_minus_conj_mul(p, w)


def _from_origin(w: Complex, p: Complex) -> Complex:
    """Inverse of :func:`to_origin`: ``w ↦ (w + p)/(1 + conj(p) w)``."""
    return (w + p) / (1.0 + np.conj(p) * w)


def exp(tangent_vec: ArrayLike, base_point: ArrayLike) -> Complex:
    """Riemannian exponential map.

    Parameters
    ----------
    tangent_vec : array_like of complex
        Euclidean tangent vector at ``base_point`` (its hyperbolic norm is
        ``λ(base_point) |tangent_vec|``).
    base_point : array_like of complex
        Point of the open unit disc.

    Returns
    -------
    ndarray of complex
        The end point of the geodesic of initial velocity ``tangent_vec``, at time 1.
    """
    v = np.asarray(tangent_vec, dtype=np.complex128)
    p = np.asarray(base_point, dtype=np.complex128)
    w = v / one_minus_abs2(p)  # the same vector pulled back to 0
    r = np.abs(w)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(r > 0, w / np.where(r > 0, r, 1.0), 0.0)
    return _from_origin(np.tanh(r) * u, p)


def log(point: ArrayLike, base_point: ArrayLike) -> Complex:
    """Riemannian logarithm, the inverse of :func:`exp`.

    Returns the Euclidean tangent vector at ``base_point`` whose exponential is
    ``point``; its hyperbolic norm equals ``dist(point, base_point)``.
    """
    p = np.asarray(base_point, dtype=np.complex128)
    w = to_origin(point, p)
    r = np.abs(w)
    d = dist(point, p)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(r > 0, w / np.where(r > 0, r, 1.0), 0.0)
    return one_minus_abs2(p) * (0.5 * d) * u


def geodesic(a: ArrayLike, b: ArrayLike, t: ArrayLike) -> Complex:
    """Point at fraction ``t`` of the geodesic from ``a`` to ``b`` (``t = 0`` gives a, 1 gives b)."""
    a = np.asarray(a, dtype=np.complex128)
    b = np.asarray(b, dtype=np.complex128)
    t = np.asarray(t, dtype=np.float64)
    w = to_origin(b, a)
    r = np.abs(w)
    d = dist(a, b)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(r > 0, w / np.where(r > 0, r, 1.0), 0.0)
    out = _from_origin(np.tanh(0.5 * t * d) * u, a)
    return np.where(t == 1.0, b, np.where(t == 0.0, a, out))


def mobius(matrix: ArrayLike, z: ArrayLike) -> Complex:
    """Apply SU(1,1) matrices ``[[a, b], [conj b, conj a]]`` to points: ``(a z + b)/(conj(b) z + conj(a))``."""
    m = np.asarray(matrix, dtype=np.complex128)
    z = np.asarray(z, dtype=np.complex128)
    return (m[..., 0, 0] * z + m[..., 0, 1]) / (m[..., 1, 0] * z + m[..., 1, 1])


def compose(m1: ArrayLike, m2: ArrayLike) -> Complex:
    """Matrix product ``m1 @ m2`` (the map ``m1 ∘ m2``), broadcasting over leading axes."""
    return np.matmul(np.asarray(m1, dtype=np.complex128), np.asarray(m2, dtype=np.complex128))


def compose_rows(a1: ArrayLike, b1: ArrayLike, a2: ArrayLike, b2: ArrayLike) -> tuple[Complex, Complex]:
    """First row ``(a, b)`` of the product ``M1 · M2`` of SU(1,1) matrices given by their first rows.

    An SU(1,1) matrix ``[[a, b], [conj b, conj a]]`` is fixed by its first row, so the tiles, views
    and edge instances carry only ``(a, b)``; the product's first row is
    ``(a1 a2 + b1 conj b2, a1 b2 + b1 conj a2)``. Broadcasts like numpy arithmetic.
    """
    return a1 * a2 + b1 * np.conj(b2), a1 * b2 + b1 * np.conj(a2)


def mobius_rows(a: ArrayLike, b: ArrayLike, z: ArrayLike) -> Complex:
    """Apply the SU(1,1) maps with first rows ``(a, b)`` to ``z``: ``(a z + b) / (conj(b) z + conj(a))``."""
    return (a * z + b) / (np.conj(b) * z + np.conj(a))


def inverse(matrix: ArrayLike) -> Complex:
    """Inverse of SU(1,1) matrices: the adjugate ``[[conj a, −b], [−conj b, a]]``."""
    m = np.asarray(matrix, dtype=np.complex128)
    out = np.empty_like(m)
    out[..., 0, 0] = m[..., 1, 1]
    out[..., 0, 1] = -m[..., 0, 1]
    out[..., 1, 0] = -m[..., 1, 0]
    out[..., 1, 1] = m[..., 0, 0]
    return out


def renormalize(matrix: ArrayLike) -> Complex:
    """Project matrices back onto SU(1,1): restore the ``[[a, b], [conj b, conj a]]`` form and ``|a|² − |b|² = 1``.

    Use after long chains of compositions so that rounding drift does not accumulate.
    """
    m = np.asarray(matrix, dtype=np.complex128)
    a = 0.5 * (m[..., 0, 0] + np.conj(m[..., 1, 1]))
    b = 0.5 * (m[..., 0, 1] + np.conj(m[..., 1, 0]))
    det = np.abs(a) ** 2 - np.abs(b) ** 2
    s = 1.0 / np.sqrt(det)
    a = a * s
    b = b * s
    return _su11(a, b)


def _su11(a: Complex, b: Complex) -> Complex:
    a = np.asarray(a, dtype=np.complex128)
    b = np.asarray(b, dtype=np.complex128)
    out = np.empty(np.broadcast(a, b).shape + (2, 2), dtype=np.complex128)
    out[..., 0, 0] = a
    out[..., 0, 1] = b
    out[..., 1, 0] = np.conj(b)
    out[..., 1, 1] = np.conj(a)
    return out


def translation(z0: ArrayLike) -> Complex:
    """The SU(1,1) hyperbolic translation taking 0 to ``z0`` along the diameter through it.

    ``(1/√(1 − |z0|²)) [[1, z0], [conj z0, 1]]``, i.e. ``w ↦ (w + z0)/(conj(z0) w + 1)``.
    """
    z0 = np.asarray(z0, dtype=np.complex128)
    s = 1.0 / np.sqrt(one_minus_abs2(z0))
    return _su11(s + 0j, s * z0)


def involution(z: ArrayLike) -> Complex:
    """The paper's ``A_z = (1/√(1 − |z|²)) [[−i, i z], [−i conj z, i]]``.

    It acts as ``w ↦ (z − w)/(1 − conj(z) w)``: an involution swapping 0 and ``z``.
    Its derivative at 0 is ``−(1 − |z|²)``, real and negative (docs/maths.md §2).
    """
    z = np.asarray(z, dtype=np.complex128)
    s = 1.0 / np.sqrt(one_minus_abs2(z))
    return _su11(-1j * s + 0 * z, 1j * s * z)


def rotation_matrix(theta: ArrayLike) -> Complex:
    """``R(θ) = diag(e^{iθ/2}, e^{−iθ/2})``: rotation by θ about 0 (note the half angle)."""
    theta = np.asarray(theta, dtype=np.float64)
    return _su11(np.exp(0.5j * theta), np.zeros_like(theta) + 0j)


def translation_matrix(d: ArrayLike) -> Complex:
    """``L(d) = [[cosh(d/2), sinh(d/2)], [sinh(d/2), cosh(d/2)]]``: translation by hyperbolic distance d along the real axis."""
    d = np.asarray(d, dtype=np.float64)
    return _su11(np.cosh(0.5 * d) + 0j, np.sinh(0.5 * d) + 0j)


def centroid(curve: ArrayLike) -> complex:
    """Hyperboloid centroid of a curve's vertices, as a point of the 

    Each vertex z maps to ``(1 + |z|², 2 Re z, 2 Im z) / (1 − |z|²)`` on the hyperboloid; the mean
    vector is timelike and is scaled back onto it, then mapped to the  The sum is formed with
    the curve moved so that its first vertex is at 0 (and the result moved back): near the
    boundary the raw coordinates are ~1/(1 − |z|) and their difference would cancel.
    """
    z = np.asarray(curve, dtype=np.complex128)
    base = z[0]
    w = to_origin(z, base)
    den = one_minus_abs2(w)
    x0 = np.mean((1.0 + np.abs(w) ** 2) / den)
    xv = np.mean(2.0 * w / den)
    norm = np.sqrt((x0 - abs(xv)) * (x0 + abs(xv)))
    c = (xv / norm) / (1.0 + x0 / norm)
    return complex(mobius(translation(base), c))


def enclosing_centre(points: ArrayLike) -> complex:
    """Centre of the smallest hyperbolic disc that holds every point.

    It minimises ``max_k cosh d(c, z_k)``; on the hyperboloid ``cosh d(c, z) = −⟨c, z⟩`` (Minkowski
    product) is linear in c, so this is a convex problem in the hyperboloid's coordinates (a linear
    objective r under ``−⟨c, z_k⟩ ≤ r`` on the sheet), with a unique solution, solved by scipy's
    SLSQP in the two spatial coordinates of c about the points' :func:`centroid` (where the
    coordinates are moderate; they are divided by their largest). The result is equivariant under
    isometries to the solver's tolerance (about 1e−15 on the tests' point sets); the centroid is returned
    where SLSQP does not converge.
    """
    from scipy.optimize import minimize

    z = np.asarray(points, dtype=np.complex128).ravel()
    base = centroid(z)
    w = to_origin(z, base)
    den = one_minus_abs2(w)
    cols = np.stack([(1.0 + np.abs(w) ** 2) / den, 2.0 * w.real / den, 2.0 * w.imag / den], axis=1)
    cols /= np.max(cols[:, 0])

    def margin(v: Real) -> Real:
        x0 = np.sqrt(1.0 + v[0] ** 2 + v[1] ** 2)
        return v[2] - (x0 * cols[:, 0] - v[0] * cols[:, 1] - v[1] * cols[:, 2])

    def margin_jac(v: Real) -> Real:
        x0 = np.sqrt(1.0 + v[0] ** 2 + v[1] ** 2)
        jac = np.empty((cols.shape[0], 3))
        jac[:, 0] = cols[:, 1] - v[0] / x0 * cols[:, 0]
        jac[:, 1] = cols[:, 2] - v[1] / x0 * cols[:, 0]
        jac[:, 2] = 1.0
        return jac

    res = minimize(lambda v: v[2], np.array([0.0, 0.0, 1.0]), jac=lambda v: np.array([0.0, 0.0, 1.0]),
                   constraints=[{"type": "ineq", "fun": margin, "jac": margin_jac}], method="SLSQP",
                   options={"ftol": 1e-15, "maxiter": 200})
    if not np.all(np.isfinite(res.x)) or np.min(margin(res.x)) < -1e-9:
        return base
    x1, x2 = res.x[:2]
    c = complex(x1, x2) / (1.0 + np.sqrt(1.0 + x1 * x1 + x2 * x2))
    return complex(mobius(translation(base), c))

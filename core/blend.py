"""Blending of two closed hyperbolic polygons: Algorithms 1 and 2 of the paper (§5).

At time ``t`` the in-between polygon has the interpolated side lengths (eq. 14) and exterior
angles (Alg. 1, eq. 16) or curvatures turned back into angles (Alg. 2, eqs. 15 and 6), corrected
by the smallest ``ε`` that closes it (eqs. 21–22), and is rebuilt from the start vertex on the
geodesic between the two start vertices (eq. 17) and the start direction interpolated along the
shorter turn (eq. 18).

``closure_error`` is the hyperbolic distance between the rebuilt ``z_n`` and ``z_0``. It is
computed intrinsically as ``2 asinh |s2|`` from the same prefix product that places the vertices
(``z_n = H P_n · 0``, ``z_0 = H · 0`` and H is an isometry), so it does not pick up the rounding
of the final placement, which near the boundary is ~1 ulp × the conformal factor 2/(1 − |z|²)
(MATH.md) and says nothing about whether the polygon closes. Curves moved toward the boundary
by isometries ("blending to infinity", up to |z| = 1 − 1e−9) therefore close as well as at the
centre (~1e−15); only the placed vertices carry the ulp × conformal-factor error.

What float64 cannot do is close polygons of large hyperbolic *size*: the walk amplifies the
rounding of every angle by ``c = max_k |P_k|² ~ e^{d(z_0, z_k)}``, so a blend is accepted when
``closure_error <= max(1e−10, 1e−14 √n c)`` (so 1e−10 while ``√n c <= 1e4``: a hyperbolic
diameter up to about 6 at n = 256; actual errors are usually far below the bound). Curves much larger than that (say a shape of hyperbolic radius ≥ 3 centred at 0,
reaching |z| > 0.9 all round) make the closing problem so stiff that its solution path in t can
fold back; such blends may raise :class:`BlendError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from core import closure, polygon, validate

__all__ = ["Blend", "BlendError", "blend", "Blender"]


class BlendError(ValueError):
    """The in-between polygon could not be closed (no unclosed polygon is ever returned)."""


@dataclass(frozen=True)
class Blend:
    """One closed in-between polygon.

    Attributes
    ----------
    vertices : ndarray of complex, shape (n,)
        Closed implicitly; index 0 is the start vertex (eq. 17).
    correction : ndarray of float, shape (n,)
        ``ε_k`` added to the interpolated exterior angles.
    objective : float
        ``Σ 4 ε_k² / (d_{k−1} + d_k)²`` (eq. 21), i.e. ``‖κ̄ − κ‖²``.
    closure_error : float
        Hyperbolic distance between the rebuilt ``z_n`` and ``z_0``.
    iterations : int
        Solver iterations (Newton steps for ``sqp``, SLSQP iterations for ``slsqp``).
    """

    vertices: NDArray[np.complex128]
    correction: NDArray[np.float64]
    objective: float
    closure_error: float
    iterations: int

    def _repr_svg_(self) -> str:
        """The polygon in the disc as SVG text (Jupyter shows a Blend as a picture)."""
        from core.display import curves_svg

        return curves_svg(self.vertices)


_METHOD_CODE = {"angle": closure.ANGLE, "curvature": closure.CURVATURE}


def _wrap(angle: float) -> float:
    """Angle reduced to [−π, π): the shorter turn."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _closure_tolerance(n: int, cmax: float) -> float:
    """Largest accepted closure error: 1e−10, or the rounding floor of S where that is larger.

    Rounding in S grows with ``c = max_k |P_k|² ~ e^{d(z_0, z_k)}``, which for curves near the
    boundary is about the squared ratio of conformal factors across the curve (MATH.md).
    """
    return max(1e-10, 1e-14 * math.sqrt(n) * cmax)


@njit(cache=True)
def _start_vertex(a: complex, b: complex, t: float) -> complex:
    """Eq. 17: the point at fraction t of the geodesic a → b (scalar :func:`core.disc.geodesic`)."""
    if t == 0.0:
        return a
    if t == 1.0:
        return b
    ra = abs(a)
    ha = (1.0 - ra) * (1.0 + ra)
    rb = abs(b)
    hb = (1.0 - rb) * (1.0 + rb)
    w = (b - a) / (ha + np.conj(a) * (a - b))  # b moved to a frame where a is 0
    r = abs(w)
    if r == 0.0:
        return a
    d = 2.0 * np.arcsinh(abs(a - b) / np.sqrt(ha * hb))
    v = np.tanh(0.5 * t * d) * (w / r)
    return (v + a) / (1.0 + np.conj(a) * v)


@njit(cache=True)
def _objective(eps, d):
    """Eq. 21: ``Σ_k 4 ε_k² / (d_{k−1} + d_k)²``."""
    f = 0.0
    for k in range(eps.size):
        s = d[k - 1] + d[k]
        f += 4.0 * eps[k] * eps[k] / (s * s)
    return f


class _Pair:
    """Invariants of a validated source/target pair, shared by :func:`blend` and :class:`Blender`."""

    def __init__(self, source: ArrayLike, target: ArrayLike, method: str) -> None:
        self.z0, self.z1 = validate.pair(source, target)
        self.method = validate.method(method)
        self.code = _METHOD_CODE[self.method]
        inv0, alpha0 = polygon._invariants_and_direction(self.z0)
        inv1, alpha1 = polygon._invariants_and_direction(self.z1)
        self.d0 = inv0.lengths
        self.d1 = inv1.lengths
        if self.method == "angle":
            self.x0, self.x1 = inv0.angles, inv1.angles
        else:
            self.x0, self.x1 = inv0.curvatures, inv1.curvatures
        self.alpha0 = alpha0
        self.turn = _wrap(alpha1 - alpha0)

    def finish(self, t: float, res: closure.ClosureResult) -> Blend:
        if not res.converged:
            raise BlendError(
                f"could not close the in-between polygon at t = {t} ({self.method} blending, "
                f"closure residual {res.residual:.3g} after {res.iterations} iterations)"
            )
        theta = res.angles + res.correction
        start = _start_vertex(complex(self.z0[0]), complex(self.z1[0]), t)
        direction = self.alpha0 + t * self.turn
        z, err, cmax = polygon.walk(theta, res.lengths, start, direction)
        if not err <= _closure_tolerance(theta.size, cmax):
            raise BlendError(f"the in-between polygon at t = {t} did not close (closure error {err:.3g})")
        if not np.all(np.isfinite(z)):
            raise BlendError(f"the in-between polygon at t = {t} could not be placed in the disc")
        objective = _objective(res.correction, res.lengths)
        return Blend(z, res.correction, objective, err, res.iterations)


def blend(
    source: ArrayLike,
    target: ArrayLike,
    t: float,
    method: str = "angle",
    solver: str = "sqp",
) -> Blend:
    """The closed in-between polygon of ``source`` and ``target`` at time ``t``.

    Parameters
    ----------
    source, target : array_like of complex, shape (n,)
        Closed polygons (first vertex not repeated), strictly inside the unit disc, with the
        same number ``n >= 3`` of vertices in correspondence (index 0 with index 0).
    t : float
        Blend time in [0, 1]: 0 gives the source, 1 the target.
    method : {"angle", "curvature"}
        Algorithm 1 (interpolate exterior angles) or Algorithm 2 (interpolate curvatures).
    solver : {"sqp", "slsqp"}
        The fast Newton/SQP solver, or scipy's SLSQP as a slow reference.

    Returns
    -------
    Blend

    Raises
    ------
    ValueError
        On bad input (the message names the problem).
    BlendError
        If the polygon cannot be closed.
    """
    t = validate.blend_time(t)
    solver = validate.solver(solver)
    pair = _Pair(source, target, method)
    if solver == "sqp":
        res = closure.solve(pair.d0, pair.d1, pair.x0, pair.x1, pair.code, t)
    else:
        from core import reference

        res = reference.solve(pair.d0, pair.d1, pair.x0, pair.x1, pair.code, t)
    return pair.finish(t, res)


class Blender:
    """Blends of one source/target pair at many times, reusing invariants and warm-starting.

    ``Blender(source, target, method).at(t)`` equals ``blend(source, target, t, method)``
    wherever both converge, whatever came before: a cold blend follows the solution branch from
    the nearer end (``t = 0`` or ``1``, where ``ε = 0``) through fixed nodes in t (their spacing
    depends on the pair only) and then from the last node before ``t`` to ``t``; the Blender
    keeps the nodes it has solved, so each ``at(t)`` costs one short leg, and does the same
    computation as the cold blend (:class:`core.closure.Path`).

    Parameters
    ----------
    source, target, method
        As for :func:`blend` (solver ``sqp``).
    """

    def __init__(self, source: ArrayLike, target: ArrayLike, method: str = "angle") -> None:
        self._pair = _Pair(source, target, method)
        p = self._pair
        self._path = closure.Path(p.d0, p.d1, p.x0, p.x1, p.code)

    @property
    def method(self) -> str:
        return self._pair.method

    def at(self, t: float) -> Blend:
        """The closed in-between polygon at time ``t`` (see :func:`blend`)."""
        t = validate.blend_time(t)
        return self._pair.finish(t, self._path.solve(t))

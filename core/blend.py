"""Blending of two closed hyperbolic polygons: Algorithms 1 and 2 of the paper (§5).

At time ``t`` the in-between polygon has the interpolated side lengths (eq. 14) and exterior
angles (Alg. 1, eq. 16) or curvatures turned back into angles (Alg. 2, eqs. 15 and 6), corrected
by the smallest ``ε`` that closes it (eqs. 21–22), and is rebuilt from the start vertex on the
geodesic between the two start vertices (eq. 17) and a start direction: by default the source's
start direction parallel-transported along that geodesic and turned by ``t`` times the angle
between the transported and the target's direction (``start="transport"``, which commutes with
every isometry), or the paper's eq. 18, the angle with the x-axis interpolated along the shorter
turn (``start="paper"``). See docs/solver.md §5.

``closure_error`` is the hyperbolic distance between the rebuilt ``z_n`` and ``z_0``. It is
computed intrinsically as ``2 asinh |s2|`` from the same prefix product that places the vertices
(``z_n = H P_n · 0``, ``z_0 = H · 0`` and H is an isometry), so it does not pick up the rounding
of the final placement, which near the boundary is ~1 ulp × the conformal factor 2/(1 − |z|²)
(docs/solver.md §1) and says nothing about whether the polygon closes. Curves moved toward the
boundary by isometries ("blending to infinity", up to |z| = 1 − 1e−9) therefore close as well as
at the centre (~1e−15); only the placed vertices carry the ulp × conformal-factor error.

A blend is accepted when ``closure_error <= max(1e−10, 1e−14 √n c) · min(1, perimeter)``: the
walk amplifies the rounding of every angle by ``c = max_k |P_k|² ~ e^{d(z_0, z_k)}`` (so curves
of large hyperbolic size get a looser bound), and a gap is only small relative to the polygon's
own size (docs/solver.md §6). Curves of perimeter below :data:`TINY` are blended as their twins
scaled up to that perimeter, about the start vertex, where the disc is Euclidean to within
``TINY²``; the result is scaled back (docs/solver.md §6).
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from core import closure, compiling, descent, extended, growth, polygon, shooting, validate

__all__ = ["Blend", "BlendError", "blend", "Blender", "STARTS", "TINY"]

#: start-direction rules: parallel transport (default, isometry-equivariant) or the paper's eq. 18
STARTS = ("transport", "paper")

#: perimeter below which a pair is blended as its rescaled twin (the disc is Euclidean there)
TINY = 1e-5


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
        ``Σ 4 ε_k² / (d_{k−1} + d_k)²`` (eq. 21), i.e. ``‖κ̄ − κ‖²`` (``inf`` where that
        overflows, for curves of perimeter ~1e−150 and below).
    closure_error : float
        Hyperbolic distance between the rebuilt ``z_n`` and ``z_0``.
    iterations : int
        Solver iterations (Newton steps for ``sqp``, SLSQP iterations for ``slsqp``).
    branch : float
        The end (0.0 or 1.0) whose solution branch in t the correction lies on; NaN where it
        is not on a followed branch (``solver="slsqp"``, or one of the solver's last resorts closed
        a polygon that neither branch reaches: the SQP from ε = 0, the branches past their folds,
        growth from smaller copies or multiple shooting, docs/solver.md §4 and §7; such a
        correction may be a saddle, and multiple shooting's is closed but not stationary).
    better : float or None
        The objective of the other end's branch at the same t where that is a closed solution
        with a clearly lower objective (below 0.999 × ``objective``): the price of staying on
        one continuous branch instead of taking the paper's "smallest correction". Filled by
        :meth:`Blender.at` on pairs with :attr:`Blender.folds` (elsewhere both ends' branches
        are one and the same); ``None`` when there is none or it was not looked for (cold
        :func:`blend`, which solves one branch only to stay fast).
    minimal : bool or None
        Whether the correction is a strict local minimum of the closing problem (eq. 22): True on a
        followed branch and wherever the corrector, the double-double descent or the second-order
        check (:func:`core.descent.is_strict_minimum`) confirms it; False for a closed polygon that
        is not one (a saddle, or multiple shooting's closed polygons, docs/solver.md §8), so that it
        is never passed off as the smallest correction; None where not checked (n > 512).
    correction_low : ndarray of float or None
        Where the minimum lies beyond float64's walk (``max_k |P_k|² ~ 1e12``, curves of large
        hyperbolic size): the double-double low part of ε; the vertices are walked with both.
    """

    vertices: NDArray[np.complex128]
    correction: NDArray[np.float64]
    objective: float
    closure_error: float
    iterations: int
    branch: float = float("nan")
    better: float | None = None
    minimal: bool | None = None
    correction_low: NDArray[np.float64] | None = None

    def _repr_svg_(self) -> str:
        """The polygon in the disc as SVG text (Jupyter shows a Blend as a picture)."""
        from core.display import curves_svg

        return curves_svg(self.vertices)


_METHOD_CODE = {"angle": closure.ANGLE, "curvature": closure.CURVATURE}


def _wrap(angle: float) -> float:
    """Angle reduced to [−π, π): the shorter turn."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _closure_tolerance(n: int, cmax: float, size: float = 1.0) -> float:
    """Largest accepted closure error: 1e−10, or the rounding floor of S where that is larger, at
    most 1e−7 (a walk that diverged has an astronomical c), times ``min(1, size)`` (the perimeter).

    Rounding in S grows with ``c = max_k |P_k|² ~ e^{d(z_0, z_k)}``, which for curves near the
    boundary is about the squared ratio of conformal factors across the curve (docs/solver.md §6).
    """
    return min(max(1e-10, 1e-14 * math.sqrt(n) * cmax), 1e-7) * min(1.0, size)


def _start_vertex(a: complex, b: complex, t: float) -> complex:
    """Eq. 17: the point at fraction t of the geodesic a → b, measured from the nearer end.

    From the far end ``tanh(t d / 2)`` rounds to 1 once ``t d / 2 ≳ 19`` (two curves at
    ``|z| = 1 − 1e−9`` on opposite sides are ~42 apart), which put the point off the geodesic;
    from the nearer end the distance walked is at most ``d / 2`` and the point lands at the
    rounding of complex128 there (docs/solver.md §5). Plain Python: it runs once per blend, on scalars.
    """
    if t == 0.0:
        return a
    if t == 1.0:
        return b
    if t > 0.5:  # 1 − t is exact here
        a, b, t = b, a, 1.0 - t
    ra = abs(a)
    ha = (1.0 - ra) * (1.0 + ra)
    rb = abs(b)
    hb = (1.0 - rb) * (1.0 + rb)
    w = (b - a) / (ha + a.conjugate() * (a - b))  # b moved to a frame where a is 0
    r = abs(w)
    if r == 0.0:
        return a
    d = 2.0 * math.asinh(abs(a - b) / math.sqrt(ha * hb))
    v = math.tanh(0.5 * t * d) * (w / r)
    return (v + a) / (1.0 + a.conjugate() * v)


def _transport_direction(a: complex, b: complex, p: complex, alpha0: float, alpha1: float, t: float) -> float:
    """Start direction at ``p`` (eq. 17's point at t) by parallel transport along the geodesic a → b.

    Parallel transport along a geodesic keeps the angle with the geodesic's tangent, so the
    source's direction α0 at a, carried to b, makes the angle ``α0 − γ_a`` with the geodesic
    (γ_a, γ_b, γ_p its tangent's directions at a, b, p, all pointing from a to b). θ is the
    signed turn from the carried direction to the target's α1 (the shorter one), and at time t
    the carried direction at p is turned by ``t θ``. Only angles between tangent vectors at one
    point enter, so the result commutes with isometries. For a = b it is eq. 18.
    """
    if a == b:
        return alpha0 + t * _wrap(alpha1 - alpha0)
    ga = cmath.phase(_toward(a, b))
    gb = cmath.phase(-_toward(b, a))
    theta = _wrap(alpha1 - (gb + alpha0 - ga))
    if t == 0.0:
        return alpha0
    if t == 1.0:
        return gb + alpha0 - ga + theta
    # at p the geodesic's direction toward b (or away from a, whichever point is farther)
    if abs(_toward(p, b)) >= abs(_toward(p, a)):
        gp = cmath.phase(_toward(p, b))
    else:
        gp = cmath.phase(-_toward(p, a))
    return gp + alpha0 - ga + t * theta


@njit(cache=True)
def _objective(eps, d):
    """Eq. 21: ``Σ_k 4 ε_k² / (d_{k−1} + d_k)²`` (compiled: numpy's roll alone costs more at small n)."""
    f = 0.0
    for k in range(eps.size):
        s = d[k - 1] + d[k]
        f += 4.0 * eps[k] * eps[k] / (s * s)
    return f


def _toward(p: complex, q: complex) -> complex:
    """Euclidean direction at ``p`` of the geodesic from ``p`` to ``q`` (unnormalised; 0 if p = q).

    The pull-back ``w ↦ (w − p)/((1 − |p|²) + conj(p)(p − w))`` has a real positive derivative at
    p, so the direction of the image of q is the direction at p.
    """
    r = abs(p)
    return (q - p) / ((1.0 - r) * (1.0 + r) + p.conjugate() * (p - q))


def _turning_word(m: int) -> str:
    if m > 0:
        return f"counterclockwise (turning number {m})"
    if m == 0:
        return "as a figure eight (turning number 0)"
    return f"clockwise (turning number {m})"


#: The first blend in a fresh install compiles the solver's numba kernels (34-51 s of CPU, up to
#: 52 s wall, on the 2-core build machine, 73-80 s before each kernel was compiled for one
#: signature only): said once on stderr (core.compiling).
SOLVER_NOTICE = compiling.Notice("the closing solver", "20-60 s", lambda: closure._leg)

#: A blend still running after 10 s says why, once per process: on curves of large hyperbolic
#: size (radius 4-5) a blend that only the last resorts close, or that none closes, takes 10-60 s
#: on the 2-core build machine (44 s for circle -> star at radius 5, n = 256, Alg. 2, t = 1/2,
#: which fails). Not during the process's first blend where the solver is being compiled.
SLOW_NOTICE = compiling.SlowNotice(
    "the blend at t = {t} has run for {after} s; on curves of large hyperbolic size one blend can take up to a "
    "minute, where the solution branches do not reach t and the solver's last resorts run (growing both curves, "
    "multiple shooting)", 10.0, unless=lambda: SOLVER_NOTICE.printed and not SLOW_NOTICE.finished)


class _Pair:
    """Invariants of a validated source/target pair, shared by :func:`blend` and :class:`Blender`."""

    def __init__(self, source: ArrayLike, target: ArrayLike, method: str, start: str = "transport") -> None:
        SOLVER_NOTICE()
        self.z0, self.z1 = validate.pair(source, target)
        self.method = validate.method(method)
        self.start = validate.start(start)
        self.code = _METHOD_CODE[self.method]
        inv0, alpha0, m0 = polygon.describe(self.z0)
        inv1, alpha1, m1 = polygon.describe(self.z1)
        if m0 * m1 < 0:
            raise ValueError(
                f"source turns {_turning_word(m0)} and target {_turning_word(m1)}: curves of opposite "
                "orientation cannot be blended (the in-between would have to turn inside out); reverse one "
                "of them, or pass both through core.correspond, which turns both counterclockwise"
            )
        self.turning = (m0, m1)
        #: the start vertices z_0 of both curves, as Python complex (eq. 17)
        self.start0, self.start1 = complex(self.z0[0]), complex(self.z1[0])
        size = max(polygon.perimeter(inv0.lengths), polygon.perimeter(inv1.lengths))
        # tiny curves: solve the twin problem with lengths scaled up to perimeter TINY
        self.scale = TINY / size if size < TINY else 1.0
        self.d0 = inv0.lengths * self.scale if self.scale != 1.0 else inv0.lengths
        self.d1 = inv1.lengths * self.scale if self.scale != 1.0 else inv1.lengths
        if self.method == "angle":
            self.x0, self.x1 = inv0.angles, inv1.angles
        elif self.scale == 1.0:
            self.x0, self.x1 = inv0.curvatures, inv1.curvatures
        else:
            self.x0 = 2.0 * inv0.angles / (np.roll(self.d0, 1) + self.d0)
            self.x1 = 2.0 * inv1.angles / (np.roll(self.d1, 1) + self.d1)
        self.alpha0 = alpha0
        self.alpha1 = alpha1
        self.turn = _wrap(alpha1 - alpha0)
        #: the solver's last resort for curves of large size (:mod:`core.growth`; tiny curves are never large)
        self.grow = growth.Growth(self.z0, self.z1, (self.d0, self.d1, self.x0, self.x1, self.code)) if self.scale == 1.0 else None
        #: and after it, multiple shooting (:mod:`core.shooting`)
        self.shoot = shooting.Shooting((self.d0, self.d1, self.x0, self.x1, self.code)) if self.scale == 1.0 else None

    @property
    def resorts(self) -> dict:
        """The last resorts of :class:`core.closure.Path` for this pair, as its keyword arguments."""
        return {"grow": self.grow, "shoot": self.shoot, "descend": descent.descend, "extend": descent.descend_extended}

    def direction(self, t: float, p: complex) -> float:
        if self.start == "paper":
            return self.alpha0 + t * self.turn  # eq. 18
        return _transport_direction(self.start0, self.start1, p, self.alpha0, self.alpha1, t)

    def finish(self, t: float, res: closure.ClosureResult, better: float | None = None) -> Blend:
        if not res.converged and res.turning is not None:
            raise BlendError(
                f"could not close the in-between polygon at t = {t} ({self.method} blending): neither the "
                f"solution branch from t = 0 nor the one from t = 1 reaches it, and the only closed polygon "
                f"found turns {_turning_word(res.turning)}, where the source turns {_turning_word(self.turning[0])} "
                f"and the target {_turning_word(self.turning[1])}: another curve, not an in-between"
            )
        if not res.converged:
            residual = res.residual if math.isfinite(res.residual) else float("inf")
            tried = ", nor does growing both curves from smaller copies" if self.grow is not None and self.grow.useful else ""
            if self.shoot is not None and self.shoot.useful:
                tried += ", nor multiple shooting"
            raise BlendError(
                f"could not close the in-between polygon at t = {t} ({self.method} blending): neither the "
                f"solution branch from t = 0 nor the one from t = 1 reaches it, and an SQP started at ε = 0 "
                f"does not close it (closure residual {residual:.3g} after {res.iterations} iterations){tried}"
            )
        theta = res.angles + res.correction
        start = _start_vertex(self.start0, self.start1, t)
        direction = self.direction(t, start)
        work, cwork = closure.scratch(theta.size)
        if res.low is not None:
            # a minimum beyond float64's walk (core.descent.descend_extended): placed from the
            # double-double walk of correction + low, which closes where the float64 one does not
            walk = extended.Walk(res.lengths, res.angles)
            walk.walk(res.correction, res.low)
            z, finite = polygon.place(walk.pa, walk.pb, start, direction - theta[0])
            err = 2.0 * math.asinh(abs(walk.pb[-1]))
            cmax = walk.cmax
            size = polygon.perimeter(res.lengths)
        elif self.scale == 1.0:
            z, err, cmax, size, finite = polygon.walk_into(theta, res.lengths, start, direction, work, cwork)
        else:
            # the twin at 0, scaled back down and moved to the start vertex (an isometry)
            w, err, cmax, size, finite = polygon.walk_into(theta, res.lengths, 0j, direction, work, cwork)
            w = w / self.scale
            z = (w + start) / (1.0 + np.conj(start) * w)
            finite = bool(np.all(np.isfinite(z)))
        if not err <= _closure_tolerance(theta.size, cmax, size):
            raise BlendError(
                f"the in-between polygon at t = {t} did not close: closure error {err / self.scale:.3g} "
                f"for a perimeter of {size / self.scale:.3g}"
            )
        if not finite:
            raise BlendError(f"the in-between polygon at t = {t} could not be placed in the disc")
        if self.scale != 1.0 and np.any(z == np.roll(z, -1)):
            raise BlendError(
                f"the in-between polygon at t = {t} (perimeter {size / self.scale:.3g}) is too small to be "
                f"placed at {complex(start):.6g}: its vertices round to the same complex128 numbers"
            )
        # the twin's objective scaled back (inf where that overflows, never NaN)
        objective = float(_objective(res.correction, res.lengths))
        if self.scale != 1.0 and objective > 0.0:
            log_objective = math.log(objective) + 2.0 * math.log(self.scale)
            objective = math.exp(log_objective) if log_objective < 709.0 else float("inf")
        if better is not None and not better < 0.999 * objective:
            better = None
        return Blend(z, res.correction, objective, float(err / self.scale), res.iterations, res.branch, better,
                     _minimal(res), res.low)


def _minimal(res: closure.ClosureResult) -> bool | None:
    """:attr:`Blend.minimal` of a closed solve: the corrector's word where it gave one, else the
    dense second-order check (the last resorts' results, rare and slow anyway: it adds about 4 ms
    at n = 256 and 20 ms at n = 512 to blends of seconds)."""
    if res.minimal is not None:
        return res.minimal
    n = res.correction.size
    if n > closure._DENSE_MAX_N:
        return None
    dsum = np.roll(res.lengths, 1) + res.lengths
    return descent.is_strict_minimum(res.lengths, res.angles, 4.0 / dsum**2, res.correction)


def blend(
    source: ArrayLike,
    target: ArrayLike,
    t: float,
    method: str = "angle",
    solver: str = "sqp",
    start: str = "transport",
) -> Blend:
    """The closed in-between polygon of ``source`` and ``target`` at time ``t``.

    Parameters
    ----------
    source, target : array_like of complex, shape (n,)
        Closed polygons (first vertex not repeated), strictly inside the unit disc, with the
        same number ``n >= 3`` of vertices in correspondence (index 0 with index 0), turning
        the same way: turning numbers of opposite sign are refused; different ones of the same
        sign (1 and 2) and figure eights (turning number 0) are allowed.
    t : float
        Blend time in [0, 1]: 0 gives the source, 1 the target.
    method : {"angle", "curvature"}
        Algorithm 1 (interpolate exterior angles) or Algorithm 2 (interpolate curvatures).
    solver : {"sqp", "slsqp"}
        The fast Newton/SQP solver, or scipy's SLSQP as a slow reference.
    start : {"transport", "paper"}
        Start direction: the source's parallel-transported along the geodesic between the two
        start vertices and turned by t times its angle to the target's (default; then
        ``blend(M∘A, M∘B, t) = M∘blend(A, B, t)`` for every isometry M), or the paper's eq. 18.

    Returns
    -------
    Blend

    Raises
    ------
    ValueError
        On bad input (the message names the problem), including curves of opposite orientation.
    BlendError
        If the polygon cannot be closed.
    """
    t = validate.blend_time(t)
    solver = validate.solver(solver)
    pair = _Pair(source, target, method, start)
    if solver == "sqp":
        with SLOW_NOTICE.watch(t):
            res = closure.solve(pair.d0, pair.d1, pair.x0, pair.x1, pair.code, t, **pair.resorts)
    else:
        from core import reference

        res = reference.solve(pair.d0, pair.d1, pair.x0, pair.x1, pair.code, t)
    return pair.finish(t, res)


class Blender:
    """Blends of one source/target pair at many times, reusing invariants and continuation nodes.

    ``Blender(source, target, method).at(t)`` equals ``blend(source, target, t, method)``
    wherever both converge, whatever came before: both follow the solution branch from the
    nearer end (``t = 0`` or ``1``, where ``ε = 0``) by continuation through nodes in t that
    depend on the pair only, and solve t by one leg from a node; the Blender keeps the nodes it
    has solved, so each ``at(t)`` costs one short leg, and does the same computation as the cold
    blend (:class:`core.closure.Path`, docs/solver.md §7). Along one branch the vertices are a
    continuous function of t; :attr:`folds` lists where the blend switches branches.

    Parameters
    ----------
    source, target, method, start
        As for :func:`blend` (solver ``sqp``).
    """

    def __init__(self, source: ArrayLike, target: ArrayLike, method: str = "angle", start: str = "transport") -> None:
        self._pair = _Pair(source, target, method, start)
        p = self._pair
        self._path = closure.Path(p.d0, p.d1, p.x0, p.x1, p.code, **p.resorts)
        self._folds: tuple[float, ...] | None = None

    @property
    def method(self) -> str:
        return self._pair.method

    @property
    def folds(self) -> tuple[float, ...]:
        """The times at which the blend switches from one solution branch to the other (computed once).

        ``()`` when the branches from t = 0 and t = 1 are one branch, so that the vertices are
        continuous in t. Otherwise each listed t is where the blend jumps: ``(0.5,)`` where the
        two ends' branches both reach 1/2 but differ; ``(f,)`` where one ends at the fold f and
        the other serves the times beyond; more where neither covers a gap between their folds
        and branches seeded inside it serve it (docs/solver.md §7).
        """
        if self._folds is None:
            self._folds = self._path.folds()
        return self._folds

    def at(self, t: float) -> Blend:
        """The closed in-between polygon at time ``t`` (see :func:`blend`)."""
        t = validate.blend_time(t)
        with SLOW_NOTICE.watch(t):
            res = self._path.solve(t)
            better = None
            if res.converged and self.folds and res.branch in (0.0, 1.0):
                ok, eps, _, _ = self._path.along(1.0 - res.branch, t)
                if ok:
                    better = float(_objective(eps, res.lengths))
                    if self._pair.scale != 1.0:
                        better = better * self._pair.scale**2 if better > 0 else 0.0
        return self._pair.finish(t, res, better)

"""Closing a blend that nothing else closes by growing both curves from smaller copies.

The last resort of :class:`core.closure.Path`. Made for curves whose vertices reach more than
:data:`GROW_ABOVE` (hyperbolic) from their centre: there the walk ``P_k`` grows like
``cosh² r``, Newton's basin around a solution shrinks with it, and neither the branches from the
ends nor an SQP from ε = 0 may reach a closed polygon that exists (docs/solver.md §8). It also
serves curves of ordinary size where a gap between the ends' folds is left unfilled (§7): on
the held-out star → jagged pair of ``tiler bench core --robust`` (seed 0, n = 1564, Alg. 2) it
closes the three blends at t = 0.1–0.2 that raised, growing from half size.

The homotopy is in the curves' size. Both curves are moved so that the centre of the smallest
hyperbolic disc holding all their vertices is at 0 (an isometry: the invariants do not change;
``core.disc.enclosing_centre``) and shrunk toward it, ``z ↦ tanh(s artanh|z|) z/|z|`` (every
vertex's distance from the centre times s). At the start ``s₀`` (:attr:`Growth.start`: size
:data:`GROW_FROM` for large curves, else half size) the blend is solved by an ordinary
:class:`~core.closure.Path`; s is then raised to 1 by continuation: the invariants recomputed
from the shrunk curves at each s, a quadratic predictor through the last three solutions, and
the solver's own corrector (``core.closure._newton``, with its strict-minimum test). Where the
corrector fails from the prediction, the prediction is first pulled back onto the closed
polygons by least-norm Gauss–Newton steps on the closure conditions (backtracking on their
residual), and kept only if that moved it (ℓ1) at most half as far as the prediction moved
from the last solution, or 0.3 rad (the allowance of the branches' corrector, ``Path.BETA``
and ``core.closure._MOVE_FLOOR``). At ``s = 1`` the problem is exactly the pair's own (its
lengths and angles, not recomputed).

The solution found is a KKT point of the blend at t, not on a branch followed in t, and may be a
saddle (``Blend.branch`` is NaN, as for every last resort); :meth:`core.closure.Path.solve`
refuses it if it winds another number of times than the inputs. It depends on the pair and t
only, so a cold blend and a :class:`~core.blend.Blender` agree. It costs up to
:data:`GROW_STEPS` continuation steps (on the benchmark's large curves at n = 256: 0.5–3 s where
it closes, 0.2–13 s where it does not; 0.4 s a blend on the held-out pair above) and runs only
where everything else failed; large curves only with at most ``core.closure._DENSE_MAX_N``
vertices (the dense KKT solve is what lets the corrector converge at that size).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from core import closure, disc, polygon

__all__ = ["Growth", "GROW_ABOVE", "GROW_FROM", "GROW_HALF", "GROW_STEPS"]

#: curves whose vertices reach farther than this (hyperbolic) from their common centre are large:
#: grown from size :data:`GROW_FROM`, and only with at most ``core.closure._DENSE_MAX_N`` vertices
GROW_ABOVE = 3.0
#: the size (largest distance from the centre) of the copies that growth starts from, where
#: every blend of the benchmark's large curves closes (``tiler bench core --robust --large``)
GROW_FROM = 2.5
#: the s that curves of ordinary size start from (half their size)
GROW_HALF = 0.5
#: at most this many continuation steps in s (rejected ones included)
GROW_STEPS = 400
#: smallest step in s: growth that cannot advance by this much gives up
GROW_H_MIN = 1e-5
#: Newton iterations allowed to the corrector at each step
GROW_MAXIT = 12


def _shrunk(w: NDArray[np.complex128], s: float) -> NDArray[np.complex128]:
    """Every point's distance from 0 times s (``w`` already centred)."""
    r = np.abs(w)
    scale = np.ones_like(r)
    inside = r > 0.0
    scale[inside] = np.tanh(s * np.arctanh(r[inside])) / r[inside]
    return w * scale


class Growth:
    """The size homotopy of one blend pair (module docstring); call it with t.

    Parameters
    ----------
    z0, z1 : ndarray of complex
        The validated source and target curves.
    args : tuple
        The pair's problem as :class:`core.closure.Path` takes it: ``(d0, d1, x0, x1, method)``.
    """

    def __init__(self, z0: NDArray[np.complex128], z1: NDArray[np.complex128], args: tuple) -> None:
        self.args = args
        self._curves = (z0, z1)
        self._w0: NDArray[np.complex128] | None = None
        self._w1: NDArray[np.complex128] | None = None
        self._radius: float | None = None

    def _centred(self) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        """Both curves moved so that their enclosing centre is at 0 (computed on first use)."""
        if self._w0 is None:
            z0, z1 = self._curves
            centre = disc.enclosing_centre(np.concatenate([z0, z1]))
            self._w0, self._w1 = disc.to_origin(z0, centre), disc.to_origin(z1, centre)
        return self._w0, self._w1

    @property
    def radius(self) -> float:
        """The largest hyperbolic distance of a vertex from the centre."""
        if self._radius is None:
            far = float(max(np.max(np.abs(w)) for w in self._centred()))
            self._radius = 2.0 * math.atanh(min(far, 1.0 - 1e-16))
        return self._radius

    @property
    def useful(self) -> bool:
        """Whether growth applies: curves of ordinary size (up to :data:`GROW_ABOVE`), or larger ones
        with at most ``core.closure._DENSE_MAX_N`` vertices (the dense KKT solve)."""
        return self.radius <= GROW_ABOVE or self.args[0].size <= closure._DENSE_MAX_N

    @property
    def start(self) -> float:
        """The s growth starts from: size :data:`GROW_FROM` for curves larger than :data:`GROW_ABOVE`,
        else :data:`GROW_HALF`."""
        return GROW_FROM / self.radius if self.radius > GROW_ABOVE else GROW_HALF

    def problem(self, s: float) -> tuple:
        """``(d0, d1, x0, x1, method)`` of the two curves shrunk by s (the pair's own at s = 1)."""
        if s >= 1.0:
            return self.args
        method = self.args[4]
        out = []
        for w in self._centred():
            inv = polygon.invariants(_shrunk(w, s))
            out.append((inv.lengths, inv.angles if method == closure.ANGLE else inv.curvatures))
        return (out[0][0], out[1][0], out[0][1], out[1][1], method)

    def __call__(self, t: float) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float, int]:
        """Grow the blend at t from the copies at :attr:`start`: ``(ok, ε, λ, residual, iterations)``."""
        n = self.args[0].size
        fail = (False, np.zeros(n), np.zeros(3), math.inf, 0)
        if not self.useful:
            return fail
        s = self.start
        start = closure.Path(*self.problem(s)).solve(t)
        if not start.converged:
            return fail
        iterations = start.iterations
        points = [(s, start.correction.copy(), start.multipliers.copy())]
        h = min(0.1, 0.1 * (1.0 - s))
        steps = 0
        while s < 1.0:
            steps += 1
            if steps > GROW_STEPS or h < GROW_H_MIN:
                return (False, points[-1][1], points[-1][2], math.inf, iterations)
            s1 = min(1.0, s + h)
            e_pred, l_pred = _predict(points, s1)
            d, delta, w = closure.interpolate(*self.problem(s1), t)
            ok, e, lam, rf, its = _correct(d, delta, w, e_pred, l_pred, points[-1][1])
            iterations += its
            if ok:
                points = points[-2:] + [(s1, e, lam)]
                s = s1
                h = min(1.5 * h, 0.1)
            else:
                h *= 0.5
        return (True, points[-1][1], points[-1][2], rf, iterations)


def _predict(points: list, s: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The solution at s extrapolated through the last (up to three) solutions (Lagrange)."""
    if len(points) == 1:
        return points[0][1].copy(), points[0][2].copy()
    ss = [p[0] for p in points]
    e = np.zeros_like(points[0][1])
    lam = np.zeros_like(points[0][2])
    for i, (si, ei, li) in enumerate(points):
        c = 1.0
        for j, sj in enumerate(ss):
            if j != i:
                c *= (s - sj) / (si - sj)
        e += c * ei
        lam += c * li
    return e, lam


def _correct(d, delta, w, e_pred, l_pred, e_last) -> tuple[bool, NDArray[np.float64], NDArray[np.float64], float, int]:
    """The corrector from a prediction, pulled back onto the closed polygons first where it fails."""
    e, lam = e_pred.copy(), l_pred.copy()
    status, its, rf = closure._newton(d, delta, w, e, lam, GROW_MAXIT, False, True, math.inf, closure._LOOSE, math.inf)
    if status in (closure._OK, closure._SADDLE):
        return True, e, lam, float(rf), int(its)
    e = closure.pull_back(d, delta, w, e_pred.copy())
    lam = l_pred.copy()
    status, its2, rf = closure._newton(d, delta, w, e, lam, GROW_MAXIT, False, True, math.inf, closure._LOOSE, math.inf)
    # a pull-back that moved farther than the prediction did has left the solution being followed
    moved = float(np.sum(np.abs(e - e_pred)))
    allowed = max(closure.Path.BETA * float(np.sum(np.abs(e_pred - e_last))), closure._MOVE_FLOOR)
    ok = status in (closure._OK, closure._SADDLE) and moved <= allowed
    return ok, e, lam, float(rf), int(its + its2)

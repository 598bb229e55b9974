"""The motif per frame: in-between curves for each t, solved by core's Blender.

A :class:`BlendTrack` solves the in-between motif for each t (warm-started frame to frame) and,
where a frame cannot be closed, holds the last closed motif. The same sequence of t always gives
the same motifs. A run of frames that cannot be closed is told once, at its first frame, and a t
that failed is not solved again (a ping-pong loop comes back to it; the solve gives the same
answer whatever came before, and failures are the slowest solves).
"""

from __future__ import annotations

import warnings
from typing import Callable, Sequence

import numpy as np

__all__ = ["BlendFailure", "BlendTrack"]


class BlendFailure(RuntimeError):
    """A frame's in-between polygon could not be closed and ``strict`` was asked for."""


class BlendTrack:
    """The in-between motif for each t: one core Blender per curve of the motif network.

    Parameters
    ----------
    source_curves, target_curves : sequence of ndarray
        The motif networks at t = 0 and t = 1 (matched curve by curve, as
        :func:`tiler.animate.motifs.motif_pair` returns them).
    method : {"angle", "curvature"}
        Algorithm 1 (lengths + exterior angles) or Algorithm 2 (lengths + geodesic curvature).
    strict : bool
        Raise :class:`BlendFailure` naming t when a frame cannot be closed, instead of holding the
        last closed motif.
    warn : callable, optional
        Called with a message at the first frame of each run of frames that could not be closed
        (default: ``warnings.warn``); :meth:`summary` counts them all.

    Notes
    -----
    Each Blender keeps its last solution as the starting point of the next solve, so frames are
    solved in timeline order. Motifs are cached by t (a ping-pong loop visits every t twice), which
    keeps the result independent of whether a t was solved or looked up.
    """

    def __init__(
        self,
        source_curves: Sequence[np.ndarray],
        target_curves: Sequence[np.ndarray],
        method: str = "angle",
        *,
        strict: bool = False,
        warn: Callable[[str], None] | None = None,
        cache_size: int = 4096,
    ) -> None:
        import core

        if len(source_curves) != len(target_curves):
            raise ValueError(
                f"source and target motifs have different numbers of curves "
                f"({len(source_curves)} and {len(target_curves)})"
            )
        if not source_curves:
            raise ValueError("the motif has no curves")
        self.method = method
        self.strict = strict
        self._warn = warn or (lambda msg: warnings.warn(msg, RuntimeWarning, stacklevel=3))
        self._blend_error = core.BlendError
        self._blenders = [core.Blender(s, t, method=method) for s, t in zip(source_curves, target_curves)]
        self._cache: dict[float, list[np.ndarray]] = {}
        #: why each t (rounded) that failed could not be closed
        self._failed: dict[float, str] = {}
        #: whether the last frame asked for was one that could not be closed
        self._failing = False
        self._cache_size = cache_size
        self._last: list[np.ndarray] | None = None
        #: t of every frame that could not be closed (and showed the last closed motif instead).
        self.failures: list[float] = []
        self._folds_told = False
        self._minimal_told = False

    @property
    def folds(self) -> list[tuple[int, float]]:
        """``(curve, t)`` of every branch switch of the motif's blends (:attr:`core.Blender.folds`).

        At such a t no continuous family of smallest corrections joins the two ends, so the
        in-between jumps there (docs/solver.md §7); everywhere else it is continuous in t.
        """
        return [(k, float(f)) for k, b in enumerate(self._blenders) for f in getattr(b, "folds", ())]

    def _tell_folds(self) -> None:
        # once per track, on the first frame: a jump the user sees should never be a surprise
        self._folds_told = True
        folds = self.folds
        if folds:
            where = ", ".join(f"t = {f:.4g}" + (f" (curve {k})" if len(self._blenders) > 1 else "") for k, f in folds)
            other = "curvature" if self.method == "angle" else "angle"
            self._warn(f"the blend jumps at {where}: no continuous family of smallest corrections joins the two "
                       f"motifs there (a fold); try --method {other} or another --n")

    def _tell_not_minimal(self, t: float, blends) -> None:
        # once per track: a closed in-between that is not the smallest correction (Blend.minimal)
        if self._minimal_told or not any(getattr(r, "minimal", None) is False for r in blends):
            return
        self._minimal_told = True
        self._warn(f"t = {t:.4f}: the in-between motif is closed but not the smallest correction there (a saddle, "
                   "or a closed polygon that is not stationary: the solver's last resorts on curves of large "
                   "hyperbolic size); later frames may show more such")

    def at(self, t: float) -> list[np.ndarray]:
        """Vertices (complex arrays) of every curve of the motif at ``t``."""
        t = float(t)
        if not self._folds_told:
            self._tell_folds()
        key = round(t, 12)
        cached = self._cache.get(key)
        if cached is not None:
            self._last = cached
            self._failing = False
            return cached
        reason = self._failed.get(key)
        error = None  # (the solver's error, where this call met it; a t that failed before has none)
        if reason is None:
            try:
                blends = [b.at(t) for b in self._blenders]
                motif = [np.asarray(r.vertices) for r in blends]
                self._tell_not_minimal(t, blends)
            except self._blend_error as exc:
                error, reason = exc, str(exc)
                if len(self._failed) < self._cache_size:
                    self._failed[key] = reason
        if reason is not None:
            if self.strict:
                raise BlendFailure(f"the in-between motif at t = {t:.6g} cannot be closed ({reason})") from error
            self.failures.append(t)
            if self._last is None:
                raise BlendFailure(f"the in-between motif at t = {t:.6g} cannot be closed and no earlier frame was ({reason})") from error
            if not self._failing:
                self._warn(f"t = {t:.4f}: the in-between motif cannot be closed ({reason}); holding the last closed "
                           "motif until a frame closes again")
            self._failing = True
            return self._last
        self._failing = False
        if len(self._cache) < self._cache_size:
            self._cache[key] = motif
        self._last = motif
        return motif

    def summary(self, total: int | None = None) -> str | None:
        """One line counting the frames that could not be closed, or None if every frame closed."""
        if not self.failures:
            return None
        distinct = sorted({round(t, 9) for t in self.failures})
        shown = ", ".join(f"{t:.3f}" for t in distinct[:5]) + (", …" if len(distinct) > 5 else "")
        of = f" of {total}" if total is not None else ""
        return (
            f"{len(self.failures)}{of} frames could not be closed (t = {shown}); "
            f"they show the last closed motif (use --strict to stop instead)"
        )

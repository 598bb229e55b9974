"""Ripples: the motif's t varies across the tiling, so a morph travels through it as a wave.

Each tile gets a *phase* φ, in loops: it shows what the tile at the view centre showed φ loops
earlier, i.e. its t is ``timeline.t_at(seconds − φ · duration)``. The phase functions:

- ``ring``: ``φ = ring / wavelength``, the tile's ring (``Tiles.depth``, ring 0 under the view
  centre): a wave front per ``wavelength`` rings, travelling outward;
- ``distance``: ``φ = d / wavelength``, d the hyperbolic distance of the tile's centre from the
  view centre: circular wave fronts ``wavelength`` apart;
- ``angle``: ``φ = arms · θ / 2π``, θ the tile centre's angle about the view centre: the morph
  sweeps round like a clock hand (``arms`` of them);
- ``spiral``: ``angle`` plus ``distance``: spiral arms;
- a callable ``f(z, ring) -> φ`` (Python API): z the tiles' centres as seen (complex, the view
  applied), ring their rings, both arrays; it returns one phase per tile.

A negative wavelength runs the waves inward. The loop is solved once: K motifs at the K frame
times of the loop (:class:`tiler.render.loop_layer.MotifLoop`, K = the timeline's frames per
loop, or ``steps``), and each tile lags ``round(φ·K) mod K`` of them, computed once per set of
tiles and view; the GPU picks each tile's frame. Phases are whole loops apart modulo 1, so every
frame of the loop is exact (at the frame times) and the loop is seamless. A ripple needs a
looping timeline (``pingpong`` or ``cycle``): under ``once`` a lagging tile would not finish.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["RIPPLES", "Ripple", "as_ripple", "check", "phases", "tile_lags"]

#: Built-in phase functions (module docstring); "none" is no ripple.
RIPPLES = ("none", "ring", "distance", "angle", "spiral")


@dataclass(frozen=True)
class Ripple:
    """A phase per tile (module docstring).

    Parameters
    ----------
    kind : str or callable
        One of :data:`RIPPLES` (not "none"), or ``f(z, ring) -> phase``.
    wavelength : float
        Rings (``ring``) or hyperbolic distance (``distance``, ``spiral``) per loop of phase;
        negative: inward. Not used by ``angle``.
    arms : int
        Waves around the view centre (``angle``, ``spiral``): a whole number, so the phase is
        continuous all the way round.
    steps : int, optional
        Distinct phases of the loop (the motifs solved per loop); default: the timeline's
        frames per loop, which makes every frame exact.
    """

    kind: Any = "distance"
    wavelength: float = 4.0
    arms: int = 1
    steps: int | None = None

    def __post_init__(self) -> None:
        check(self.kind, self.wavelength, self.arms, self.steps)


def check(kind: Any, wavelength: Any, arms: Any, steps: Any = None, *, prefix: str = "") -> None:
    """ValueError naming the key for a bad ripple."""
    if not callable(kind) and kind not in RIPPLES:
        raise ValueError(f"{prefix}ripple must be one of {', '.join(RIPPLES)} (or a function f(z, ring) in Python), got {kind!r}")
    if isinstance(wavelength, bool) or not isinstance(wavelength, (int, float)) or not math.isfinite(wavelength) or wavelength == 0:
        raise ValueError(f"{prefix}ripple_wavelength must be a nonzero number (negative: inward), got {wavelength!r}")
    if isinstance(arms, bool) or not isinstance(arms, int) or arms < 1:
        raise ValueError(f"{prefix}ripple_arms must be a whole number >= 1, got {arms!r}")
    if steps is not None and (isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= 4096):
        raise ValueError(f"{prefix}ripple_steps must be a whole number in 1..4096, got {steps!r}")


def _centres(tiles: Any, view: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Each copy's tile centre as seen: the view applied to ``g(0) = b / conj(a)``."""
    from tiler.render.inputs import tile_fields

    c = getattr(tiles, "centers", None)
    if c is None:
        a, b, _, _ = tile_fields(tiles)
        c = b / np.conj(a)
    c = np.asarray(c, dtype=np.complex128)
    va, vb = view[0, 0], view[0, 1]
    return (va * c + vb) / (np.conj(vb) * c + np.conj(va))


def phases(ripple: Ripple, tiles: Any, view: Any = None) -> NDArray[np.float64]:
    """The phase of every tile, in loops (module docstring)."""
    from tiler.render.inputs import as_view

    z = _centres(tiles, as_view(view, tiles))
    ring = getattr(tiles, "depth", None)
    kind = ripple.kind
    if callable(kind):
        out = np.asarray(kind(z, None if ring is None else np.asarray(ring)), dtype=np.float64)
        if out.shape != z.shape or not np.all(np.isfinite(out)):
            raise ValueError(f"the ripple function must return one finite phase per tile ({len(z)}), got shape {out.shape}")
        return out
    if kind == "none":
        return np.zeros(len(z))
    if kind == "ring":
        if ring is None:
            raise ValueError("ripple 'ring' needs tiles that know their ring (a {p,q} tiling); use 'distance'")
        return np.asarray(ring, dtype=np.float64) / ripple.wavelength
    r = np.minimum(np.abs(z), 1.0 - 1e-16)
    dist = 2.0 * np.arctanh(r)
    turn = np.where(r > 0, np.angle(z), 0.0) / (2.0 * math.pi)
    if kind == "distance":
        return dist / ripple.wavelength
    if kind == "angle":
        return ripple.arms * turn
    return ripple.arms * turn + dist / ripple.wavelength  # spiral


def tile_lags(phase: NDArray[np.float64], steps: int) -> NDArray[np.int64]:
    """Phases (loops) as lags in steps of a loop of ``steps`` frames: ``round(φ · steps) mod steps``."""
    return np.mod(np.rint(np.asarray(phase) * steps), steps).astype(np.int64)


def as_ripple(value: Any, wavelength: float = 4.0, arms: int = 1, steps: int | None = None) -> Ripple | None:
    """A scene's ripple keys as a :class:`Ripple`, or None for no ripple."""
    if isinstance(value, Ripple):
        return value
    if value is None or (isinstance(value, str) and value == "none"):
        return None
    return Ripple(value, wavelength, arms, steps)

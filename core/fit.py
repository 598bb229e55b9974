"""Fitting a drawing into the Poincaré disc, and the radii a {p,q} tiling leaves for a motif.

A drawing (one or several curves in its own Euclidean coordinates, y up) is centred on its
bounding box's centre, scaled uniformly (aspect kept) so that it fits in the hyperbolic disc of
radius ``r`` about 0 — Euclidean radius ``tanh(r/2)`` — and then moved anywhere by a Möbius
translation, an isometry, so it stays within hyperbolic distance ``r`` of its new centre.

Radii by formula (central tile centred at 0, vertex 0 on the positive real axis, as in
:mod:`core.regular`):

- ``"tile"`` (one copy per tile): the tile's inscribed circle, ``cosh ρ = cos(π/q) / sin(π/p)``,
  centred at 0.
- ``"rotation"`` (p copies per tile): the incircle of the 1/p sector, the triangle centre–vertex 0
  –vertex 1 with angles (2π/p, π/q, π/q).
- ``"kaleidoscope"`` (2p copies): the incircle of the (2,p,q) triangle centre–vertex 0–midpoint of
  edge 0 with angles (π/p, π/q, π/2).

Inradius of a hyperbolic triangle with angles α, β, γ. In the hyperboloid model let n_a, n_b, n_c
be the unit inward normals of the sides; their Gram matrix is
``G = [[1, −cos γ, −cos β], [−cos γ, 1, −cos α], [−cos β, −cos α, 1]]``. The signed distance of a
point x to a side is ``asinh⟨x, n⟩``, so the incentre I satisfies ``⟨I, n_i⟩ = sinh r`` for all
three sides. Writing ``I = Σ c_j n_j`` gives ``G c = sinh r · 1``, and ``⟨I, I⟩ = −1`` gives
``sinh² r = −1 / (1ᵀ G⁻¹ 1) = −det G / Σ adj(G)``. With
``det G = 1 − cos²α − cos²β − cos²γ − 2 cos α cos β cos γ`` and
``Σ adj(G) − det G = 2 (1 + cos α)(1 + cos β)(1 + cos γ)``,

    tanh² r = (cos²α + cos²β + cos²γ + 2 cos α cos β cos γ − 1) / (2 (1 + cos α)(1 + cos β)(1 + cos γ)).

The incentre lies on the bisector of the angle at the tile centre O, at distance ``ℓ`` with
``sinh r = sinh ℓ · sin(θ/2)`` (right triangle O–incentre–foot on a side, θ the angle at O).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core import disc, regular
from core.resample import BOUNDARY_GAP

__all__ = [
    "fit_to_disc",
    "triangle_inradius",
    "motif_radius",
    "motif_placement",
    "SYMMETRIES",
]

Complex = NDArray[np.complex128]

SYMMETRIES = ("tile", "rotation", "kaleidoscope")


def triangle_inradius(alpha: float, beta: float, gamma: float) -> float:
    """Inradius of the hyperbolic triangle with angles α, β, γ (radians, α + β + γ < π).

    ``tanh² r = (cos²α + cos²β + cos²γ + 2 cos α cos β cos γ − 1) / (2 (1 + cos α)(1 + cos β)(1 + cos γ))``
    (derived in the module docstring).
    """
    for a in (alpha, beta, gamma):
        if not (0.0 < a < math.pi):
            raise ValueError(f"triangle angles must lie in (0, π), got {(alpha, beta, gamma)}")
    if alpha + beta + gamma >= math.pi:
        raise ValueError(f"angles {(alpha, beta, gamma)} sum to >= π: not a hyperbolic triangle")
    ca, cb, cc = math.cos(alpha), math.cos(beta), math.cos(gamma)
    num = ca * ca + cb * cb + cc * cc + 2.0 * ca * cb * cc - 1.0
    den = 2.0 * (1.0 + ca) * (1.0 + cb) * (1.0 + cc)
    return math.atanh(math.sqrt(num / den))


def motif_placement(p: int, q: int, symmetry: str = "tile") -> tuple[complex, float]:
    """Centre and hyperbolic radius of the largest disc in one fundamental region of the motif.

    Parameters
    ----------
    p, q : int
        The hyperbolic {p,q} tiling.
    symmetry : {"tile", "rotation", "kaleidoscope"}
        One copy per tile (the tile's incircle, centre 0); p copies per tile (incircle of the
        sector centre–vertex 0–vertex 1, centre on the ray at angle π/p); 2p copies (incircle of
        the triangle centre–vertex 0–edge midpoint 0, centre on the ray at angle π/(2p)).

    Returns
    -------
    centre : complex
        Incentre in the disc.
    radius : float
        Hyperbolic inradius.
    """
    p, q = regular.validate_pq(p, q)
    if symmetry == "tile":
        return 0j, regular.inradius(p, q)
    if symmetry == "rotation":
        theta = 2.0 * math.pi / p
        r = triangle_inradius(theta, math.pi / q, math.pi / q)
    elif symmetry == "kaleidoscope":
        theta = math.pi / p
        r = triangle_inradius(theta, math.pi / q, 0.5 * math.pi)
    else:
        raise ValueError(f"unknown symmetry {symmetry!r}; choose one of {', '.join(SYMMETRIES)}")
    ell = math.asinh(math.sinh(r) / math.sin(0.5 * theta))
    centre = regular.euclidean_radius(ell) * complex(math.cos(0.5 * theta), math.sin(0.5 * theta))
    return centre, r


def motif_radius(p: int, q: int, symmetry: str = "tile") -> float:
    """Hyperbolic radius available to one motif copy: see :func:`motif_placement`."""
    return motif_placement(p, q, symmetry)[1]


def fit_to_disc(
    curves: Sequence[ArrayLike] | ArrayLike,
    radius: float,
    centre: complex = 0j,
    *,
    angle: float = 0.0,
    by: str = "extent",
    label: str = "drawing",
) -> list[Complex] | Complex:
    """Scale a drawing into the hyperbolic disc of ``radius`` about ``centre``, aspect kept.

    Parameters
    ----------
    curves : array_like of complex, or a sequence of them
        The drawing's curves in its own Euclidean coordinates (y up); a single 1-D array gives a
        single array back.
    radius : float
        Hyperbolic radius the drawing must fit in (e.g. :func:`motif_radius`).
    centre : complex
        Where the bounding box's centre goes (by the Möbius translation taking 0 to it).
    angle : float
        Rotation about the centre, radians, applied before the translation.
    by : {"extent", "box"}
        ``"extent"``: the farthest point of the drawing from the box centre lands on the circle of
        ``radius``; ``"box"``: the bounding box's corners do (a little smaller).
    label : str
        How errors name the drawing.

    Raises
    ------
    ValueError
        For a non-positive radius, a drawing of zero extent, or a result touching the unit circle
        (``1 − |z| < 1e−15``: radius or centre too close to infinity for float64).
    """
    single = not isinstance(curves, (list, tuple))
    items = [np.asarray(curves if single else c, dtype=np.complex128).reshape(-1) for c in ([curves] if single else curves)]
    if not items or any(c.size == 0 for c in items):
        raise ValueError(f"{label}: nothing to fit (empty drawing or empty curve)")
    if not (math.isfinite(radius) and radius > 0):
        raise ValueError(f"{label}: fitting radius must be a positive finite number, got {radius!r}")
    if not abs(complex(centre)) < 1.0:
        raise ValueError(f"{label}: centre {complex(centre)} is not inside the unit disc")
    allz = np.concatenate(items)
    if not np.all(np.isfinite(allz)):
        raise ValueError(f"{label}: has non-finite points")
    lo = complex(allz.real.min(), allz.imag.min())
    hi = complex(allz.real.max(), allz.imag.max())
    mid = 0.5 * (lo + hi)
    if by == "extent":
        extent = float(np.max(np.abs(allz - mid)))
    elif by == "box":
        extent = 0.5 * abs(hi - lo)
    else:
        raise ValueError(f"by must be 'extent' or 'box', got {by!r}")
    if extent == 0.0:
        raise ValueError(f"{label}: degenerate drawing, all points equal")
    scale = regular.euclidean_radius(radius) / extent * complex(math.cos(angle), math.sin(angle))
    move = disc.translation(complex(centre))
    out = []
    for i, c in enumerate(items):
        z = disc.mobius(move, (c - mid) * scale)
        gap = 1.0 - np.abs(z)
        if not np.all(np.isfinite(z)) or gap.min() < BOUNDARY_GAP:
            where = label if single else f"{label}, path {i}"
            raise ValueError(
                f"{where}: touches or leaves the unit disc after fitting (radius {radius:g}, "
                f"centre {complex(centre):g}); use a smaller radius"
            )
        out.append(z)
    return out[0] if single else out

"""Regular hyperbolic {p,q} tiles: the checks and closed-form radii shared by core and tiler.

The {p,q} tiling has regular p-gons, q meeting at each vertex; it is hyperbolic exactly when
``(p − 2)(q − 2) > 4``. The central tile is centred at 0 with a vertex on the positive real axis.
"""

from __future__ import annotations

import math

__all__ = [
    "validate_pq",
    "circumradius",
    "inradius",
    "half_edge",
    "euclidean_radius",
    "vertex",
    "edge_midpoint",
]


#: Largest p or q accepted: beyond it the tile's inscribed motif lies so near the rim that float64
#: cannot close the in-between curves ({10000,3} fails where {5000,3} blends).
MAX_PQ = 4096


def validate_pq(p: int, q: int) -> tuple[int, int]:
    """Return ``(p, q)`` as ints, or raise ValueError stating the hyperbolicity condition."""
    try:
        pi, qi = int(p), int(q)
    except (TypeError, ValueError):
        raise ValueError(f"{{p,q}} must be integers, got p={p!r}, q={q!r}") from None
    if pi != p or qi != q:
        raise ValueError(f"{{p,q}} must be integers, got p={p!r}, q={q!r}")
    if pi < 3 or qi < 3 or (pi - 2) * (qi - 2) <= 4:
        raise ValueError(
            f"{{{pi},{qi}}} is not a hyperbolic tiling: need p >= 3, q >= 3 and (p - 2)(q - 2) > 4 "
            f"(here (p - 2)(q - 2) = {(pi - 2) * (qi - 2)})"
        )
    if pi > MAX_PQ or qi > MAX_PQ:
        raise ValueError(
            f"{{{pi},{qi}}}: p and q must be at most {MAX_PQ} (core.regular.MAX_PQ); larger tiles put "
            "the motif too near the rim for float64 to blend it"
        )
    return pi, qi


def circumradius(p: int, q: int) -> float:
    """Hyperbolic distance from a tile's centre to its vertices: ``cosh R = cot(π/p) cot(π/q)``."""
    p, q = validate_pq(p, q)
    return math.acosh(1.0 / (math.tan(math.pi / p) * math.tan(math.pi / q)))


def inradius(p: int, q: int) -> float:
    """Hyperbolic distance from a tile's centre to its edge midpoints: ``cosh ρ = cos(π/q) / sin(π/p)``."""
    p, q = validate_pq(p, q)
    return math.acosh(math.cos(math.pi / q) / math.sin(math.pi / p))


def half_edge(p: int, q: int) -> float:
    """Half the hyperbolic length of a tile's edge: ``cosh a = cos(π/p) / sin(π/q)``."""
    p, q = validate_pq(p, q)
    return math.acosh(math.cos(math.pi / p) / math.sin(math.pi / q))


def euclidean_radius(hyperbolic_radius: float) -> float:
    """Euclidean radius on the disc of a hyperbolic circle about 0: ``tanh(r / 2)``."""
    return math.tanh(0.5 * hyperbolic_radius)


def vertex(p: int, q: int, k: int = 0) -> complex:
    """The central tile's k-th vertex (vertex 0 on the positive real axis, counterclockwise)."""
    return euclidean_radius(circumradius(p, q)) * complex(math.cos(2 * math.pi * k / p), math.sin(2 * math.pi * k / p))


def edge_midpoint(p: int, q: int, k: int = 0) -> complex:
    """Midpoint of the central tile's edge from vertex k to vertex k + 1."""
    ang = 2 * math.pi * (k + 0.5) / p
    return euclidean_radius(inradius(p, q)) * complex(math.cos(ang), math.sin(ang))

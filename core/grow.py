"""Networks of different sizes: extra curves grow from (or shrink to) a point.

:func:`core.network.pair_curves` pairs two networks one to one. When one drawing has more closed
curves than the other, :func:`pair_networks` pairs as many as it can by the same rules
(``"order"``: the first ``min(m, n)`` curves by index; ``"nearest"``: the rectangular Hungarian
assignment of hyperboloid centroids), and leaves the others without a partner. Such a curve is
blended with :func:`point_curve`, a tiny hyperbolic circle (radius :data:`POINT_RADIUS`) about
its own centroid: it grows out of that point as t goes from the side where it is missing to the
side where it exists, and shrinks into it the other way. The tiny circle is a genuine closed
polygon with the same vertex count, so the blend is Algorithm 1 or 2 unchanged.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.disc import centroid, dist, mobius, translation

__all__ = ["POINT_RADIUS", "point_curve", "pair_networks"]

Complex = NDArray[np.complex128]

#: Hyperbolic radius of the circle a missing curve grows from (about a thousandth of a motif).
POINT_RADIUS = 1e-3


def point_curve(centre: complex, n: int, radius: float = POINT_RADIUS, phase: float = 0.0) -> Complex:
    """A counterclockwise ``n``-gon inscribed in the hyperbolic circle of ``radius`` about ``centre``.

    Parameters
    ----------
    centre : complex
        The point the curve grows from, inside the disc.
    n : int
        Vertex count (>= 3).
    radius : float
        Hyperbolic radius (> 0).
    phase : float
        Angle of vertex 0 as seen from ``centre`` (in the frame where ``centre`` is 0).
    """
    if n < 3:
        raise ValueError(f"a point curve needs n >= 3 vertices, got {n}")
    if not radius > 0:
        raise ValueError(f"a point curve needs a positive radius, got {radius!r}")
    r = np.tanh(0.5 * radius)
    w = r * np.exp(1j * (phase + 2.0 * np.pi * np.arange(n) / n))
    return mobius(translation(complex(centre)), w)


def pair_networks(
    sources: Sequence[ArrayLike], targets: Sequence[ArrayLike], pairing: str = "order"
) -> list[tuple[int | None, int | None]]:
    """Index pairs ``(i, j)`` of a network blend, ``None`` where a curve has no partner.

    Pairs with both indices come first, in source order; then the unpaired source curves (``(i,
    None)``: they shrink to a point), then the unpaired target curves (``(None, j)``: they grow).
    With equal sizes this is :func:`core.network.pair_curves`.

    Raises
    ------
    ValueError
        If either network is empty, or ``pairing`` is unknown.
    """
    from core.network import PAIRINGS

    m, n = len(sources), len(targets)
    if m == 0 or n == 0:
        raise ValueError(f"empty network: {m} source curve(s), {n} target curve(s); nothing to blend")
    if pairing == "order":
        pairs = [(i, i) for i in range(min(m, n))]
    elif pairing == "nearest":
        from scipy.optimize import linear_sum_assignment

        cs = np.array([centroid(c) for c in sources])
        ct = np.array([centroid(c) for c in targets])
        rows, cols = linear_sum_assignment(dist(cs[:, None], ct[None, :]))
        pairs = [(int(i), int(j)) for i, j in sorted(zip(rows, cols))]
    else:
        raise ValueError(f"unknown pairing {pairing!r}; choose one of {', '.join(PAIRINGS)}")
    used_s = {i for i, _ in pairs}
    used_t = {j for _, j in pairs}
    out: list[tuple[int | None, int | None]] = list(pairs)
    out += [(i, None) for i in range(m) if i not in used_s]
    out += [(None, j) for j in range(n) if j not in used_t]
    return out

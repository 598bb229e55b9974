"""Blending networks of curves (paper §6): several closed curves blended pairwise.

Two ways to pair the source curves with the target curves:

- ``"order"``: the i-th source curve with the i-th target curve (SVG document order).
- ``"nearest"``: the one-to-one pairing minimizing the total hyperbolic distance between the
  curves' centroids (Hungarian assignment, ``scipy.optimize.linear_sum_assignment``). A curve's
  centroid is the mean of its vertices on the hyperboloid model, normalized back onto it — the
  point equivariant under every isometry of the disc.

Each pair then goes through :func:`core.correspond` (common vertex count, counterclockwise,
matched start vertex) unless told the curves already correspond.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.correspond import correspond
from core.disc import centroid

__all__ = ["blend_network", "pair_curves", "centroid", "PAIRINGS"]

Complex = NDArray[np.complex128]

PAIRINGS = ("order", "nearest")


def pair_curves(sources: Sequence[ArrayLike], targets: Sequence[ArrayLike], pairing: str = "order") -> list[tuple[int, int]]:
    """Index pairs ``(i, j)``: source i blends into target j, listed in source order.

    Raises
    ------
    ValueError
        If the networks have different numbers of curves (or none), or ``pairing`` is unknown.
    """
    if len(sources) != len(targets):
        raise ValueError(
            f"networks differ in size: {len(sources)} source curve(s), {len(targets)} target curve(s); "
            "a network blend pairs curves one to one"
        )
    if len(sources) == 0:
        raise ValueError("empty networks: nothing to blend")
    if pairing == "order":
        return [(i, i) for i in range(len(sources))]
    if pairing == "nearest":
        from scipy.optimize import linear_sum_assignment

        from core.disc import dist

        cs = np.array([centroid(c) for c in sources])
        ct = np.array([centroid(c) for c in targets])
        rows, cols = linear_sum_assignment(dist(cs[:, None], ct[None, :]))
        return [(int(i), int(j)) for i, j in sorted(zip(rows, cols))]
    raise ValueError(f"unknown pairing {pairing!r}; choose one of {', '.join(PAIRINGS)}")


def blend_network(
    sources: Sequence[ArrayLike],
    targets: Sequence[ArrayLike],
    t: float,
    method: str = "angle",
    solver: str = "sqp",
    *,
    pairing: str = "order",
    n: int | None = None,
    aligned: bool = False,
) -> list:
    """Blend two networks of closed curves pairwise at time ``t``.

    Parameters
    ----------
    sources, targets : sequence of array_like of complex
        The two networks, curves inside the disc, the same number of curves in each.
    t : float
        Blend time in [0, 1].
    method, solver : str
        As for :func:`core.blend`.
    pairing : {"order", "nearest"}
        How curves are paired (module docstring).
    n : int, optional
        Vertex count of every pair after correspondence (default: each pair's larger count).
    aligned : bool
        The pairs already correspond (equal counts, matched start, same orientation): skip
        :func:`core.correspond`.

    Returns
    -------
    list of core.Blend
        One in-between polygon per pair, in source order.

    Raises
    ------
    ValueError
        Different network sizes, unknown pairing, bad curves; :class:`core.BlendError` if a pair
        cannot be closed.
    """
    from core.blend import blend

    out = []
    for i, j in pair_curves(sources, targets, pairing):
        if aligned:
            s, g = sources[i], targets[j]
        else:
            s, g = correspond(sources[i], targets[j], n)
        out.append(blend(s, g, t, method=method, solver=solver))
    return out

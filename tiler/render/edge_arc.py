"""The tiling's edges as instances of one base arc: its polyline and levels of detail.

Every edge is the same geometry: the central tile's edge 0 moved to its own frame, where its
midpoint is 0 and the arc is a diameter segment (:func:`edge_arc`). Which tile draws which edge,
and the instance map ``T · R(2πk/p) · E`` of each, come from :mod:`tiler.group.adjacency`; the
per-instance culling and level of detail of :mod:`tiler.render.lod` then see a tight bounding
circle about the edge and the width of a hyperbolic-width line at the edge's midpoint.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from tiler.group.adjacency import edge_frame
from tiler.render import lod

__all__ = ["SEGMENTS", "edge_arc", "edge_motif"]

#: Segments of the finest level of the base arc (a power of two: every level keeps both ends).
SEGMENTS = 32


@lru_cache(maxsize=32)
def _arc(p: int, q: int, samples: int) -> NDArray[np.complex128]:
    from core import disc, regular

    ea, eb, _ = edge_frame(p, q)
    z = disc.geodesic(regular.vertex(p, q, 0), regular.vertex(p, q, 1), np.arange(samples + 1) / samples)
    w = disc.mobius_rows(np.conj(ea), -eb, z)  # E⁻¹ = [[conj ea, −eb], [−conj eb, ea]]
    w.setflags(write=False)
    return w


def edge_arc(p: int, q: int, samples: int = SEGMENTS) -> NDArray[np.complex128]:
    """The base arc, an *open* polyline of ``samples + 1`` points: the central tile's edge 0 (vertex 0
    to vertex 1) in its own frame ``E⁻¹``, where it is a diameter segment centred at 0."""
    return _arc(int(p), int(q), int(samples))


def edge_motif(p: int, q: int) -> lod.Motif:
    """The base arc's levels of detail (open polylines) for :func:`tiler.render.lod.plan`."""
    return lod.Motif.from_curves([edge_arc(p, q)], closed=False)

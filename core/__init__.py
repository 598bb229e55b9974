"""Blending of hyperbolic closed curves (Ikemakhen & Ahanchaou, SGP 2021) on the Poincaré disc.

Pure numpy/scipy: no GL, window or video import anywhere in ``core``.
"""

from __future__ import annotations

from core import disc

# polygons and blending (issue 2)
from core.blend import Blend, BlendError, Blender, blend
from core.polygon import Invariants, closure_matrix, invariants, is_closed, rebuild

# curves in and out (issue 3)
from core import shapes
from core.boundary import to_infinity, translate_along
from core.correspond import correspond
from core.fit import fit_to_disc, motif_placement, motif_radius, triangle_inradius
from core.intersect import self_intersections
from core.network import blend_network
from core.resample import resample
from core.svg import load_svg

__all__ = ["disc"]
__all__ += ["blend", "Blender", "Blend", "BlendError", "invariants", "Invariants", "closure_matrix", "is_closed", "rebuild"]
__all__ += [
    "shapes", "load_svg", "resample", "correspond", "fit_to_disc", "motif_radius", "motif_placement",
    "triangle_inradius", "to_infinity", "translate_along", "self_intersections", "blend_network",
]

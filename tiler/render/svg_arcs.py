"""Geodesics of the Poincaré disc as exact SVG arc commands.

A geodesic of the disc is an arc of a circle orthogonal to the unit circle, or a diameter. Its
circle through two points A and B has its centre c on both lines ``2 Re(z conj c) = |z|² + 1``
(z = A, B: orthogonality, ``|c|² = r² + 1``, with A and B on the circle), a 2×2 linear system
whose determinant ``Im(conj A · B)`` vanishes exactly when A, B and 0 are collinear (a
diameter). The arc inside the disc is always the minor one (it subtends ``π − ∠AOB`` at c), so
the SVG ``large-arc`` flag is 0 and only the sweep direction remains to choose.

The SVG writer uses these for the tiling's edges and the disc's rim in the disc model; a model
that does not keep circles (a projection of another issue) draws the same edges as polylines.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from core.disc import compose_rows, mobius_rows
from tiler.render import edge_arc, lod

__all__ = ["STRAIGHT_SAGITTA_PX", "arc_commands", "circle_path", "edge_arc_paths", "geodesic_circles"]

#: A geodesic whose arc would bulge less than this many pixels from its chord is drawn straight
#: (``L``): a diameter, or as good as one at this image size.
STRAIGHT_SAGITTA_PX = 1e-6


def geodesic_circles(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> tuple[NDArray, NDArray, NDArray]:
    """Centres, radii and diameter flags of the geodesics' circles through ``a[i]`` and ``b[i]``.

    Returns
    -------
    centre : complex (N,), radius : float (N,)
        The circle orthogonal to the unit circle through both points (inf/nan where straight).
    straight : bool (N,)
        Where the points are collinear with 0 (the geodesic is a diameter).
    """
    a = np.asarray(a, np.complex128)
    b = np.asarray(b, np.complex128)
    det = (np.conj(a) * b).imag  # ax·by − ay·bx
    ra = 0.5 * (np.abs(a) ** 2 + 1.0)
    rb = 0.5 * (np.abs(b) ** 2 + 1.0)
    straight = det == 0.0
    d = np.where(straight, 1.0, det)
    cx = (ra * b.imag - rb * a.imag) / d
    cy = (rb * a.real - ra * b.real) / d
    centre = np.where(straight, np.nan, cx + 1j * cy)
    radius = np.sqrt(np.maximum(np.abs(centre) ** 2 - 1.0, 0.0))
    return centre, radius, straight


def _num(v: float) -> str:
    return f"{v:.6f}".rstrip("0").rstrip(".")


def arc_commands(a: NDArray[np.complex128], b: NDArray[np.complex128], radius_px: float,
                 center_px: tuple[float, float]) -> list[str]:
    """SVG path data ``M x0 y0 A r r 0 0 sweep x1 y1`` (or ``L``) of the geodesic from each
    ``a[i]`` to ``b[i]``, in image pixels (y down), to 1e-6 px."""
    centre, r, straight = geodesic_circles(a, b)
    x0, y0 = center_px[0] + radius_px * a.real, center_px[1] - radius_px * a.imag
    x1, y1 = center_px[0] + radius_px * b.real, center_px[1] - radius_px * b.imag
    chord = np.hypot(x1 - x0, y1 - y0)
    rp = radius_px * r
    with np.errstate(invalid="ignore", divide="ignore"):
        flat = straight | ~(chord * chord / (8.0 * rp) >= STRAIGHT_SAGITTA_PX)
    cxp = center_px[0] + radius_px * centre.real
    cyp = center_px[1] - radius_px * centre.imag
    # SVG's positive angle turns from +x toward +y (clockwise on screen); the minor arc from a to
    # b turns positively when (a − c) × (b − c) > 0 in image coordinates
    cross = (x0 - cxp) * (y1 - cyp) - (y0 - cyp) * (x1 - cxp)
    out = []
    for k in range(len(x0)):
        start = f"M{_num(x0[k])} {_num(y0[k])}"
        if flat[k]:
            out.append(f"{start}L{_num(x1[k])} {_num(y1[k])}")
        else:
            rk = _num(rp[k])
            out.append(f"{start}A{rk} {rk} 0 0 {int(cross[k] > 0)} {_num(x1[k])} {_num(y1[k])}")
    return out


def edge_arc_paths(p: int, q: int, ea, eb, view, options: dict, radius_px: float,
                   center_px: tuple[float, float]) -> list[tuple[int, str, float, bool]]:
    """The tiling edges (instance maps ``ea``, ``eb`` of the base arc, see
    :mod:`tiler.render.edge_arc`) as exact arcs: (instance, path data, |midpoint|, visible) for
    each edge the renderer would draw, culled by the same plan."""
    motif = edge_arc.edge_motif(p, q)
    pl = lod.plan(ea, eb, view, rho=motif.rho, perimeter=motif.perimeter, vertices=motif.nominal_counts, **options)
    sel = np.flatnonzero(pl.visible)
    if not len(sel):
        return []
    base = edge_arc.edge_arc(p, q)
    a, b = compose_rows(view[0, 0], view[0, 1], np.asarray(ea)[sel], np.asarray(eb)[sel])
    ends = mobius_rows(a[:, None], b[:, None], np.array([base[0], base[-1]])[None, :])
    mid = np.abs(b / np.conj(a))  # the base arc's midpoint is 0
    paths = arc_commands(ends[:, 0], ends[:, 1], radius_px, center_px)
    return [(int(i), d, float(m), bool(pl.lines[i])) for i, d, m in zip(sel, paths, mid)]


def circle_path(cx: float, cy: float, r: float) -> str:
    """A full circle as two exact half-circle arcs (``A``), closed."""
    return (f"M{_num(cx + r)} {_num(cy)}A{_num(r)} {_num(r)} 0 1 1 {_num(cx - r)} {_num(cy)}"
            f"A{_num(r)} {_num(r)} 0 1 1 {_num(cx + r)} {_num(cy)}Z")

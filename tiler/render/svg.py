"""The renderer's frame as a vector SVG (for print): the same tiles, levels of detail and layers.

Every tile the GPU renderer would draw becomes a ``<path>`` (its motif copy mapped in float64 on
the CPU, at the same power-of-two level of detail, culled by the same rule), filled with the same
palette colour under the renderer's rule, even–odd (``fill-rule="evenodd"``: networks with holes
and curves that cross themselves fill as on screen, see :mod:`tiler.render.fill`); then the tiling edges (one open
path per edge, each edge once, chosen as on screen by :mod:`tiler.group.adjacency`), the
outlines and the boundary circle. SVG strokes have one width per path, so each tile's outline
takes the width of its centre (``line_width · (1 − |c|²)``), each edge that of its midpoint,
and sub-pixel outlines fade out as on screen. Coordinates are image pixels, y down (the PNG's
orientation).

Edges and the rim are exact circle arcs (``A`` commands, :mod:`tiler.render.svg_arcs`), the motif
polylines at the renderer's level of detail; ``arcs=False`` draws edges as polylines as well.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from core.disc import compose_rows, mobius_rows
from numpy.typing import NDArray

from tiler.group import adjacency
from tiler.render import edge_arc, svg_arcs

from tiler.render import lod
from tiler.render import models as projection
from tiler.atomic import write_text
from tiler.render.inputs import as_curves, as_view, plan_options, tile_fields
from tiler.render.palettes import palette_colors
from tiler.render.style import Style

__all__ = ["svg_frame", "write_svg"]


def _hex(color: tuple[float, float, float, float]) -> tuple[str, float]:
    r, g, b, a = (round(255 * c) for c in color)
    return f"#{r:02x}{g:02x}{b:02x}", color[3]


def _paint(attr: str, color) -> str:
    hexc, alpha = _hex(color)
    out = f'{attr}="{hexc}"'
    if alpha < 1.0:
        out += f' {attr}-opacity="{alpha:.3g}"'
    return out


def _mapped(a, b, reflected, z: NDArray[np.complex128], view) -> NDArray[np.complex128]:
    """Points ``z`` of the central tile mapped by each tile (rows) and then the view."""
    va, vb = view[0, 0], view[0, 1]
    A, B = compose_rows(va, vb, a, b)
    zz = np.where(reflected[:, None], np.conj(z)[None, :], z[None, :])
    return mobius_rows(A[:, None], B[:, None], zz)


def _path_data(points: NDArray[np.complex128], radius: float, center: tuple[float, float], splits: list[int],
               closed: bool = True) -> str:
    x = center[0] + radius * points.real
    y = center[1] - radius * points.imag
    parts = []
    for lo, hi in zip(splits[:-1], splits[1:]):
        coords = " ".join(f"{xx:.2f} {yy:.2f}" for xx, yy in zip(x[lo:hi], y[lo:hi]))
        parts.append(f"M{coords}" + ("Z" if closed else ""))
    return "".join(parts)


def _layer_paths(motif: lod.Motif, ta, tb, refl, view, options, radius, center, closed: bool = True):
    """(instance index, path data, centre |c|, outline visible[, width scale]) for every drawn
    instance of a layer, in drawing order (``closed=False``: the motif's curves are open polylines).
    With ``options["model"]`` the points are those of the model's screen, and the fifth entry is its
    local width scale at the instance's centre; tiles centred on the hemisphere's hidden side are left out."""
    model = options.get("model")
    pl = lod.plan(ta, tb, view, rho=motif.rho, perimeter=motif.perimeter, vertices=motif.nominal_counts, **options)
    out = []
    for k in range(motif.n_levels):
        sel = np.flatnonzero(pl.level == k)
        if not len(sel):
            continue
        curves = motif.level(k)
        z = np.concatenate(curves)
        splits = list(np.cumsum([0] + [len(c) for c in curves]))
        w = _mapped(ta[sel], tb[sel], refl[sel], z, view)
        a, b = compose_rows(view[0, 0], view[0, 1], ta[sel], tb[sel])
        c0 = np.abs(b / np.conj(a))
        if model is not None:
            z0 = b / np.conj(a)
            scale, seen = projection.width_scale(z0, model), projection.front(z0, model)
            w = projection.screen(w, model)
            for j, i in enumerate(sel):
                if seen[j]:
                    out.append((int(i), _path_data(w[j], radius, center, splits, closed), float(c0[j]), bool(pl.lines[i]),
                                float(scale[j])))
            continue
        for j, i in enumerate(sel):
            out.append((int(i), _path_data(w[j], radius, center, splits, closed), float(c0[j]), bool(pl.lines[i])))
    return out


def _stroke_width(width: float, r0: float) -> tuple[float, float]:
    """Drawn width and opacity of a hyperbolic-width stroke at distance r0 from the centre (as the shader)."""
    w = width * (1 - r0) * (1 + r0)
    fade = min(w, 1.0) * float(np.clip((w - 0.25) / 0.25, 0, 1) ** 2 * (3 - 2 * np.clip((w - 0.25) / 0.25, 0, 1)))
    return max(w, 1.0), fade


def svg_frame(motifs: Any, tiles: Any, *, size: tuple[int, int], view: Any = None, style: Style | None = None,
              model: Any = None, arcs: bool = True) -> str:
    """The frame :meth:`tiler.Renderer.frame` would draw, as SVG text.

    Parameters are those of :meth:`tiler.Renderer.frame`, plus the image ``size`` (w, h) and
    ``arcs``: the tiling's edges and the disc's rim as exact circle arcs (``A`` commands, the
    disc model keeps circles); False draws the edges as polylines at the level of detail.
    """
    style = style or Style()
    model = projection.as_model(model)
    arcs = arcs and model.is_disc  # only the disc keeps the geodesics' circles as circles
    groups = getattr(tiles, "groups", None)  # motifs on several face kinds (tiler.render.uniform)
    if groups is None:
        parts = [(as_curves(motifs), tiles)]
    else:
        per = getattr(motifs, "groups", None)
        if per is None or len(per) != len(groups):
            raise ValueError(f"tiles in {len(groups)} face groups need one motif per group "
                             "(a tiler.render.uniform.MotifGroups)")
        parts = [(as_curves(m), g) for m, g in zip(per, groups)]
    view = as_view(view, tiles)
    if view.shape != (2, 2):
        raise ValueError(f"view must be a (2, 2) SU(1,1) matrix, got shape {view.shape}")
    w, h = (int(v) for v in size)
    radius, center = lod.disc_geometry((w, h), style.margin_px)
    options = plan_options((w, h), style)
    if not model.is_disc:
        options["model"] = model
    paths, colors = [], []
    for curves, part in parts:
        ta, tb, refl, cols = tile_fields(part)
        for i, *rest in _layer_paths(lod.Motif.from_curves(curves), ta, tb, refl, view, options, radius, center):
            paths.append((len(colors), *rest))
            colors.append(cols[i])

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">',
        f'<rect width="{w}" height="{h}" {_paint("fill", style.background)}/>',
        f'<circle cx="{center[0]:.2f}" cy="{center[1]:.2f}" r="{radius:.2f}" {_paint("fill", style.disc_color)}/>',
    ]
    if not model.is_disc:
        out[-1] = _model_region(model, radius, center, (w, h), style)
    if style.fill:
        out.append('<g id="fills" fill-rule="evenodd" stroke="none">')
        table = palette_colors(style.palette, int(getattr(tiles, "n_colors", 0) or 0))
        for i, d, *_ in paths:
            color = tuple(float(c) for c in table[int(colors[i]) % len(table)])
            out.append(f'<path d="{d}" {_paint("fill", color)}/>')
        out.append("</g>")
    if style.edges and style.edge_width > 0:
        if getattr(tiles, "p", None) is None or getattr(tiles, "q", None) is None:
            raise ValueError("style.edges needs tiles with p and q attributes (the {p,q} of the tiling)")
        p, q = int(tiles.p), int(tiles.q)
        eopts = dict(options, line_width=style.edge_width)
        own = getattr(tiles, "edge_groups", None)  # uniform tilings: their own edges, per length
        if own is not None:
            epaths = []
            for _, arc, ea, eb in own():
                epaths += _layer_paths(lod.Motif.from_curves([arc], closed=False), ea, eb, np.zeros(len(ea), bool),
                                       view, eopts, radius, center, closed=False)
        else:
            ta, tb, _, _ = tile_fields(tiles)
            ea, eb = adjacency.edge_maps(ta, tb, adjacency.owned_edges(tiles, ta, tb), p, q)
            if arcs:
                epaths = svg_arcs.edge_arc_paths(p, q, ea, eb, view, eopts, radius, center)
            else:
                epaths = _layer_paths(edge_arc.edge_motif(p, q), ea, eb, np.zeros(len(ea), bool), view, eopts, radius,
                                      center, closed=False)
        out.extend(_stroke_group("edges", style.edge_color, style.edge_width, epaths))
    if style.outlines and style.line_width > 0:
        out.extend(_stroke_group("outlines", style.line_color, style.line_width, paths))
    if style.boundary and style.boundary_width > 0 and not model.is_disc:
        reach = max(w, h) / radius + 1.0
        for pts, closed in projection.boundary_runs(model, reach, step=1.0 / radius):
            d = _path_data(pts, radius, center, [0, len(pts)], closed)
            out.append(f'<path d="{d}" fill="none" {_paint("stroke", style.boundary_color)} '
                       f'stroke-width="{style.boundary_width:.3g}"/>')
    elif style.boundary and style.boundary_width > 0 and arcs:
        out.append(
            f'<path id="boundary" d="{svg_arcs.circle_path(center[0], center[1], radius)}" fill="none" '
            f'{_paint("stroke", style.boundary_color)} stroke-width="{style.boundary_width:.3g}"/>'
        )
    elif style.boundary and style.boundary_width > 0:
        out.append(
            f'<circle cx="{center[0]:.2f}" cy="{center[1]:.2f}" r="{radius:.2f}" fill="none" '
            f'{_paint("stroke", style.boundary_color)} stroke-width="{style.boundary_width:.3g}"/>'
        )
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _stroke_group(group_id: str, color: Any, width: float, paths: list) -> list[str]:
    """A ``<g>`` of stroked paths, each at its metric-scaled width and faded below half a pixel."""
    lines = [f'<g id="{group_id}" fill="none" {_paint("stroke", color)} stroke-linejoin="round">']
    for _, d, r0, visible, *scale in paths:
        sw, fade = _stroke_width(width * (scale[0] if scale else 1.0), r0)
        if visible and fade > 0:
            lines.append(f'<path d="{d}" stroke-width="{sw:.6g}"' + (f' opacity="{fade:.3g}"' if fade < 1 else "") + "/>")
    lines.append("</g>")
    return lines


def write_svg(path: str | os.PathLike, motifs: Any, tiles: Any, *, size: tuple[int, int], view: Any = None, style: Style | None = None,
              model: Any = None, arcs: bool = True) -> Path:
    """Write :func:`svg_frame` to ``path`` atomically (a temporary file beside it, then a rename)."""
    return write_text(path, svg_frame(motifs, tiles, size=size, view=view, style=style, model=model, arcs=arcs))


def _model_region(model: projection.Model, radius: float, center, size, style: Style) -> str:
    """The model's image of the disc in the disc's colour (the whole image where it is unbounded)."""
    w, h = size
    poly = projection.region_polygon(model, max(w, h) / radius + 1.0)
    if poly is None:
        return f'<rect width="{w}" height="{h}" {_paint("fill", style.disc_color)}/>'
    return f'<path d="{_path_data(poly, radius, center, [0, len(poly)])}" {_paint("fill", style.disc_color)}/>'

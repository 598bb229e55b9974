"""Motif glue for the CLI and the animation: names or SVG files in, corresponding curve pairs out.

``A`` and ``B`` are each a built-in shape name (``tiler shapes``) or an SVG file. The whole drawing
(all its closed curves together, so a network keeps its layout) is fitted into the disc where one
motif copy goes:

- no tiling given (``p``, ``q``, ``symmetry`` all None): hyperbolic radius
  :data:`core.shapes.DEFAULT_RADIUS` about 0;
- otherwise ``fill`` × the incircle radius of the motif's region for ``{p,q}`` and ``symmetry``
  (:func:`core.motif_placement`: the tile for ``"tile"``, the sector centre–vertex–vertex for
  ``"rotation"``, the (2,p,q) triangle for ``"kaleidoscope"``), centred at that incircle's centre.

The curves are then paired (by order, or by nearest centroid) and every pair goes through
:func:`core.correspond` with ``n`` vertices. Where one drawing has more curves than the other,
each extra curve is paired with a tiny circle about its own centroid (:mod:`core.grow`): it grows
from that point, or shrinks into it.
"""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray

from core import correspond, fit_to_disc, load_svg, motif_placement, shapes

__all__ = ["resolve", "placement", "fitted", "motif_pair", "corresponded", "FILL"]

Complex = NDArray[np.complex128]

#: Fraction of the region's incircle radius a motif fills, leaving a margin to the region's sides.
FILL = 0.9


def resolve(spec: str, *, role: str = "motif") -> list[Complex]:
    """The drawing named by ``spec``: a built-in shape's outline or the closed curves of an SVG file.

    Raises
    ------
    ValueError
        For a name that is neither a built-in shape nor an existing file (listing the shapes),
        or any problem :func:`core.load_svg` reports (naming the file and path index).
    """
    spec = os.fspath(spec)
    if shapes.is_shape(spec):
        return shapes.outline(spec)
    if os.path.exists(spec) or spec.lower().endswith(".svg"):
        return load_svg(spec)
    raise ValueError(
        f"{role} {spec!r}: unknown shape and no such file; built-in shapes: {', '.join(shapes.names())}"
    )


def placement(p: int | None = None, q: int | None = None, symmetry: str | None = None, *, fill: float = FILL) -> tuple[complex, float]:
    """Centre and hyperbolic radius a motif is fitted into (module docstring)."""
    if p is None and q is None and symmetry is None:
        return 0j, shapes.DEFAULT_RADIUS
    from tiler.defaults import DEFAULTS

    centre, radius = motif_placement(
        DEFAULTS["p"] if p is None else p,
        DEFAULTS["q"] if q is None else q,
        DEFAULTS["symmetry"] if symmetry is None else symmetry,
    )
    return centre, fill * radius


def fitted(spec: str, *, p: int | None = None, q: int | None = None, symmetry: str | None = None, fill: float = FILL, role: str = "motif") -> list[Complex]:
    """The drawing of ``spec`` fitted into the disc for the given tiling (dense curves, not resampled)."""
    centre, radius = placement(p, q, symmetry, fill=fill)
    return fit_to_disc(resolve(spec, role=role), radius, centre, label=f"{role} {spec!r}")


def motif_pair(
    source: str,
    target: str,
    *,
    n: int,
    p: int | None = None,
    q: int | None = None,
    symmetry: str | None = None,
    pairing: str = "order",
    fill: float = FILL,
    align: str | None = None,
) -> tuple[list[Complex], list[Complex]]:
    """Source and target curves ready for :func:`core.blend`: fitted, paired and corresponded.

    Returns
    -------
    sources, targets : list of ndarray of complex, shape (n,)
        Pair k is ``(sources[k], targets[k])``: same vertex count, both counterclockwise, start
        vertices matched; listed in the source drawing's order. ``align`` is
        :func:`core.correspond`'s (default the tiler's, ``DEFAULTS["align"]``: ``"features"``).

    Raises
    ------
    ValueError
        Bad names or files, curves leaving the disc.
    """
    src = fitted(source, p=p, q=q, symmetry=symmetry, fill=fill, role="source")
    tgt = fitted(target, p=p, q=q, symmetry=symmetry, fill=fill, role="target")
    try:
        return corresponded(src, tgt, n=n, pairing=pairing, align=align)
    except ValueError as exc:
        raise ValueError(f"source {source!r} and target {target!r}: {exc}") from None


def corresponded(
    sources: list[Complex], targets: list[Complex], *, n: int, pairing: str = "order", align: str | None = None
) -> tuple[list[Complex], list[Complex]]:
    """Two fitted drawings paired curve by curve (:func:`core.grow.pair_networks`) and corresponded.

    A curve without a partner is paired with :func:`core.grow.point_curve` about its own
    centroid. Pairs are listed as :func:`core.grow.pair_networks` orders them. ``align`` is
    :func:`core.correspond`'s ("shift" or "features"; default the tiler's, ``DEFAULTS["align"]``).
    """
    from core.disc import centroid
    from core.grow import pair_networks, point_curve
    from tiler.defaults import DEFAULTS

    align = DEFAULTS["align"] if align is None else align
    out_s, out_t = [], []
    for i, j in pair_networks(sources, targets, pairing):
        a = sources[i] if i is not None else point_curve(centroid(targets[j]), n)
        b = targets[j] if j is not None else point_curve(centroid(sources[i]), n)
        s, t = correspond(a, b, n, align=align)
        out_s.append(s)
        out_t.append(t)
    return out_s, out_t

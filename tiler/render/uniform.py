"""Uniform tilings (:mod:`tiler.group.wythoff`) as renderer input: motifs on the faces of one kind,
the tiling's own edges each once.

:func:`face_instances` turns a :class:`tiler.group.wythoff.Tiling` into what
:meth:`tiler.render.renderer.Renderer.frame` draws: the maps of the faces that carry the motif,
their colours, and an ``edge_instances`` hook giving the tiling's edges as instances of one base
arc (every edge of a uniform tiling has the same length, so one arc serves them all).
:func:`fit_motif` rescales a motif made for the {p,q} tile to a face kind's inradius (distances
from the centre scaled, directions kept).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core.disc import compose_rows, geodesic, mobius_rows
from core.regular import inradius
from tiler.group.wythoff import FaceKind, Tiling

__all__ = ["FaceInstances", "face_instances", "fit_motif", "kind_inradius", "select_kind"]


def kind_inradius(kind: FaceKind) -> float:
    """Hyperbolic distance from a face's centre to its sides' midpoints (the nearest one)."""
    poly = kind.polygon
    mids = geodesic(poly, np.roll(poly, -1), 0.5)
    r = np.abs(mids)
    return float(np.min(2 * np.arctanh(r)))


def fit_motif(curves: list[NDArray[np.complex128]], p: int, q: int, kind: FaceKind) -> list[NDArray[np.complex128]]:
    """Curves fitted to the {p,q} tile, rescaled to the face kind's inradius."""
    s = kind_inradius(kind) / inradius(p, q)
    out = []
    for c in curves:
        c = np.asarray(c, dtype=np.complex128)
        r = np.abs(c)
        with np.errstate(invalid="ignore", divide="ignore"):
            scaled = np.where(r > 0, np.tanh(s * np.arctanh(np.minimum(r, 1 - 1e-15))) * c / np.where(r > 0, r, 1), 0)
        out.append(scaled)
    return out


def select_kind(t: Tiling, motif_on: str | int) -> int:
    """The index of a face kind from its index or name (``"heptagon"``, ``"14-gon"``, …)."""
    names = [k.name for k in t.kinds]
    if isinstance(motif_on, (int, np.integer)):
        if not 0 <= int(motif_on) < len(names):
            raise ValueError(f"{t.name} has face kinds 0..{len(names) - 1}, got {motif_on}")
        return int(motif_on)
    if motif_on not in names:
        raise ValueError(f"{t.name} has no face kind {motif_on!r}; its kinds: {', '.join(names)}")
    return names.index(motif_on)


@dataclass(frozen=True)
class FaceInstances:
    """Renderer input: the faces of one kind (``a``, ``b``, ``reflected``, ``colors``) and the edges."""

    a: NDArray[np.complex128]
    b: NDArray[np.complex128]
    reflected: NDArray[np.bool_]
    colors: NDArray[np.int64]
    n_colors: int
    p: int
    q: int
    view: NDArray[np.complex128]
    tiling: Tiling = field(repr=False)

    def __len__(self) -> int:
        return len(self.a)

    def edge_instances(self) -> tuple[Any, NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
        """``(key, arc, ea, eb)``: the base arc (an open polyline, a diameter segment centred at 0)
        and the first rows of the maps placing it on each edge (tiling frame)."""
        t = self.tiling
        if not math.isfinite(t.edge_length):
            raise ValueError(f"drawing the edges of {t.name} is not supported (its edges differ in length); "
                             "draw it without edges")
        e = t.edges()
        half = math.tanh(0.25 * t.edge_length)
        arc = np.linspace(-half, half, 33).astype(np.complex128)  # a geodesic through 0 is straight
        m = geodesic(e.u, e.v, 0.5)
        s = np.sqrt((1 - np.abs(m)) * (1 + np.abs(m)))
        ma, mb = 1 / s, m / s
        # direction of v seen from the midpoint
        d = mobius_rows(np.conj(ma), -mb, e.v)
        rot = np.exp(0.5j * np.angle(d))
        ea, eb = compose_rows(ma, mb, rot, np.zeros_like(rot))
        return (t.name, t.edge_length), arc, ea, eb


def face_instances(t: Tiling, motif_on: str | int = 0, colors: Any = None) -> FaceInstances:
    """The faces of kind ``motif_on`` of ``t`` (index or name) as renderer input.

    ``colors``: None (the tiling's colouring), a colouring's name (:data:`tiler.group.wythoff.COLORINGS`),
    a per-face int array (all faces of ``t``), or a function of the Tiling returning one.
    """
    if isinstance(colors, str):
        from tiler.group.wythoff import coloring

        colors = coloring(t, colors)[0] if colors != "proper" else None
    k = select_kind(t, motif_on)
    sel = np.flatnonzero(t.kind == k)
    if colors is None:  # the kind's own range of the tiling's colouring, from 0
        col = t.colors
        lo = int(col[sel].min()) if len(sel) else 0
        col = col - lo
        n = int(col[sel].max()) + 1 if len(sel) else 0
    else:
        col = np.asarray(colors(t) if callable(colors) else colors)
        if col.shape != (len(t),) or not np.issubdtype(col.dtype, np.integer):
            raise ValueError(f"colors must be one integer per face ({len(t)}), got shape {col.shape} dtype {col.dtype}")
        n = int(col.max()) + 1 if len(col) else 0
    return FaceInstances(a=t.a[sel], b=t.b[sel], reflected=t.reflected[sel], colors=np.asarray(col)[sel].astype(np.int64),
                         n_colors=n, p=t.p, q=t.q, view=t.view, tiling=t)

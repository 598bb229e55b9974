"""Uniform tilings (:mod:`tiler.group.wythoff`) as renderer input: motifs on the faces of one kind
or of every kind (each kind its own motif, fitted to its own face), the tiling's own edges each once.

:func:`face_instances` turns a :class:`tiler.group.wythoff.Tiling` into what
:meth:`tiler.render.renderer.Renderer.frame` draws: the maps of the faces that carry the motif,
their colours, and an ``edge_groups`` hook giving the tiling's edges as instances of one base
arc per edge length (every edge of a uniform tiling has the same length, so one arc serves them
all; a dual's edges come in up to three lengths).  :func:`face_groups` makes one such group per
face kind, drawn each with its own motif (:class:`MotifGroups`).
:func:`fit_motif` rescales a motif made for the {p,q} tile to a face kind's inradius (distances
from the centre scaled, directions kept).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core.disc import compose_rows, geodesic, mobius_rows
from core.regular import inradius
from tiler.group.wythoff import FaceKind, Tiling

__all__ = ["FaceGroups", "FaceInstances", "MotifGroups", "edge_groups", "face_groups", "face_instances", "fit_motif",
           "kind_inradius", "select_kind"]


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

    def edge_groups(self) -> list[tuple[Any, NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]]:
        """The tiling's edges, each once, per edge length: ``(key, arc, ea, eb)`` per length (see
        :func:`edge_groups`)."""
        return edge_groups(self.tiling)

    def edge_instances(self) -> tuple[Any, NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
        """The one group of :meth:`edge_groups` of a tiling whose edges all have one length."""
        groups = self.edge_groups()
        if len(groups) != 1:
            raise ValueError(f"the edges of {self.tiling.name} come in {len(groups)} lengths: use edge_groups()")
        return groups[0]


def edge_groups(t: Tiling) -> list[tuple[Any, NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]]:
    """``(key, arc, ea, eb)`` per edge length of ``t`` (one for a uniform tiling, up to three for a
    dual): the base arc (an open polyline, the diameter segment of that length centred at 0) and
    the first rows of the maps placing it on each edge of that length (tiling frame)."""
    e = t.edges()
    out = []
    for g in range(int(e.group.max()) + 1 if len(e) else 0):
        sel = np.flatnonzero(e.group == g)
        if len(sel) == 0:
            continue
        u, v = e.u[sel], e.v[sel]
        length = float(2 * np.arcsinh(abs(u[0] - v[0]) / np.sqrt((1 - abs(u[0]) ** 2) * (1 - abs(v[0]) ** 2))))
        half = math.tanh(0.25 * length)
        arc = np.linspace(-half, half, 33).astype(np.complex128)  # a geodesic through 0 is straight
        m = geodesic(u, v, 0.5)
        s = np.sqrt((1 - np.abs(m)) * (1 + np.abs(m)))
        ma, mb = 1 / s, m / s
        d = mobius_rows(np.conj(ma), -mb, v)  # direction of v seen from the midpoint
        rot = np.exp(0.5j * np.angle(d))
        ea, eb = compose_rows(ma, mb, rot, np.zeros_like(rot))
        out.append(((t.name, round(length, 12)), arc, ea, eb))
    return out


@dataclass(frozen=True)
class MotifGroups:
    """One motif (curves) per face group of a :class:`FaceGroups`, in the same order."""

    groups: tuple[list[NDArray[np.complex128]], ...]

    def __len__(self) -> int:
        return len(self.groups)


@dataclass(frozen=True)
class FaceGroups:
    """Renderer input for motifs on several face kinds at once: one :class:`FaceInstances` per
    kind (``groups``, in ``kinds`` order), each drawn with its own motif (a :class:`MotifGroups`);
    the tiling's edges once, for all."""

    groups: tuple[FaceInstances, ...]
    kinds: tuple[int, ...]
    tiling: Tiling = field(repr=False)

    @property
    def p(self) -> int:
        return self.tiling.p

    @property
    def q(self) -> int:
        return self.tiling.q

    @property
    def view(self) -> NDArray[np.complex128]:
        return self.tiling.view

    @property
    def n_colors(self) -> int:
        return max((g.n_colors for g in self.groups), default=0)

    def __len__(self) -> int:
        return sum(len(g) for g in self.groups)

    def edge_groups(self):
        return edge_groups(self.tiling)

    def fit(self, curves: list[NDArray[np.complex128]] | None = None, per_kind: dict | None = None) -> MotifGroups:
        """The motif of each group: ``per_kind[name]`` (curves fitted to the {p,q} tile) where
        given, else ``curves``; each rescaled to its kind's inradius (:func:`fit_motif`)."""
        t = self.tiling
        out = []
        for k in self.kinds:
            kd = t.kinds[k]
            src = (per_kind or {}).get(kd.name, curves)
            if src is None:
                raise ValueError(f"no motif for the {kd.name}s of {t.name}")
            out.append(fit_motif(src, t.p, t.q, kd))
        return MotifGroups(tuple(out))


def face_instances(t: Tiling, motif_on: str | int = 0, colors: Any = None) -> FaceInstances | FaceGroups:
    """The faces of kind ``motif_on`` of ``t`` (index or name) as renderer input; ``"all"``: every
    kind, each its own group (:func:`face_groups`).

    ``colors``: None (the tiling's colouring), a colouring's name (:data:`tiler.group.wythoff.COLORINGS`),
    a per-face int array (all faces of ``t``), or a function of the Tiling returning one.
    """
    if isinstance(colors, str):
        from tiler.group.wythoff import coloring

        colors = coloring(t, colors)[0] if colors != "proper" else None
    if isinstance(motif_on, str) and motif_on == "all":
        return face_groups(t, range(len(t.kinds)), colors)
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


def face_groups(t: Tiling, kinds: Any, colors: Any = None) -> FaceGroups:
    """The faces of each of ``kinds`` (indices or names) of ``t``, one group per kind, as renderer
    input for a motif per kind (:meth:`FaceGroups.fit`).  Colours as :func:`face_instances`; by
    default each kind's range follows the previous kind's."""
    ks = tuple(dict.fromkeys(select_kind(t, k) for k in kinds))
    if not ks:
        raise ValueError(f"no face kinds given for {t.name}")
    groups = [face_instances(t, k, colors) for k in ks]
    if colors is None:  # the kinds' ranges one after another, so that neighbours of two kinds differ too
        off = 0
        for i, g in enumerate(groups):
            groups[i] = dataclasses.replace(g, colors=g.colors + off)
            off += g.n_colors
        groups = [dataclasses.replace(g, n_colors=off) for g in groups]
    return FaceGroups(groups=tuple(groups), kinds=ks, tiling=t)

"""The vertices and edges of a {p,q} tiling, each once, ring by ring: a cached sector program.

The faces of a uniform tiling sit at three kinds of points of the (2, p, q) triangle group: the
{p,q} tiles' centres, their vertices and their edges' midpoints (:mod:`tiler.group.wythoff`).
The tiles come from the ring program of :mod:`tiler.group.rings`; this module gives the other two
the same shape.  A vertex or edge is *born* in the first ring one of whose tiles it belongs to
(ring r's vertices and edges are those of ring r's tiles that no tile of ring r − 1 has: a ring
r tile shares none with ring r − 2 or earlier).  Like the tiles, the anchors born in a ring are
p-fold symmetric, so only sector 0 is kept: each candidate (tile · R(2πk/p) · frame, for the
sector-0 tiles of the ring and their p sides or vertices) is rotated into the sector of angles
[0, 2π/p) and the copies of one point are dropped, once per {p,q} and ring; a request only
rotates the sector into the p sectors and composes with the tile under the view centre, as
:func:`tiler.group.tiles.tiles` does for the tiles.  Ring 0 (the central tile's p vertices and
edges) is kept whole.

Each anchor keeps the tile that made it (its *owner*: index in the sector-0 arrays of its ring,
and the sector shift of its normalising rotation), so that a ring cut to its nearest tiles
(``max_tiles``) keeps exactly the anchors of the tiles kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from core.disc import compose_rows
from core.regular import half_edge
from tiler.group.rings import Program, program

__all__ = ["AnchorProgram", "AnchorRing", "anchor_program", "first_copies"]

@dataclass(frozen=True)
class AnchorRing:
    """Anchors born in one ring: sector 0 (ring 0: all of them).

    ``a``, ``b``: first rows of ``tile · R(2πk/p) · frame``; ``c``: their centres ``g(0)``;
    ``owner``: index of the making tile in its ring's sector-0 arrays; ``shift``: the anchor in
    sector s belongs to that tile's copy in sector ``(s + shift) % p``.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    owner: np.ndarray
    shift: np.ndarray

    @property
    def m(self) -> int:
        return len(self.a)


def first_copies(X: np.ndarray, spacing: float) -> np.ndarray:
    """Mask of the first copy of each point (in order), given in the hyperboloid's horizontal
    coordinates ``X`` (``2z / (1 − |z|²)``, or ``2ab`` for the point ``g(0)`` of the map with
    first row ``(a, b)``, which keeps full precision near the rim), distinct points being at least
    ``spacing`` apart (hyperbolic) and copies within ``spacing / 8``.

    Euclidean distances in ``X`` are never shorter than hyperbolic ones.  Four grids of cell
    ``spacing / 2``, shifted by half a cell in x, y or both: two copies share a cell of at least
    one grid, and a cell holds one point's copies only; a point is a first copy if no earlier
    index shares any of its cells.
    """
    n = len(X)
    keep = np.ones(n, bool)
    if n < 2:
        return keep
    h = 0.5 * spacing
    idx = np.arange(n)
    for sx, sy in ((0.0, 0.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)):
        ix = np.floor(X.real / h + sx).astype(np.int64)
        iy = np.floor(X.imag / h + sy).astype(np.int64)
        key = ix * np.int64(1 << 31) + iy  # |X| / h stays far below 2**30 for any tiling MAX_GENERATED allows
        order = np.lexsort((idx, key))
        sk = key[order]
        first = np.ones(n, bool)
        first[1:] = sk[1:] != sk[:-1]
        lead = np.maximum.accumulate(np.where(first, np.arange(n), 0))  # each sorted run's first row
        mins = order[lead]
        keep &= mins[np.argsort(order)] == idx
    return keep


class AnchorProgram:
    """Sector-0 anchors (vertices or edges of {p,q}) ring by ring, built on demand and kept."""

    def __init__(self, p: int, q: int, frame: tuple[complex, complex], spacing: float, sides: int) -> None:
        self.p, self.q = p, q
        self.frame = frame
        self.spacing = spacing
        self.prog: Program = program(p, q)
        # R(2πk/p) · frame, k = 0 .. p − 1 (the central tile's anchors)
        rot = np.exp(1j * np.pi * np.arange(sides) / p)
        self.fa, self.fb = compose_rows(rot, 0j, frame[0], frame[1])
        self.rot = np.exp(1j * np.pi * np.arange(p) / p)  # a of R(2πk/p)
        self.rot2 = self.rot * self.rot
        self.tiles = sides == 1  # the tiles themselves (ring 0: the central tile alone)
        self.rings: list[AnchorRing] = []
        self.totals: list[int] = []  # anchors in rings 0..r, all sectors
        self._owner_index: dict[int, np.ndarray] = {}

    def _add(self, ring: AnchorRing) -> None:
        self.rings.append(ring)
        n = ring.m if not self.rings[:-1] else self.p * ring.m
        self.totals.append((self.totals[-1] if self.totals else 0) + n)

    def owner_index(self, r: int) -> np.ndarray:
        """(p · m,) flat index into ring r's (p, m_tiles) tile mask of each anchor's owner, sector
        by sector (kept: a view-independent table)."""
        idx = self._owner_index.get(r)
        if idx is None:
            rg = self.ring(r)
            sec = (np.arange(self.p)[:, None] + rg.shift[None, :]) % self.p
            idx = self._owner_index[r] = (sec * self.prog.ring(r).m + rg.owner[None, :]).ravel()
        return idx

    def ring(self, r: int) -> AnchorRing:
        while len(self.rings) <= r:
            self._extend()
        return self.rings[r]

    def _extend(self) -> None:
        p = self.p
        k = len(self.rings)
        if self.tiles:  # the ring program's own tiles, with their centres kept
            tr = self.prog.ring(k)
            owner = np.arange(tr.m)
            self._add(AnchorRing(tr.a, tr.b, tr.b / np.conj(tr.a), owner, np.zeros(tr.m, np.int64)))
            return
        if k == 0:
            a, b = self.fa, self.fb
            c = b / np.conj(a)
            z = np.zeros(len(a), np.int64)
            self._add(AnchorRing(a, b, c, z, z))
            return
        tr = self.prog.ring(k)
        m, s = tr.m, len(self.fa)
        a, b = compose_rows(tr.a[:, None], tr.b[:, None], self.fa[None, :], self.fb[None, :])
        a, b = a.ravel(), b.ravel()
        c = b / np.conj(a)
        owner = np.repeat(np.arange(m), s)
        # into sector 0: rotate by −2πj/p, j the sector of the centre's angle
        sector = 2 * math.pi / p
        j = np.floor(np.mod(np.angle(c) + 1e-9, 2 * math.pi) / sector).astype(np.int64) % p
        e = np.exp(-1j * np.pi * j / p)
        a, b, c = a * e, b * e, c * e * e
        shift = (-j) % p  # the anchor in sector s is made by the tile's copy in sector s − j
        prev = self.rings[k - 1]
        X = np.concatenate([2 * prev.a * prev.b, 2 * a * b])
        keep = first_copies(X, self.spacing)[len(prev.c):]
        self._add(AnchorRing(a[keep], b[keep], c[keep], owner[keep], shift[keep]))


_PROGRAMS: dict[tuple[str, int, int], AnchorProgram] = {}


def anchor_program(kind: str, p: int, q: int, frame: tuple[complex, complex] = (1 + 0j, 0j)) -> AnchorProgram:
    """The cached program of the {p,q} tiles (``kind="P"``: the ring program's own, in the same
    order as :func:`tiler.group.tiles.tiles`), vertices (``"Q"``) or edges (``"E"``) in the given
    local frame (``frame``: first row of the map from the anchor's frame to the central tile's
    vertex 0 or edge (0, 1))."""
    key = (kind, p, q)
    prog = _PROGRAMS.get(key)
    if prog is None:
        he = half_edge(p, q)
        if kind == "P":
            prog = _PROGRAMS[key] = AnchorProgram(p, q, (1 + 0j, 0j), 1.0, 1)
            return prog
        if kind == "Q":
            spacing = 2 * he  # vertices: one edge apart
        else:  # edge midpoints: two edges at a vertex, by the law of cosines
            ch = math.cosh(he) ** 2 - math.sinh(he) ** 2 * math.cos(2 * math.pi / q)
            spacing = math.acosh(ch)
        prog = _PROGRAMS[key] = AnchorProgram(p, q, frame, spacing, p)
    return prog


def layout(prog: AnchorProgram, n_rings: int, cut: np.ndarray | None = None) -> tuple[list, list, list[int]]:
    """The rings, last-ring mask and per-ring counts of :func:`assemble` (``cut``: the (p, m) mask
    of the last ring's tiles kept, :func:`tiler.group.tiles._nearest_in_ring`; an anchor is kept
    where the tile owning it is)."""
    p = prog.p
    rings = [prog.ring(r) for r in range(n_rings)]
    masks: list = [None] * n_rings
    sizes = [rings[0].m if n_rings else 0] + [p * rg.m for rg in rings[1:]]
    if cut is not None and n_rings > 1:
        flat = cut.ravel()
        if not prog.tiles:  # the owner tile of each anchor of each sector, as a flat index
            flat = flat[prog.owner_index(n_rings - 1)]
        masks[-1] = flat
        sizes[-1] = int(np.count_nonzero(flat))
    return rings, masks, sizes


def assemble_into(prog: AnchorProgram, plan: tuple, a: np.ndarray, b: np.ndarray, c: np.ndarray, dep: np.ndarray) -> None:
    """Write every sector of the planned rings (:func:`layout`) into ``a, b, c, dep`` (their length
    is the plan's total)."""
    p = prog.p
    e = prog.rot[:, None]
    e2 = prog.rot2[:, None]
    off = 0
    for r, (rg, mask, n) in enumerate(zip(*plan)):
        if r == 0:
            a[:n], b[:n], c[:n] = rg.a, rg.b, rg.c
        elif mask is not None:
            tmp = np.empty((p, rg.m), complex)
            for rot, src, dst in ((e, rg.a, a), (e, rg.b, b), (e2, rg.c, c)):
                np.multiply(rot, src[None, :], out=tmp)
                np.compress(mask, tmp.ravel(), out=dst[off:off + n])
        else:
            np.multiply(e, rg.a[None, :], out=a[off:off + n].reshape(p, -1))
            np.multiply(e, rg.b[None, :], out=b[off:off + n].reshape(p, -1))
            np.multiply(e2, rg.c[None, :], out=c[off:off + n].reshape(p, -1))
        dep[off:off + n] = r
        off += n


def assemble(prog: AnchorProgram, n_rings: int, cut: np.ndarray | None = None):
    """Every sector of the anchors born in rings ``0 .. n_rings − 1`` (the last one cut by ``cut``,
    see :func:`layout`): ``a, b, centres, ring`` (without the view's tile)."""
    plan = layout(prog, n_rings, cut)
    total = sum(plan[2])
    a, b, c = np.empty(total, complex), np.empty(total, complex), np.empty(total, complex)
    dep = np.empty(total, np.int32)
    assemble_into(prog, plan, a, b, c, dep)
    return a, b, c, dep

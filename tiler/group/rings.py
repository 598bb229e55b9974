"""The ring program of a {p,q} tiling: which tile of ring r − 1 and which generator step give each
tile of ring r, computed once per {p,q} and extended on demand.

Ring 0 is the central tile (the regular p-gon centred at 0 with vertex 0 on the positive real axis);
ring n + 1 is every tile sharing a vertex with rings 0..n (the "vertex layers" hypertiling also
uses).  The boundary of rings 0..n is a counterclockwise cycle of vertices, each with the number
``c`` of tiles already placed around it and the tile holding the incoming boundary edge.  The
``q − c`` missing tiles around a vertex are that tile times powers of the rotation about the
vertex; runs of vertices with ``q − c = 1`` share one tile.  Every tile of the next ring comes out
exactly once, so no deduplication is needed.  The boundaries are p-fold symmetric, so only one
sector (1/p of each ring) is built; sector k is R(2πk/p) times sector 0.

The program (parent index, step index, colour point) is like the automaton of an automatic group:
it does not depend on the view, so it is cached, and so are the sector-0 matrices it gives (one
complex 2×2 product per tile, parent · step, made while the ring is built); a view only multiplies
them on the left.

Rotation convention: a tile's matrix maps the central tile's vertex 0 to the tile's *attaching
vertex*: of the tile's vertices shared with earlier rings (a run of consecutive ones), the last
one counterclockwise as seen from ring 0, i.e. the one right after a new vertex (vertex p − 1)
going counterclockwise about the tile.  Vertex k then goes to the tile's k-th vertex
counterclockwise about the tile from there, so a motif's vertex-0 side always faces the ring's
centre.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from core.disc import compose_rows
from core.regular import circumradius, half_edge, inradius, validate_pq
from tiler.group.coloring import mod_mul, quotient

__all__ = ["Generators", "generators", "Ring", "Program", "program"]

#: Refuse requests that would generate more tiles than this (pass max_tiles to bound the work).
MAX_GENERATED = 30_000_000


class TooManyTiles(ValueError):
    """A request for more than :data:`MAX_GENERATED` tiles, refused before they are built.

    A ValueError, so callers that report bad input keep working; front ends (the animation, the
    command line) catch this one to name their own knob (an image size) instead of the library's.
    """


@dataclass(frozen=True)
class Generators:
    """Fixed matrices of the {p,q} group (as ``(a, b)`` pairs) and their images in the colouring quotient.

    ``rot[k]``: ``a`` of R(2πk/p) (rotation about 0); ``rot2[k] = rot[k]²``, its action on points.
    ``pivot``: rotation about vertex 0 by 2π/q, in the direction taking vertex 1 to vertex p − 1
    (then R(2π/p)·pivot is the half-turn about the midpoint of edge (0, 1)).
    ``step_a[s, j], step_b[s, j]``: R(2πs/p)·pivot^j for j = 0 .. q − 1; ``step_phi[s, j]``: its
    image X^s Y^j in the colouring quotient (4 ints mod ℓ; built on first access, since finding the
    quotient is a search that tiles without colours never need).  ``vertices``: the central tile's;
    ``R``, ``rho``, ``half``: circumradius, inradius, half edge length (hyperbolic).
    """

    p: int
    q: int
    rot: np.ndarray
    rot2: np.ndarray
    pivot: tuple[complex, complex]
    step_a: np.ndarray
    step_b: np.ndarray
    vertices: np.ndarray
    R: float
    rho: float
    half: float

    @cached_property
    def step_phi(self) -> np.ndarray:
        """(p, q, 4) int64: X^s Y^j in the colouring quotient."""
        Q = quotient(self.p, self.q)
        ell = Q.prime
        powX = [(1, 0, 0, 1)]
        for _ in range(self.p - 1):
            powX.append(mod_mul(powX[-1], Q.X, ell))
        powY = [(1, 0, 0, 1)]
        for _ in range(self.q - 1):
            powY.append(mod_mul(powY[-1], Q.Y, ell))
        return np.array([[mod_mul(x, y, ell) for y in powY] for x in powX], dtype=np.int64)

    @cached_property
    def step_flat(self) -> tuple[np.ndarray, np.ndarray]:
        """``step_a``, ``step_b`` flattened (index ``s·q + j``)."""
        return self.step_a.ravel(), self.step_b.ravel()


_GEN_CACHE: dict[tuple[int, int], Generators] = {}


def generators(p: int, q: int) -> Generators:
    """The {p,q} generator tables (validated, cached)."""
    p, q = validate_pq(p, q)
    g = _GEN_CACHE.get((p, q))
    if g is not None:
        return g
    R, rho, half = circumradius(p, q), inradius(p, q), half_edge(p, q)
    r = math.tanh(0.5 * R)
    vertices = r * np.exp(2j * np.pi * np.arange(p) / p)
    rot = np.exp(1j * np.pi * np.arange(p) / p)  # a of R(2πk/p); b = 0
    # rotation about vertex 0 (real, = r): T_r R(θ) T_r⁻¹, T_r = (1/√(1−r²)) [[1, r], [r, 1]]
    s = 1.0 / math.sqrt((1 - r) * (1 + r))
    best = None
    for sign in (1, -1):
        e = cmath.exp(0.5j * sign * 2 * math.pi / q)
        # T R T⁻¹ first row: a = s²(e − r² conj e), b = s² r (conj e − e)
        a = s * s * (e - r * r * e.conjugate())
        b = s * s * r * (e.conjugate() - e)
        img = (a * vertices[1] + b) / (b.conjugate() * vertices[1] + a.conjugate())
        err = abs(img - vertices[-1])
        if best is None or err < best[0]:
            best = (err, sign, a, b)
    _, sign, pa, pb = best
    # powers pivot^j, j = 0..q-1, in closed form: rotation by 2πj/q about vertex 0
    e = np.exp(0.5j * sign * 2 * np.pi * np.arange(q) / q)
    pja = s * s * (e - r * r * np.conj(e))
    pjb = s * s * r * (np.conj(e) - e)
    step_a = rot[:, None] * pja[None, :]
    step_b = rot[:, None] * pjb[None, :]
    g = Generators(p, q, rot, rot * rot, (pa, pb), step_a, step_b, vertices, R, rho, half)
    _GEN_CACHE[(p, q)] = g
    return g


def _phi_mul(f, step, ell):
    """Products of mod-ℓ matrices stored as (n, 4) int arrays."""
    out = np.matmul(f.reshape(-1, 2, 2), step.reshape(-1, 2, 2)).reshape(-1, 4)
    return np.remainder(out, ell, out=out)




# --------------------------------------------------------------------------------------------
# the ring program


@dataclass(frozen=True)
class Ring:
    """Sector 0 of ring r ≥ 1 (``m`` tiles) and the boundary of rings 0..r after it.

    ``parent``: index of each tile's parent in sector 0 of ring r − 1; ``step``: flat index
    ``s·q + j`` into the generator tables (tile = parent · R(2πs/p) · pivot^j); ``a``, ``b``:
    the tile's matrix (first row).  ``btile``, ``bvert``: boundary vertex i of the new boundary is vertex
    ``bvert[i]`` of tile ``btile[i]`` (indices into this ring's sector).  The colour points are
    kept apart (:meth:`Program.points`): the geometry never needs the colouring quotient.
    """

    parent: np.ndarray
    step: np.ndarray
    a: np.ndarray
    b: np.ndarray
    btile: np.ndarray
    bvert: np.ndarray

    @property
    def m(self) -> int:
        return len(self.parent)


class Program:
    """The cached ring program of one {p,q}; ``rings[0]`` is the central tile (a pseudo-ring).

    Rings are built on demand (:meth:`ring`), their colour points separately on demand
    (:meth:`points`), so a first call pays only for the rings, and the colouring, it uses.
    """

    def __init__(self, g: Generators) -> None:
        self.g = g
        z = np.zeros(1, dtype=np.intp)
        self.rings: list[Ring] = [
            Ring(parent=z, step=z, a=np.ones(1, complex), b=np.zeros(1, complex), btile=z, bvert=z)
        ]
        self._Bc = np.ones(1, dtype=np.int64)  # tiles placed around each vertex of the last boundary
        self.totals = [1]  # tiles in rings 0..r (all sectors)
        self.inner = math.tanh(0.5 * g.rho)  # |z| below this: inside the central tile
        self._points: list[np.ndarray] = []  # colour points of rings 0 .. len − 1
        self._phi: np.ndarray | None = None  # colour-quotient images of the last ring in _points
        self._tables: dict = {}
        self._orders: dict[int, np.ndarray] = {}

    @cached_property
    def _perm_X(self) -> np.ndarray:
        """(p, ℓ + 1): point ↦ X^k·point."""
        Q = quotient(self.g.p, self.g.q)
        perm = [np.arange(Q.prime + 1)]
        X = Q.permutation(Q.X)
        for _ in range(self.g.p - 1):
            perm.append(X[perm[-1]])
        return np.array(perm)

    def color_table(self, lead: tuple[int, int, int, int]) -> np.ndarray:
        """(p, ℓ + 1) table: colour of the tile lead · R(2πk/p) · g for a sector-0 tile with point φ(g)·∞."""
        t = self._tables.get(lead)
        if t is None:
            Q = quotient(self.g.p, self.g.q)
            t = Q.color_of[Q.permutation(lead)[self._perm_X]]
            if len(self._tables) > 256:
                self._tables.clear()
            self._tables[lead] = t
        return t

    def points(self, r: int) -> np.ndarray:
        """Colour points ``φ(tile)·∞`` of ring r's sector-0 tiles (index ℓ = ∞)."""
        pts = self._points
        if len(pts) <= r:
            self.ring(r)
            Q = quotient(self.g.p, self.g.q)
            ell = Q.prime
            if not pts:
                pts.append(np.array([ell]))
                self._phi = np.array([[1, 0, 0, 1]], dtype=np.int64)
            sp = self.g.step_phi.reshape(-1, 4)
            phi = self._phi
            for k in range(len(pts), r + 1):
                ring = self.rings[k]
                # φ(tile) = φ(parent) · φ(step)
                phi = _phi_mul(phi[ring.parent], sp[ring.step], ell)
                pts.append(Q.points(phi[:, 0], phi[:, 2]))
            self._phi = phi
        return pts[r]

    def nearest(self, r: int, k: int) -> np.ndarray:
        """Indices of the k sector-0 tiles of ring r nearest the centre 0, nearest first (ties by index).

        View-independent, so kept (the longest prefix asked for so far, a prefix of one total order).
        Small rings sort in Python: numpy's sorting functions cost ~0.1 ms on their first use in a process.
        """
        order = self._orders.get(r)
        if order is None or len(order) < k:
            ring = self.ring(r)
            d = np.abs(ring.b / np.conj(ring.a))
            if ring.m <= 256:
                dl = d.tolist()
                order = np.array(sorted(range(ring.m), key=dl.__getitem__), dtype=np.intp)  # stable: ties by index
            else:
                order = nearest_k(d, k)
            self._orders[r] = order
        return order[:k]

    def extend(self) -> Ring:
        """Build the next ring's sector from the last boundary."""
        g = self.g
        p, q = g.p, g.q
        last = self.rings[-1]
        Bt, Bs, Bc = last.btile, last.bvert, self._Bc
        key = np.flatnonzero(Bc <= q - 2)  # vertices missing two or more tiles
        if len(key) == 0:  # pragma: no cover - impossible for hyperbolic {p,q}
            raise RuntimeError("degenerate ring boundary")
        # run: distance from the previous key vertex, cyclically (np.diff's wrappers cost more
        # than the subtraction at these sizes)
        run = np.empty_like(key)
        run[0] = key[0] - key[-1] + len(Bc)
        np.subtract(key[1:], key[:-1], out=run[1:])
        per = (q - 1) - Bc[key]  # new tiles at the key vertex: q − count − 1
        ends = np.cumsum(per)
        m = int(ends[-1])
        if self.totals[-1] + p * m > MAX_GENERATED:
            raise TooManyTiles(
                f"this request would generate more than {MAX_GENERATED:,} tiles; ask for fewer "
                "(a smaller max_tiles or radius, or a larger min_size)"
            )
        start = ends - per
        if m == len(key):  # one tile per key vertex (always for q = 3)
            src, jj = key, np.ones(m, dtype=np.int64)
        else:
            src = np.repeat(key, per)
            jj = np.arange(1, m + 1) - np.repeat(start, per)  # 1 .. n_out − 1
        kk = np.zeros(m, dtype=np.int64)
        kk[start] = run  # edges shared with the previous ring (vertex tiles share none)
        step = Bs[src] * q + jj
        # next boundary: tile t emits its new vertices k+2 .. p−1 (p − k − 2 of them)
        emit = (p - 2) - kk  # never negative for hyperbolic {p,q} (np.repeat would refuse it)
        eend = np.cumsum(emit)
        nB = int(eend[-1])
        tsrc = np.repeat(np.arange(m), emit)
        # vertex index within the tile: position in its emission run + k + 2 = position − end + p
        bvert = np.arange(p, nB + p) - eend[tsrc]
        Bc = np.ones(nB, dtype=np.int64)
        # the last new vertex (p − 1) of an emitting tile is shared with the following tiles whose
        # only new vertex it is, and with the next emitting tile
        emitters = np.flatnonzero(emit)
        gap = np.empty_like(emitters)
        gap[-1] = emitters[0] + m - emitters[-1] + 1
        np.subtract(emitters[1:], emitters[:-1] - 1, out=gap[:-1])
        Bc[eend[emitters] - 1] = gap
        fa, fb = g.step_flat
        sa, sb = fa[step], fb[step]
        parent = Bt[src]
        Ia, Ib = last.a[parent], last.b[parent]
        ra, rb = compose_rows(Ia, Ib, sa, sb)
        ring = Ring(parent=parent, step=step, a=ra, b=rb, btile=tsrc, bvert=bvert)
        self._Bc = Bc
        self.rings.append(ring)
        self.totals.append(self.totals[-1] + p * m)
        return ring

    def ring(self, r: int) -> Ring:
        while len(self.rings) <= r:
            self.extend()
        return self.rings[r]


def nearest_k(d: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k smallest values of d, ties by index, in (d, index) order."""
    if k >= len(d):
        return np.lexsort((np.arange(len(d)), d))
    thr = np.partition(d, k - 1)[k - 1]
    cand = np.flatnonzero(d <= thr)
    return cand[np.lexsort((cand, d[cand]))[:k]]


_PROGRAMS: dict[tuple[int, int], Program] = {}


def program(p: int, q: int) -> Program:
    """The cached ring program of {p,q}."""
    g = generators(p, q)
    prog = _PROGRAMS.get((g.p, g.q))
    if prog is None:
        prog = _PROGRAMS[(g.p, g.q)] = Program(g)
    return prog

"""Uniform tilings by Wythoff's construction on the (2, p, q) triangle group, and their duals.

The fundamental triangle of the {p,q} tiling has its vertices at ``P = 0`` (the central tile's
centre, angle π/p), ``Q`` (the central tile's vertex 0 on the positive real axis, angle π/q) and
``E`` (the midpoint of edge (0, 1), right angle).  Its sides are three mirrors: ``m_E`` (the line
P–Q, the real axis), ``m_Q`` (the line P–E) and ``m_P`` (the line Q–E, the tile's edge).  A
*Wythoff point* ``w`` in the triangle is placed by which mirrors it lies on, at equal distances
from the others (so every edge of the tiling has the same length):

=========  ===================  ====================================
form       w                    faces (at P, at Q, at E)
=========  ===================  ====================================
{p,q}      Q                    p-gons
t{p,q}     on m_P               2p-gons, q-gons
r{p,q}     E                    p-gons, q-gons
rr{p,q}    on m_E               p-gons, q-gons, squares
tr{p,q}    inside               2p-gons, 2q-gons, squares
sr{p,q}    inside (snub)        p-gons, q-gons, snub triangles
=========  ===================  ====================================

``t{q,p}`` (= ``2t{p,q}``) and ``{q,p}`` are the same forms read in the (2, q, p) frame.  Every
face is centred at a P, Q or E point of the triangle group (the snub's triangles at the images of
one point under the rotation group), so the faces come from three kinds of *anchors*, all from
the vectorized {p,q} machinery: the {p,q} tiles (P), and the {p,q} vertices (Q) and edges (E),
each once, from the cached sector program of :mod:`tiler.group.anchors`.  A
face's map is its anchor's map times a fixed local placement; its polygon is a fixed polygon of
its kind in that local frame.  The dual of a uniform tiling (its Laves tiling) has one face per
vertex, around it, with the centres of the faces meeting there as its vertices, and one edge per
edge, joining the centres of the two faces on either side.

The prototypes (Wythoff point, polygons, placements) are solved once per form and cached; a call
only multiplies anchor maps by them and culls by distance, like :func:`tiler.group.tiles.tiles`.
"""

from __future__ import annotations

import cmath
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np

from core.disc import compose_rows, mobius_rows
from core.regular import circumradius, edge_midpoint, validate_pq
from tiler.group.adjacency import neighbours
from tiler.group.anchors import (
    anchor_program,
    assemble,
    assemble_into,
    first_copies,
    layout,
)
from tiler.group.coloring import quotient
from tiler.group.rings import generators, program
from tiler.group.tiles import (
    _as_view,
    _dist_to,
    _min_size_radius,
    _recentre,
    _select_rings,
)
from tiler.group.tiles import tiles as _tiles

__all__ = ["COLORINGS", "CYCLE", "FORMS", "FaceKind", "Tiling", "TilingEdges", "coloring", "parse_tiling", "parse_triangle",
           "step_form", "tiling", "tiling_names"]

#: Colourings of a tiling's faces by name (:func:`coloring`).
COLORINGS = ("proper", "kind", "ring")

#: The Wythoff forms, their usual names and the mirrors w lies off (Coxeter–Dynkin rings on the
#: diagram o–p–o–q–o, whose nodes are the mirrors m_Q, m_E, m_P).
FORMS: dict[str, tuple[str, str]] = {
    "": ("regular", "xoo"),
    "t": ("truncated", "xxo"),
    "r": ("rectified", "oxo"),
    "rr": ("rhombi- (cantellated)", "xox"),
    "tr": ("omnitruncated (truncated rectified)", "xxx"),
    "sr": ("snub", "sss"),
}
_RINGS = {v[1]: k for k, v in FORMS.items()}
_RINGS.update({"oxx": "2t", "oox": "2"})  # read in the (2, q, p) frame

_NAMES = {3: "triangle", 4: "square", 5: "pentagon", 6: "hexagon", 7: "heptagon", 8: "octagon",
          9: "enneagon", 10: "decagon", 12: "dodecagon"}

_TOL = 1e-9


def parse_tiling(name: str) -> tuple[str, int, int, bool]:
    """``(form, p, q, dual)`` from a Schläfli-like name or a ring-notation string.

    Accepted: ``{7,3}``, ``t{7,3}``, ``r{5,4}``, ``2t{7,3}`` (= ``t{3,7}``), ``rr{7,3}``,
    ``tr{7,3}``, ``sr{7,3}``, any of them after ``dual`` (``dual t{7,3}``), and the
    Coxeter–Dynkin rings ``x7x3o`` (x: ringed, o: not, s: snub; nodes m_Q, m_E, m_P).
    """
    if not isinstance(name, str):
        raise ValueError(f"tiling name must be a string like 't{{7,3}}', got {name!r}")  # noqa: TRY004 (the CLI reports ValueError)
    tg = parse_triangle(name)
    if tg is not None:
        if tg[3] != 2:
            raise ValueError(f"{name!r}: the (p, q, m) triangle groups are in the Python API only "
                             "(tiler.tiling(name, radius=...)); here use a {p,q} family name like t{7,3}")
        return tg[0], tg[1], tg[2], tg[4]
    text = name.strip().lower()
    dual = False
    if text.startswith("dual"):
        dual, text = True, text[4:].strip()
    m = re.fullmatch(r"(t|r|rr|tr|sr|2t)?\s*\{\s*(\d+)\s*,\s*(\d+)\s*\}", text)
    if m:
        form, p, q = m.group(1) or "", int(m.group(2)), int(m.group(3))
    else:
        m = re.fullmatch(r"([xos])(\d+)([xos])(\d+)([xos])", text)
        if not m or m.group(1) + m.group(3) + m.group(5) not in _RINGS:
            raise ValueError(
                f"unknown tiling {name!r}: expected a name like {{7,3}}, t{{7,3}}, r{{5,4}}, rr{{7,3}}, "
                "tr{7,3}, sr{7,3}, 2t{7,3}, 'dual t{7,3}', or rings like x7x3o"
            )
        form, p, q = _RINGS[m.group(1) + m.group(3) + m.group(5)], int(m.group(2)), int(m.group(4))
    if form in ("2t", "2"):  # t{q,p} and {q,p}: the same forms in the (2, q, p) frame
        form, p, q = form[1:], q, p
    p, q = validate_pq(p, q)
    return form, p, q, dual


#: The order the window's ``t`` key steps through the uniform tilings of one {p,q} ("2t" is
#: t{q,p}, "2" the regular {q,p}).
CYCLE = ("", "t", "r", "2t", "2", "rr", "tr", "sr")


def step_form(name: str, p: int, q: int, step: int = 1) -> str:
    """The tiling ``step`` places after ``name`` in :data:`CYCLE` among the forms of {p,q}
    (``name`` "" is the regular {p,q}; a dual steps through the duals).  A tiling that is no
    form of {p,q} steps from the regular one."""
    p, q = validate_pq(p, q)
    cur = parse_tiling(name) if name else ("", p, q, False)
    dual = cur[3]
    names = []
    for form in CYCLE:
        f, pp, qq = (form[1:], q, p) if form.startswith("2") else (form, p, q)
        names.append(_canonical(f, pp, qq, dual))
    keys = [parse_tiling(n) for n in names]
    i = keys.index(cur) if cur in keys else 0
    return names[(i + step) % len(names)]


def parse_triangle(name: str) -> tuple[str, int, int, int, bool] | None:
    """``(form, p, q, m, dual)`` of a (p, q, m) triangle-group name like ``t(7,3,3)``, ``r(4,4,3)``,
    ``dual rr(5,3,3)`` (the forms of :data:`FORMS` but the snub, the Wythoff point placed in the
    triangle with angles π/p, π/q, π/m at P, Q, E as for the (2, p, q) group), or None for any
    other name.  ``(p,q,2)`` is the {p,q} family (``t(7,3,2)`` = ``t{7,3}``)."""
    if not isinstance(name, str):
        return None
    text = name.strip().lower()
    dual = text.startswith("dual")
    if dual:
        text = text[4:].strip()
    mt = re.fullmatch(r"(t|r|rr|tr|sr)?\s*\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)", text)
    if not mt:
        return None
    form, p, q, m = mt.group(1) or "", int(mt.group(2)), int(mt.group(3)), int(mt.group(4))
    if m == 2:
        p, q = validate_pq(p, q)
        return form, p, q, 2, dual
    if min(p, q, m) < 3 or 1 / p + 1 / q + 1 / m >= 1 or max(p, q, m) > 1000:
        raise ValueError(f"({p},{q},{m}) is no hyperbolic triangle group with its right angle (if any) last: "
                         "need p, q, m >= 3 (up to 1000) and 1/p + 1/q + 1/m < 1, or m = 2 for the {p,q} family")
    if form == "sr":
        raise ValueError(f"the snub of the ({p},{q},{m}) triangle group is not built (only of (2, p, q) groups)")
    return form, p, q, m, dual


def _canonical(form: str, p: int, q: int, dual: bool, m: int = 2) -> str:
    if m != 2:
        return ("dual " if dual else "") + f"{form}({p},{q},{m})"
    return ("dual " if dual else "") + f"{form}{{{p},{q}}}"


def with_pq(name: str, p: int, q: int, new_p: int, new_q: int) -> str:
    """The tiling ``name``, shown with the scene's {p,q}, in the same Wythoff form on {new_p,new_q}.

    A name read in the (2, q, p) frame (``2t{7,3}`` = ``t{3,7}``, ``{3,7}``: its parsed {p,q} is
    not the scene's) keeps that frame: ``t{3,7}`` with p = 8 is ``t{3,8}``.
    """
    form, pp, qq, dual = parse_tiling(name)
    if (pp, qq) != (p, q):
        new_p, new_q = new_q, new_p
    return _canonical(form, new_p, new_q, dual)


def tiling_names(p: int = 7, q: int = 3) -> list[tuple[str, str]]:
    """Every tiling this module makes for one {p,q}: ``(name, one-line description)``."""
    out = []
    for dual in (False, True):
        for form, pp, qq in (("", p, q), ("t", p, q), ("r", p, q), ("t", q, p), ("", q, p),
                             ("rr", p, q), ("tr", p, q), ("sr", p, q)):
            s = _spec(form, pp, qq, dual)
            faces = ", ".join(f"{k.name}s" for k in s.kinds)
            what = f"dual of {_canonical(form, pp, qq, False)}" if dual else FORMS[form][0]
            out.append((s.name, f"{what}: {faces}; vertex {s.vertex_config}"))
    return out


# --------------------------------------------------------------------------------------------
# the fundamental triangle


def _rows_translation(u: complex) -> tuple[complex, complex]:
    """First row of the translation taking 0 to u."""
    s = math.sqrt((1 - abs(u)) * (1 + abs(u)))
    return 1 / s, u / s


def _rows_rotation(theta: float) -> tuple[complex, complex]:
    return cmath.exp(0.5j * theta), 0j


def _apply(rows, z):
    return mobius_rows(rows[0], rows[1], z)


def _inv(rows):
    return np.conj(rows[0]), -rows[1]


def _hd(z1, z2):
    """Hyperbolic distance (accurate for small distances)."""
    z1, z2 = np.asarray(z1, complex), np.asarray(z2, complex)
    num = np.abs(z1 - z2)
    den = np.sqrt((1 - np.abs(z1) ** 2) * (1 - np.abs(z2) ** 2))
    return 2 * np.arcsinh(num / den)


class _Triangle:
    """Mirrors, rotations and anchor frames of the (2, p, q) triangle of the {p,q} tiling, or of
    a (p, q, m) triangle (angle π/m at E instead of the right angle; ``m = 2``: the {p,q} one)."""

    def __init__(self, p: int, q: int, m: int = 2) -> None:
        self.p, self.q, self.m = p, q, m
        if m == 2:
            self.r = math.tanh(0.5 * circumradius(p, q))
            self.E = complex(edge_midpoint(p, q, 0))
        else:  # sides from the angles (hyperbolic law of cosines for angles)
            a, b, c = math.pi / p, math.pi / q, math.pi / m
            pq = math.acosh((math.cos(c) + math.cos(a) * math.cos(b)) / (math.sin(a) * math.sin(b)))
            pe = math.acosh((math.cos(b) + math.cos(a) * math.cos(c)) / (math.sin(a) * math.sin(c)))
            self.r = math.tanh(0.5 * pq)
            self.E = math.tanh(0.5 * pe) * cmath.exp(1j * math.pi / p)
        self.Q = complex(self.r)
        self.Et = _rows_translation(self.E)
        self.e2p = cmath.exp(2j * math.pi / p)
        s = math.sqrt((1 - self.r) * (1 + self.r))
        # anchor frames: local → tiling.  Q: z ↦ T_r(−z) (the {q,p} frame: Q at 0, P at r);
        # E: the translation to E after a rotation by π/p (local real axis = the mirror m_Q)
        self.frames = {
            "P": (1 + 0j, 0j),
            "Q": (1j / s, -1j * self.r / s),
            "E": compose_rows(*self.Et, *_rows_rotation(math.pi / p)),
        }
        self.order = {"P": p, "Q": q, "E": m}

    def sE(self, z):
        return np.conj(z)

    def sQ(self, z):
        return self.e2p * np.conj(z)

    def sP(self, z):
        if self.m != 2:  # the reflection in the geodesic Q–E, seen from Q (where it is a diameter)
            T = _rows_translation(self.Q)
            d = complex(_apply(_inv(T), self.E))
            u = d / abs(d)
            return _apply(T, u * u * np.conj(_apply(_inv(T), z)))
        zl = _apply(_inv(self.Et), z)
        return _apply(self.Et, -self.e2p * np.conj(zl))

    def mirror_dist(self, z):
        """Distances from z to m_E, m_Q, m_P."""
        return np.array([0.5 * _hd(z, f(z)) for f in (self.sE, self.sQ, self.sP)])

    def rotations(self, z):
        """R_P z, R_Q z, R_E z (rotations by 2π/p, 2π/q, π about P, Q, E)."""
        return self.sQ(self.sE(z)), self.sP(self.sE(z)), self.sP(self.sQ(z))

    def wythoff_point(self, form: str) -> complex:
        P, Q, E = 0j, self.Q, self.E
        if form == "":
            return Q
        if form == "r":
            return E
        if form == "t":  # on m_P, between Q and E: d(w, m_E) = d(w, m_Q)
            from core.disc import geodesic

            def f(t):
                d = self.mirror_dist(complex(geodesic(Q, E, t)))
                return d[0] - d[1]

            return complex(geodesic(Q, E, _bisect(f, 0.0, 1.0, xtol=1e-15)))
        if form == "rr":  # on m_E: d(w, m_Q) = d(w, m_P)

            def f(x):
                d = self.mirror_dist(complex(x))
                return d[1] - d[2]

            return complex(_bisect(f, 0.0, self.r, xtol=1e-15))

        if form == "tr":

            def eqs(v):
                d = self.mirror_dist(complex(v[0], v[1]))
                return [d[0] - d[1], d[1] - d[2]]

        else:  # snub: |w − R_P w| = |w − R_Q w| = |w − R_E w|

            def eqs(v):
                z = complex(v[0], v[1])
                d = [float(_hd(z, rz)) for rz in self.rotations(z)]
                return [d[0] - d[1], d[1] - d[2]]

        c = (P + Q + E) / 3
        sol = _newton2(eqs, np.array([c.real, c.imag]))
        w = complex(sol[0], sol[1])
        if max(abs(x) for x in eqs(sol)) > 1e-11 or min(self.mirror_dist(w)) < 1e-3:  # pragma: no cover - (p, q) validated
            raise RuntimeError(f"no Wythoff point for {form}{{{self.p},{self.q}}}")
        return w

    def local(self, anchor: str, z):
        return _apply(_inv(self.frames[anchor]), z)

    def glob(self, anchor: str, z):
        return _apply(self.frames[anchor], z)

    def orbit(self, anchor: str, z: complex, snub: bool) -> list[tuple[complex, int, bool]]:
        """Distinct images of the local point z under the anchor's stabiliser (rotations by 2π/n
        about 0, and the reflection in the real axis unless snub): ``(point, k, reflected)``,
        rotations preferred."""
        n = self.order[anchor]
        out: list[tuple[complex, int, bool]] = []
        for refl in (False, True) if not snub else (False,):
            base = z.conjugate() if refl else z
            for k in range(n):
                u = cmath.exp(2j * math.pi * k / n) * base
                if all(abs(u - v) > _TOL for v, _, _ in out):
                    out.append((u, k, refl))
        return out


def _bisect(f, lo: float, hi: float, xtol: float = 1e-15) -> float:
    """A root of f in [lo, hi] by bisection (f(lo), f(hi) of opposite signs); scipy's import
    alone costs seconds on a loaded machine, and this runs once per form."""
    flo = f(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if (fm < 0) == (flo < 0):
            lo, flo = mid, fm
        else:
            hi = mid
        if hi - lo <= xtol:
            break
    return 0.5 * (lo + hi)


def _newton2(eqs, x: np.ndarray) -> np.ndarray:
    """Newton's method in two unknowns with a central-difference Jacobian."""
    for _ in range(60):
        f = np.array(eqs(x))
        if np.max(np.abs(f)) < 1e-14:
            break
        J = np.empty((2, 2))
        for j in range(2):
            h = np.zeros(2)
            h[j] = 1e-7
            J[:, j] = (np.array(eqs(x + h)) - np.array(eqs(x - h))) / 2e-7
        x = x - np.linalg.solve(J, f)
    return x


def _sort_around(points: np.ndarray, centre: complex = 0j) -> np.ndarray:
    """Points in counterclockwise order about ``centre`` (seen in the centre's frame)."""
    loc = mobius_rows(*_inv(_rows_translation(centre)), points)
    return points[np.argsort(np.angle(loc))]


def _kind_name(n: int) -> str:
    return _NAMES.get(n, f"{n}-gon")


# --------------------------------------------------------------------------------------------
# prototypes


@dataclass(frozen=True)
class FaceKind:
    """One kind of face: its name, number of sides and polygon in the face's own frame.

    ``polygon``: the vertices (counterclockwise) in the frame of the face's map, where the face's
    centre is 0; ``circumradius``: the largest hyperbolic distance from 0 to a vertex;
    ``anchor``: ``"P"``, ``"Q"`` or ``"E"`` (the triangle vertex the face is attached to).
    """

    name: str
    sides: int
    polygon: np.ndarray = field(repr=False)
    circumradius: float
    anchor: str


@dataclass(frozen=True)
class _Placements:
    """Local maps (first rows) after the anchor's map, and which are orientation-reversing."""

    a: np.ndarray
    b: np.ndarray
    reflected: np.ndarray

    @property
    def reach(self) -> float:
        """Largest hyperbolic distance from the anchor to a placement's origin."""
        return float(np.max(_hd(0j, self.b / np.conj(self.a)))) if len(self.a) else 0.0


@dataclass(frozen=True)
class _Spec:
    name: str
    form: str
    p: int
    q: int
    dual: bool
    w: complex
    kinds: tuple[FaceKind, ...]
    place: tuple[_Placements, ...]
    color_mode: tuple[str, ...]  # per kind: "P" / "Q" (anchor tile colours), "parity" or "none"
    proper: bool
    edges: tuple[tuple[str, np.ndarray, np.ndarray], ...]  # (anchor, local u, local v)
    vertex_config: str
    edge_length: float
    m: int = 2  # the angle π/m at E (2: the (2, p, q) group of {p,q})


def _placements(tri: _Triangle, anchor: str, items) -> _Placements:
    """Placements from ``(k, reflected, origin)`` triples: z ↦ ρ^k(conj?(C_origin(z)))."""
    n = tri.order[anchor]
    a, b, refl = [], [], []
    for k, r, origin in items:
        rot = _rows_rotation(2 * math.pi * k / n)
        ta, tb = _rows_translation(origin.conjugate() if r else origin)
        ca, cb = compose_rows(rot[0], rot[1], ta, tb)
        a.append(ca)
        b.append(cb)
        refl.append(r)
    return _Placements(np.array(a, complex), np.array(b, complex), np.array(refl, bool))


@lru_cache(maxsize=64)
def _spec(form: str, p: int, q: int, dual: bool, m: int = 2) -> _Spec:
    tri = _tri(p, q, m)
    if m != 2 and form == "sr":
        raise ValueError(f"the snub of the ({p},{q},{m}) triangle group is not built (only of (2, p, q) groups)")
    w = tri.wythoff_point(form)
    snub = form == "sr"
    dmir = tri.mirror_dist(w)
    kinds: list[FaceKind] = []
    place: list[_Placements] = []
    modes: list[str] = []
    # faces at P, Q, E
    for anchor in ("P", "Q", "E"):
        wl = complex(tri.local(anchor, w))
        pts = np.array([u for u, _, _ in tri.orbit(anchor, wl, snub)])
        if len(pts) < 3:
            continue
        poly = _sort_around(pts)
        kname = _kind_name(len(poly))
        if any(k.name == kname for k in kinds):
            kname += " at the edges" if anchor == "E" and m == 2 else f" at the {anchor} points"
        kinds.append(FaceKind(kname, len(poly), poly, float(np.max(_hd(0j, poly))), anchor))
        place.append(_placements(tri, anchor, [(0, False, 0j)]))
        modes.append(anchor if anchor != "E" else "none")
    # the snub's triangles: w, R_E w and their common neighbour, one per rotation-group element
    edge_len = float(2 * min(d for d in dmir if d > _TOL))
    if snub:
        rp, rq, re_ = tri.rotations(w)
        edge_len = float(_hd(w, rp))
        rq_inv = complex(tri.sE(tri.sP(w)))  # R_Q⁻¹ = σ_E σ_P
        third = next(u for u in (complex(rp), complex(np.conj(tri.e2p) * w), complex(rq), rq_inv)
                     if abs(float(_hd(u, re_)) - edge_len) < 1e-9)
        tri_pts = np.array([w, complex(re_), third])
        c = _hyperbolic_centroid(tri_pts)
        poly = _sort_around(mobius_rows(*_inv(_rows_translation(c)), tri_pts))
        kinds.append(FaceKind("snub triangle", 3, poly, float(np.max(_hd(0j, poly))), "P"))
        place.append(_placements(tri, "P", [(k, False, c) for k in range(p)]))
        modes.append("P")
    # edges: w to its mirror images (rotation images for the snub), each orbit once per anchor
    protos: list[tuple[str, complex, complex]] = []
    if snub:
        rp, rq, re_ = tri.rotations(w)
        protos = [("P", w, complex(rp)), ("Q", w, complex(rq)), ("E", w, complex(re_))]
    else:
        for d, f in zip(dmir, (tri.sE, tri.sQ, tri.sP)):
            if d <= _TOL:
                continue
            u, v = w, complex(f(w))
            mid = complex(_midpoint(u, v))
            on_mp = tri.mirror_dist(mid)[2] <= _TOL
            protos.append(("E" if on_mp else "P", u, v))
    edges = []
    for anchor, u, v in protos:
        ul, vl = complex(tri.local(anchor, u)), complex(tri.local(anchor, v))
        seen: list[tuple[complex, complex]] = []
        n = tri.order[anchor]
        for refl in (False, True) if not snub else (False,):
            for k in range(n):
                e = cmath.exp(2j * math.pi * k / n)
                x, y = (e * ul.conjugate(), e * vl.conjugate()) if refl else (e * ul, e * vl)
                if all(not ((abs(x - s) < _TOL and abs(y - t) < _TOL) or (abs(x - t) < _TOL and abs(y - s) < _TOL))
                       for s, t in seen):
                    seen.append((x, y))
        edges.append((anchor, np.array([s for s, _ in seen]), np.array([t for _, t in seen])))
    # vertices: owned by E where w lies on the tile's edge (Q if w is the vertex), else by P
    if dmir[2] <= _TOL:
        vanchor = "Q" if abs(w - tri.Q) < _TOL else "E"
    else:
        vanchor = "P"
    wl = complex(tri.local(vanchor, w))
    vorbit = tri.orbit(vanchor, wl, snub)
    if m != 2:  # no colouring quotient of (p, q, m) groups here: one colour per kind
        modes = ["none"] * len(modes)
    primal = _Spec(_canonical(form, p, q, False, m), form, p, q, False, w, tuple(kinds), tuple(place),
                   tuple(modes), m == 2, tuple(edges), "", edge_len, m)
    config = _vertex_config(tri, primal, w)
    primal = _replace(primal, vertex_config=config)
    if not dual:
        return primal
    # the dual: a face about each vertex, through the centres of the faces meeting there
    patch = _Patch(primal, tri)
    faces_at_w = patch.faces_at(w)
    centres = _sort_around(patch.centre[faces_at_w], w)
    wt = _rows_translation(wl)
    poly = mobius_rows(*_inv(wt), tri.local(vanchor, centres))
    dual_kind = FaceKind(_kind_name(len(poly)), len(poly), poly, float(np.max(_hd(0j, poly))), vanchor)
    dual_place = _placements(tri, vanchor, [(k, r, wl) for _, k, r in vorbit])
    dual_edges = []
    for anchor, ul, vl in edges:
        cu, cv = [], []
        for x, y in zip(ul, vl):
            pair = patch.faces_on_edge(complex(tri.glob(anchor, x)), complex(tri.glob(anchor, y)))
            cu.append(complex(tri.local(anchor, patch.centre[pair[0]])))
            cv.append(complex(tri.local(anchor, patch.centre[pair[1]])))
        dual_edges.append((anchor, np.array(cu), np.array(cv)))
    face_config = "V" + primal.vertex_config
    return _Spec(_canonical(form, p, q, True, m), form, p, q, True, w, (dual_kind,), (dual_place,),
                 ("parity" if form == "tr" else "none",), form == "tr", tuple(dual_edges), face_config, float("nan"), m)


def _replace(spec: _Spec, **kw) -> _Spec:
    from dataclasses import replace

    return replace(spec, **kw)


def _midpoint(u: complex, v: complex) -> complex:
    from core.disc import geodesic

    return complex(geodesic(u, v, 0.5))


def _hyperbolic_centroid(pts: np.ndarray) -> complex:
    """Normalised mean on the hyperboloid (the circumcentre of an equilateral polygon)."""
    s = 1 - np.abs(pts) ** 2
    x = np.sum(2 * pts / s)
    t = np.sum((1 + np.abs(pts) ** 2) / s)
    n = math.sqrt(t * t - abs(x) ** 2)
    x, t = x / n, t / n
    return complex(x / (1 + t))


class _Patch:
    """The primal faces near the origin, as global polygons (for the dual's prototypes)."""

    def __init__(self, spec: _Spec, tri: _Triangle) -> None:
        reach = 2 * math.atanh(tri.r) + 2 * max(k.circumradius for k in spec.kinds) + 0.5  # (P to Q)
        t = _generate(spec, tri, [reach] * len(spec.kinds), np.eye(2, dtype=complex), None)
        self.centre = t["centers"]
        self.sides = np.array([spec.kinds[k].sides for k in t["kind"]])
        polys = []
        for i in range(len(t["a"])):
            kd = spec.kinds[t["kind"][i]]
            z = np.conj(kd.polygon) if t["reflected"][i] else kd.polygon
            polys.append(mobius_rows(t["a"][i], t["b"][i], z))
        self.polys = polys

    def faces_at(self, z: complex) -> list[int]:
        return [i for i, poly in enumerate(self.polys) if np.min(np.abs(poly - z)) < 1e-8]

    def faces_on_edge(self, u: complex, v: complex) -> list[int]:
        out = [i for i, poly in enumerate(self.polys)
               if np.min(np.abs(poly - u)) < 1e-8 and np.min(np.abs(poly - v)) < 1e-8]
        if len(out) != 2:  # pragma: no cover - a prototype edge always has two faces
            raise RuntimeError(f"edge ({u}, {v}) borders {len(out)} faces")
        return out


def _vertex_config(tri: _Triangle, spec: _Spec, w: complex) -> str:
    """The faces about w, counterclockwise, as a vertex configuration like ``3.14.14``."""
    patch = _Patch(spec, tri)
    faces = patch.faces_at(w)
    ang = np.angle(mobius_rows(*_inv(_rows_translation(w)), patch.centre[faces]))
    sides = [int(patch.sides[f]) for f in np.array(faces)[np.argsort(ang)]]
    # the lexicographically smallest rotation or reflection, as usually written
    rots = [sides[i:] + sides[:i] for i in range(len(sides))]
    rots += [list(reversed(r)) for r in rots]
    return ".".join(str(s) for s in min(rots))


# --------------------------------------------------------------------------------------------
# generation


def _anchors(tri: _Triangle, spec: _Spec, need: dict[str, float], view, max_tiles: int | None):
    """Anchor maps (first rows, in the tiling frame), ring and colour source per anchor kind.

    ``need``: the radius each anchor kind is needed within (inf: no radius); ``max_tiles``: the
    ``max_tiles`` {p,q} tiles nearest the view centre (whole rings, as :func:`tiles`), and the
    vertices and edges those tiles own (:mod:`tiler.group.anchors`)."""
    if tri.m != 2:
        return _anchors_walk(tri, need, view)
    p, q = spec.p, spec.q
    out = {}
    V = np.asarray(getattr(view, "matrix", view), dtype=complex)
    rp = need.get("P", -1.0)
    if rp >= 0:
        tp = _tiles(p, q, radius=None if math.isinf(rp) else rp, max_tiles=max_tiles, view=view)
        out["P"] = (tp.a, tp.b, tp.depth, (lambda tp=tp: tp.colors), (lambda: quotient(p, q).n_colors), tp.centers)
    todo = [k for k in ("E", "Q") if need.get(k, -1.0) >= 0]
    if todo:
        g = generators(p, q)
        prog = program(p, q)
        Ga, Gb, _, c = _recentre(g, prog, V)
    for kind in todo:
        lim = need[kind]
        # a tile holding the anchor has its centre within the anchor's distance + this
        reach = g.rho if kind == "E" else g.R
        sec, cut = _select_rings(g, prog, c, None if math.isinf(lim) else lim + reach, max_tiles)
        a, b, cen, dep = assemble(anchor_program(kind, p, q, tri.frames[kind]), len(sec), cut)
        if not math.isinf(lim):
            keep = _dist_to(c, cen) <= lim
            a, b, cen, dep = a[keep], b[keep], cen[keep], dep[keep]
        if not (Ga == 1 and Gb == 0):
            a, b = compose_rows(Ga, Gb, a, b)
            cen = b / np.conj(a)
        if kind == "E":
            out["E"] = (a, b, dep, None, lambda: 1, cen)
        else:
            out["Q"] = (a, b, dep, (lambda cen=cen: _vertex_colors(tri, V, cen)),
                        (lambda: quotient(q, p).n_colors), cen)
    return out


def _anchors_walk(tri: _Triangle, need: dict[str, float], view) -> dict:
    """:func:`_anchors` for a (p, q, m) triangle group, m ≠ 2 (no {p,q} tiling to build on): the
    rotation group walked breadth-first from the element nearest the view centre, each element
    once (told apart by the image of a point inside the triangle), its images of P, Q and E each
    once.  Slower than the sector programs, and bounded by a radius only."""
    V = np.asarray(getattr(view, "matrix", view), dtype=complex)
    c = complex(-V[0, 1] / V[0, 0])
    inner = complex(_hyperbolic_centroid(np.array([0j, tri.Q, tri.E])))
    # generators: rotations about P, Q and E (first rows), and their inverses
    gens = []
    for z0, n in ((0j, tri.p), (tri.Q, tri.q), (tri.E, tri.m)):
        T = _rows_translation(z0)
        for sgn in (1, -1):
            ga, gb = compose_rows(*T, *_rows_rotation(sgn * 2 * math.pi / n))
            gens.append(compose_rows(ga, gb, *_inv(T)))
    ga = np.array([g[0] for g in gens])
    gb = np.array([g[1] for g in gens])
    # walk greedily to the element whose triangle is nearest c
    a0, b0 = 1 + 0j, 0j
    for _ in range(100_000):
        ca, cb = compose_rows(a0, b0, ga, gb)
        d = _dist_to(c, mobius_rows(ca, cb, inner))
        k = int(np.argmin(d))
        if d[k] >= float(_dist_to(c, np.array([mobius_rows(a0, b0, inner)]))[0]) - 1e-12:
            break
        a0, b0 = complex(ca[k]), complex(cb[k])
    # every anchor within its limit is a corner of an element whose inner point is within this
    # (+ 1: the walk stays connected through elements just outside)
    reach = max(need.values()) + float(max(_hd(inner, 0j), _hd(inner, tri.Q), _hd(inner, tri.E))) + 1.0
    spacing = 2 * float(min(tri.mirror_dist(inner)))  # images of inner lie this far apart at least
    levels = [(np.array([a0]), np.array([b0]))]
    while len(levels[-1][0]):
        fa, fb = levels[-1]
        na, nb = compose_rows(fa[:, None], fb[:, None], ga[None, :], gb[None, :])
        na, nb = na.ravel(), nb.ravel()
        keep = _dist_to(c, mobius_rows(na, nb, inner)) <= reach
        na, nb = na[keep], nb[keep]
        # an element first met at level L may be met again at levels L + 1 and L + 2 only
        old_a = np.concatenate([x[0] for x in levels[-2:]])
        old_b = np.concatenate([x[1] for x in levels[-2:]])
        w = mobius_rows(np.concatenate([old_a, na]), np.concatenate([old_b, nb]), inner)
        fresh = first_copies(2 * w / ((1 - np.abs(w)) * (1 + np.abs(w))), spacing)[len(old_a):]
        levels.append((na[fresh], nb[fresh]))
    A = np.concatenate([x[0] for x in levels])
    B = np.concatenate([x[1] for x in levels])
    dep = np.concatenate([np.full(len(x[0]), k, np.int32) for k, x in enumerate(levels)])
    out = {}
    # an anchor's nearest other image is its mirror image in the side opposite it
    spacing_at = {"P": 2 * float(tri.mirror_dist(0j)[2]), "Q": 2 * float(tri.mirror_dist(tri.Q)[1]),
                  "E": 2 * float(tri.mirror_dist(tri.E)[0])}
    for kind, lim in need.items():
        if lim < 0:
            continue
        fa, fb = compose_rows(A, B, *tri.frames[kind])
        cen = fb / np.conj(fa)
        r = np.abs(cen)
        first = first_copies(2 * cen / ((1 - r) * (1 + r)), spacing_at[kind])
        keep = first & (_dist_to(c, cen) <= lim)
        out[kind] = (fa[keep], fb[keep], dep[keep], None, lambda: 1, cen[keep])
    return out


def _vertex_colors(tri: _Triangle, V: np.ndarray, cen: np.ndarray) -> np.ndarray:
    """The {q,p} proper colouring's colour of the {q,p} tiles centred at the {p,q} vertices ``cen``."""
    if len(cen) == 0:
        return np.zeros(0, np.int32)
    p, q = tri.p, tri.q
    M = tri.frames["Q"]
    Mm = np.array([[M[0], M[1]], [np.conj(M[1]), np.conj(M[0])]])
    vc = complex(-V[0, 1] / V[0, 0])
    reach = float(np.max(_dist_to(vc, cen))) + 0.05
    tq = _tiles(q, p, radius=reach, view=V @ Mm)
    qa, qb = compose_rows(M[0], M[1], tq.a, tq.b)
    j = neighbours(qb / np.conj(qa), cen, q, p)
    if np.any(j < 0):  # pragma: no cover - every vertex within reach has its {q,p} tile
        raise RuntimeError("a vertex of the tiling has no {q,p} tile")
    return tq.colors[j]


def _face_buffers(n: int) -> dict[str, np.ndarray]:
    """The face arrays as views of one allocation: numpy backs allocations of 4 MB and more with
    huge pages, so ~10^5 faces cost a few page faults on first touch instead of ~1500 (which
    took more time than the arithmetic on a loaded machine)."""
    buf = np.empty(max(1, n) * 64, np.uint8)
    a = buf[: 16 * n].view(complex)
    b = buf[16 * n: 32 * n].view(complex)
    c = buf[32 * n: 48 * n].view(complex)
    kind = buf[48 * n: 52 * n].view(np.int32)
    ring = buf[52 * n: 56 * n].view(np.int32)
    refl = buf[56 * n: 57 * n].view(bool)
    return {"a": a, "b": b, "centers": c, "kind": kind, "ring": ring, "reflected": refl}


def _generate_rings(spec: _Spec, tri: _Triangle, view, max_tiles: int) -> dict:
    """:func:`_generate` for ``max_tiles`` alone: every face of the anchors of the nearest
    ``max_tiles`` tiles, written straight from the cached sector programs into one buffer."""
    p, q = spec.p, spec.q
    V = np.asarray(getattr(view, "matrix", view), dtype=complex)
    g = generators(p, q)
    prog = program(p, q)
    Ga, Gb, _, c = _recentre(g, prog, V)
    sec, cut = _select_rings(g, prog, c, None, max_tiles)
    plans = {}
    for kd in spec.kinds:
        if kd.anchor not in plans:
            ap = anchor_program(kd.anchor, p, q, tri.frames[kd.anchor])
            plans[kd.anchor] = (ap, layout(ap, len(sec), cut))
    counts = [sum(plans[kd.anchor][1][2]) * len(pl.a) for kd, pl in zip(spec.kinds, spec.place)]
    out = _face_buffers(sum(counts))
    moved = not (Ga == 1 and Gb == 0)
    anchors: dict = {}
    raw: list = []
    off = 0
    for ki, (kd, pl, n) in enumerate(zip(spec.kinds, spec.place, counts)):
        ap, plan = plans[kd.anchor]
        m = len(pl.a)
        sl = slice(off, off + n)
        off += n
        if m == 1 and pl.a[0] == 1 and pl.b[0] == 0 and kd.anchor not in anchors:
            a, b, cen, dep = out["a"][sl], out["b"][sl], out["centers"][sl], out["ring"][sl]
            assemble_into(ap, plan, a, b, cen, dep)
            if moved:
                a[:], b[:] = compose_rows(Ga, Gb, a, b)
                np.divide(b, np.conj(a), out=cen)
        else:
            if kd.anchor not in anchors:
                fa, fb, fc, fd = assemble(ap, len(sec), cut)
                if moved:
                    fa, fb = compose_rows(Ga, Gb, fa, fb)
                    fc = fb / np.conj(fa)
            else:
                fa, fb, fd, _, _, fc = anchors[kd.anchor]
            if m == 1 and pl.a[0] == 1 and pl.b[0] == 0:
                out["a"][sl], out["b"][sl], out["centers"][sl] = fa, fb, fc
            else:
                a, b = compose_rows(fa[:, None], fb[:, None], pl.a[None, :], pl.b[None, :])
                out["a"][sl], out["b"][sl] = a.ravel(), b.ravel()
                np.divide(out["b"][sl], np.conj(out["a"][sl]), out=out["centers"][sl])
            out["ring"][sl] = np.repeat(fd, m) if m > 1 else fd
            a, b, cen, dep = fa, fb, fc, fd
        out["kind"][sl] = ki
        out["reflected"][sl] = np.tile(pl.reflected, n // m) if pl.reflected.any() else False
        raw.append((n, m))
        if kd.anchor not in anchors:
            if kd.anchor == "P":
                colors = (lambda: _tiles(p, q, max_tiles=max_tiles, view=view).colors)
                anchors["P"] = (a, b, dep, colors, (lambda: quotient(p, q).n_colors), cen)
            elif kd.anchor == "Q":
                anchors["Q"] = (a, b, dep, (lambda cen=cen: _vertex_colors(tri, V, cen)),
                                (lambda: quotient(q, p).n_colors), cen)
            else:
                anchors["E"] = (a, b, dep, None, lambda: 1, cen)

    def anchor_index() -> np.ndarray:
        idx = [np.arange(n) // m for n, m in raw]
        return np.concatenate(idx) if idx else np.zeros(0, np.int64)

    out["anchor_index"] = anchor_index
    out["anchors"] = anchors
    return out


def _generate(spec: _Spec, tri: _Triangle, limits: list[float], view, max_tiles: int | None) -> dict:
    """Faces of every kind whose centre lies within its limit of the view centre."""
    if max_tiles is not None and all(math.isinf(lim) for lim in limits):
        return _generate_rings(spec, tri, view, max_tiles)
    V = np.asarray(getattr(view, "matrix", view), dtype=complex)
    c = complex(-V[0, 1] / V[0, 0])
    need: dict[str, float] = {}
    for kd, pl, lim in zip(spec.kinds, spec.place, limits):
        if lim >= 0:
            need[kd.anchor] = max(need.get(kd.anchor, -1.0), lim + pl.reach)
    anchors = _anchors(tri, spec, need, view, max_tiles)
    parts = {k: [] for k in ("a", "b", "reflected", "centers", "kind", "ring", "anchor_index")}
    for ki, (kd, pl, lim) in enumerate(zip(spec.kinds, spec.place, limits)):
        if lim < 0 or kd.anchor not in anchors:
            continue
        fa, fb, dep = anchors[kd.anchor][:3]
        m = len(pl.a)
        if m == 1 and pl.a[0] == 1 and pl.b[0] == 0:
            a, b = fa, fb
            cen = anchors[kd.anchor][5]
            if cen is None:
                cen = b / np.conj(a)
        else:
            a, b = compose_rows(fa[:, None], fb[:, None], pl.a[None, :], pl.b[None, :])
            a, b = a.ravel(), b.ravel()
            cen = b / np.conj(a)
        refl = np.tile(pl.reflected, len(fa)) if pl.reflected.any() else np.zeros(len(a), bool)
        if math.isinf(lim):
            anchor = (len(a), m)  # every placement of every anchor (indices made on demand)
            ring = np.repeat(dep, m) if m > 1 else dep
        else:
            keep = np.flatnonzero(_dist_to(c, cen) <= lim)
            a, b, cen, refl = a[keep], b[keep], cen[keep], refl[keep]
            anchor = keep // m
            ring = dep[anchor]
        parts["a"].append(a)
        parts["b"].append(b)
        parts["centers"].append(cen)
        parts["reflected"].append(refl)
        parts["kind"].append(np.full(len(a), ki, np.int32))
        parts["ring"].append(ring.astype(np.int32, copy=False))
        parts["anchor_index"].append(anchor)
    cat = {"anchor_index": parts.pop("anchor_index")}
    for k, v in parts.items():
        dtype = {"a": complex, "b": complex, "centers": complex, "reflected": bool}.get(k, np.int64)
        cat[k] = (v[0] if len(v) == 1 else np.concatenate(v)) if v else np.zeros(0, dtype)
    def anchor_index(raw=cat["anchor_index"]) -> np.ndarray:
        idx = [np.arange(x[0]) // x[1] if isinstance(x, tuple) else x for x in raw]
        return np.concatenate(idx) if idx else np.zeros(0, np.int64)

    cat["anchor_index"] = anchor_index
    cat["anchors"] = anchors
    return cat


def _edge_rows(spec: _Spec, tri: _Triangle, limit: float, view) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Endpoints (tiling frame) of every edge whose midpoint lies within ``limit`` of the view centre."""
    V = np.asarray(getattr(view, "matrix", view), dtype=complex)
    c = complex(-V[0, 1] / V[0, 0])
    need: dict[str, float] = {}
    for anchor, ul, vl in spec.edges:
        reach = float(np.max(np.maximum(_hd(0j, ul), _hd(0j, vl))))
        need[anchor] = max(need.get(anchor, -1.0), limit + reach)
    anchors = _anchors(tri, spec, need, view, None)
    us, vs, gs = [], [], []
    for (anchor, ul, vl), grp in zip(spec.edges, _edge_classes(spec)):
        fa, fb = anchors[anchor][:2]
        u = mobius_rows(fa[:, None], fb[:, None], ul[None, :]).ravel()
        v = mobius_rows(fa[:, None], fb[:, None], vl[None, :]).ravel()
        mid = _geodesic_mid(u, v)
        keep = _dist_to(c, mid) <= limit
        us.append(u[keep])
        vs.append(v[keep])
        gs.append(np.full(int(np.count_nonzero(keep)), grp, np.int32))
    return np.concatenate(us), np.concatenate(vs), np.concatenate(gs)


def _edge_classes(spec: _Spec) -> list[int]:
    """Per prototype edge orbit, the index of its length among the tiling's distinct edge lengths
    (one for a uniform tiling; up to three for a dual)."""
    lengths: list[float] = []
    out = []
    for _, ul, vl in spec.edges:
        L = float(_hd(ul[0], vl[0]))
        k = next((i for i, x in enumerate(lengths) if abs(x - L) < 1e-9), None)
        if k is None:
            lengths.append(L)
            k = len(lengths) - 1
        out.append(k)
    return out


def _geodesic_mid(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Hyperbolic midpoints (hyperboloid mean of two points)."""
    su, sv = 1 - np.abs(u) ** 2, 1 - np.abs(v) ** 2
    x = 2 * u / su + 2 * v / sv
    t = (1 + np.abs(u) ** 2) / su + (1 + np.abs(v) ** 2) / sv
    n = np.sqrt(t * t - np.abs(x) ** 2)
    return (x / n) / (1 + t / n)


# --------------------------------------------------------------------------------------------
# public API


@dataclass(frozen=True)
class TilingEdges:
    """Each edge of a tiling once, as its two endpoints (tiling frame, without the view), and
    ``group``: the index of its length among the tiling's distinct edge lengths (all 0 for a
    uniform tiling, whose edges are all alike; a dual's edges come in up to three lengths)."""

    u: np.ndarray
    v: np.ndarray
    group: np.ndarray = field(default=None, repr=False)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if self.group is None:
            object.__setattr__(self, "group", np.zeros(len(self.u), np.int32))

    def __len__(self) -> int:
        return len(self.u)


@dataclass(frozen=True)
class Tiling:
    """The faces of a uniform tiling (or its dual) near the view centre.

    Attributes
    ----------
    name : str
        Canonical name, e.g. ``"t{7,3}"`` or ``"dual rr{7,3}"``.
    p, q : int
        The (2, p, q) triangle group the tiling is built on.
    kinds : tuple of FaceKind
        The kinds of face; ``kind`` indexes it.
    a, b : complex ndarray (N,)
        First row of each face's SU(1,1) map: the face is ``g(kinds[kind].polygon)`` (with the
        polygon conjugated first where ``reflected``).  The view is not included.
    reflected : bool ndarray (N,)
    centers : complex ndarray (N,)
        ``g(0)``: the face's centre (for a dual face, the vertex of the uniform tiling it surrounds).
    kind, ring : int32 ndarray (N,)
        Face kind, and the ring (:func:`tiler.group.tiles.tiles`' depth) in which the {p,q} tile,
        vertex or edge the face is attached to first appears.
    colors : int32 ndarray (N,)
        (On first access.)  Colours ``0 .. n_colors − 1``: each kind its own range; within a kind,
        the {p,q} (or {q,p}) proper colouring of the anchor tiles where faces of one kind share
        edges, so that the colouring is proper wherever ``proper`` is True (the uniform tilings and
        the dual of tr).
    vertex_config : str
        E.g. ``"3.14.14"`` (for a dual: the face configuration, ``"V3.14.14"``).
    edge_length : float
        The hyperbolic length of every edge (uniform tilings; NaN for duals).
    """

    name: str
    p: int
    q: int
    kinds: tuple[FaceKind, ...]
    a: np.ndarray
    b: np.ndarray
    reflected: np.ndarray
    centers: np.ndarray
    kind: np.ndarray
    ring: np.ndarray
    view: np.ndarray = field(repr=False)
    proper: bool
    vertex_config: str
    edge_length: float
    color_source: Callable[[], tuple[np.ndarray, int]] = field(repr=False, compare=False)
    edge_source: Callable[[], TilingEdges] = field(repr=False, compare=False)

    def __len__(self) -> int:
        return len(self.a)

    @cached_property
    def _colors(self) -> tuple[np.ndarray, int]:
        return self.color_source()

    @property
    def colors(self) -> np.ndarray:
        return self._colors[0]

    @property
    def n_colors(self) -> int:
        return self._colors[1]

    def polygons(self, kind: int | None = None) -> list[np.ndarray]:
        """The faces' vertices (tiling frame), one complex array per face (of one kind, if given)."""
        idx = range(len(self)) if kind is None else np.flatnonzero(self.kind == kind)
        out = []
        for i in idx:
            poly = self.kinds[self.kind[i]].polygon
            out.append(mobius_rows(self.a[i], self.b[i], np.conj(poly) if self.reflected[i] else poly))
        return out

    @cached_property
    def _edges(self) -> TilingEdges:
        return self.edge_source()

    def edges(self) -> TilingEdges:
        """Every edge whose midpoint lies within the faces' reach, each once (made on first call)."""
        return self._edges


def tiling(
    name: str,
    *,
    radius: float | None = None,
    min_size: float | None = None,
    max_tiles: int | None = None,
    view=None,
) -> Tiling:
    """The faces of a uniform tiling, or of its dual, around the view centre.

    Parameters
    ----------
    name : str
        ``"{7,3}"``, ``"t{7,3}"``, ``"r{5,4}"``, ``"2t{7,3}"`` (= ``t{3,7}``), ``"rr{7,3}"``,
        ``"tr{7,3}"``, ``"sr{7,3}"``, ``"dual t{7,3}"``, or rings like ``"x7x3o"``
        (:func:`parse_tiling`).
    radius : float, optional
        Keep the faces whose centre lies within this hyperbolic distance of the view centre.
    min_size : float, optional
        Keep the faces whose Euclidean circumradius after the view is at least ``min_size``.
    max_tiles : int, optional
        Bound the work: the faces attached to the ``max_tiles`` {p,q} tiles nearest the view
        centre (whole rings, as :func:`tiler.group.tiles.tiles`) and to the vertices and edges
        they own (:mod:`tiler.group.anchors`); with a radius or min_size as well, both apply.
        Alone, it is the fast path: the faces are written from cached sector programs.
    view : (2, 2) complex or View, optional
        As for :func:`tiler.group.tiles.tiles` (a View of the {p,q} keeps the {p,q} colours).

    Faces come kind by kind (``kinds`` order), each kind in its anchors' ring order.
    """
    tg = parse_triangle(name)
    form, p, q, m, dual = tg if tg is not None else (*parse_tiling(name)[:3], 2, parse_tiling(name)[3])
    if radius is None and min_size is None and max_tiles is None:
        raise ValueError("give radius, min_size or max_tiles (otherwise the tiling is infinite)")
    if m != 2 and (max_tiles is not None or (radius is None and min_size is None)):
        raise ValueError(f"{name!r}: a (p, q, m) triangle group takes radius or min_size (max_tiles is for {{p,q}} families)")
    if max_tiles is not None:
        if int(max_tiles) != max_tiles or max_tiles < 1:
            raise ValueError(f"max_tiles must be an integer >= 1, got {max_tiles!r}")
        max_tiles = int(max_tiles)
    if radius is not None:
        radius = float(radius)
        if not math.isfinite(radius) or radius < 0:
            raise ValueError(f"radius must be a finite number >= 0, got {radius!r}")
    if min_size is not None:
        min_size = float(min_size)
        if not (min_size > 0 and math.isfinite(min_size)):
            raise ValueError(f"min_size must be a positive number, got {min_size!r}")
    spec = _spec(form, p, q, dual, m)
    tri = _tri(p, q, m)
    V, _ = _as_view(view)
    view_arg = view if view is not None else V
    limits = []
    for kd in spec.kinds:
        lim = radius if radius is not None else math.inf
        if min_size is not None:
            lim = min(lim, _min_size_radius(min_size, max(kd.circumradius, 1e-12)))
        limits.append(lim)
    t = _generate(spec, tri, limits, view_arg, max_tiles)
    anchors = t["anchors"]
    kind, refl = t["kind"], t["reflected"]

    def colors() -> tuple[np.ndarray, int]:
        out = np.zeros(len(kind), np.int32)
        aidx = t["anchor_index"]()
        off = 0
        for ki, (kd, mode) in enumerate(zip(spec.kinds, spec.color_mode)):
            sel = kind == ki
            if mode in ("P", "Q") and mode in anchors and np.any(sel):
                src = anchors[mode]
                out[sel] = off + src[3]()[aidx[sel]]
                off += src[4]()
            elif mode == "parity":
                out[sel] = off + refl[sel]
                off += 2
            else:
                out[sel] = off
                off += 1
        return out, off

    reach = max(limits) if limits else -1.0

    def edge_source() -> TilingEdges:
        if reach < 0 or len(kind) == 0:
            z = np.zeros(0, complex)
            return TilingEdges(z, z, np.zeros(0, np.int32))
        if math.isinf(reach):  # max_tiles alone: the edges of the faces' own radius
            reach_f = float(np.max(_dist_to(complex(-V[0, 1] / V[0, 0]), t["centers"])))
        else:
            reach_f = reach
        lim = reach_f + max(k.circumradius for k in spec.kinds)
        return TilingEdges(*_edge_rows(spec, tri, lim, view_arg))

    return Tiling(
        name=spec.name, p=p, q=q, kinds=spec.kinds, a=t["a"], b=t["b"], reflected=refl,
        centers=t["centers"], kind=kind.astype(np.int32, copy=False), ring=t["ring"], view=V, proper=spec.proper,
        vertex_config=spec.vertex_config, edge_length=spec.edge_length,
        color_source=colors, edge_source=edge_source,
    )


@lru_cache(maxsize=64)
def _tri(p: int, q: int, m: int = 2) -> _Triangle:
    return _Triangle(p, q, m)


def coloring(t: Tiling, name: str = "proper") -> tuple[np.ndarray, int]:
    """Colour indices of the faces and their number: ``"proper"`` (``t.colors``), ``"kind"`` (one
    colour per face kind) or ``"ring"`` (the anchor's ring, for a colormap)."""
    if name == "proper":
        return t.colors, t.n_colors
    if name == "kind":
        return t.kind.astype(np.int32), len(t.kinds)
    if name == "ring":
        return t.ring.astype(np.int32), int(t.ring.max()) + 1 if len(t) else 0
    raise ValueError(f"coloring must be one of {', '.join(COLORINGS)}, got {name!r}")

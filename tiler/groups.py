"""The {p,q} group generator: one SU(1,1) matrix per tile, ring by ring, vectorized, culled to the pixel.

Construction (no deduplication).  Ring 0 is the central tile (the regular p-gon centred at 0 with
vertex 0 on the positive real axis); ring n + 1 is every tile sharing a vertex with rings 0..n (the
"vertex layers" hypertiling also uses).  The boundary of rings 0..n is kept as a counterclockwise
cycle of vertices, each with the number ``c`` of tiles already placed around it and one of those
tiles (the one holding the incoming boundary edge).  The ``q − c`` missing tiles around a vertex
are that tile times powers of the rotation about the vertex; runs of vertices with ``q − c = 1``
share one tile.  Every tile of the next ring is produced exactly once, so the only per-tile work is
one 2×2 complex product (and one mod-ℓ integer product for the colouring, see
:mod:`tiler.coloring`).

Which rotation a tile's matrix carries: ``matrices[i]`` maps the central tile's vertex 0 to tile
i's *attaching vertex* — the last (most counterclockwise, seen from the ring's centre) vertex it
shares with the previous ring — and vertex 1 to the vertex before it along the previous ring's
boundary, so a motif's "vertex 0" side always faces the ring's centre.  The central tile (or, with
a view, the tile under the view centre) carries the identity (resp. its own recentring matrix).
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, field

import numpy as np

from core.regular import circumradius, half_edge, inradius, validate_pq
from tiler.coloring import quotient

__all__ = ["Tiles", "tiles", "SYMMETRIES", "generators", "locate"]

SYMMETRIES = ("tile", "rotation", "kaleidoscope")

#: Refuse requests whose tiles would lie where float64 can no longer tell centres apart.
MAX_RADIUS = 30.0
#: Refuse requests that would generate more tiles than this (pass max_tiles to bound the work).
MAX_GENERATED = 30_000_000


@dataclass(frozen=True)
class Tiles:
    """Tiles (or motif copies) of a {p,q} tiling.

    Attributes
    ----------
    matrices : complex ndarray (N, 2, 2)
        ``[[a, b], [conj b, conj a]]`` with ``|a|² − |b|² = 1``: the copy is ``z ↦ g(z)``, or
        ``z ↦ g(conj z)`` where ``reflected``.  The view is *not* included; apply it when drawing.
    centers : complex ndarray (N,)
        Centre of the tile the copy lies in (``g(0)``), without the view.
    depth : int ndarray (N,)
        Ring index of that tile, counted from the tile containing the view centre (ring 0).
    reflected : bool ndarray (N,)
        True for the orientation-reversing copies of the kaleidoscope mode.
    colors : int ndarray (N,)
        Colour of the tile the copy lies in, ``0 .. n_colors − 1``; tiles sharing an edge always
        differ, and the colour belongs to the tile itself (it does not change with the view or when
        the tiling is regenerated around another tile).  Two colours (a checkerboard) when q is
        even; see :mod:`tiler.coloring` for odd q.
    copy : int ndarray (N,)
        Which of the p rotations of the tile the copy is: ``g = T R(2π·copy/p)`` with ``T`` the
        tile's matrix (always 0 in ``tile`` mode).
    tile : int ndarray (N,)
        Index of the tile the copy lies in (copies of one tile are consecutive).
    p, q : int
    symmetry : str
    n_colors : int
    view : complex ndarray (2, 2)
        The view the selection was made for (identity if none was given).
    """

    matrices: np.ndarray
    centers: np.ndarray
    depth: np.ndarray
    reflected: np.ndarray
    colors: np.ndarray
    copy: np.ndarray
    tile: np.ndarray
    p: int
    q: int
    symmetry: str
    n_colors: int
    view: np.ndarray = field(repr=False)

    def __len__(self) -> int:
        return len(self.centers)

    @property
    def a(self) -> np.ndarray:
        """``a`` entries of the matrices (N,)."""
        return self.matrices[:, 0, 0]

    @property
    def b(self) -> np.ndarray:
        """``b`` entries of the matrices (N,)."""
        return self.matrices[:, 0, 1]


# --------------------------------------------------------------------------------------------
# generators


@dataclass(frozen=True)
class Generators:
    """Fixed matrices of the {p,q} group (as ``(a, b)`` pairs) and their images in the colouring quotient.

    ``rot[k]`` = R(2πk/p) (about 0).  ``pivot`` = rotation about vertex 0 by 2π/q, in the
    direction that takes vertex 1 to vertex p − 1; then R(2π/p)·pivot is a half-turn.
    ``step_a[s, j], step_b[s, j]`` = R(2πs/p)·pivot^j for j = 0 .. q − 1.
    ``step_phi[s, j]`` = its image (4 ints mod ℓ).
    """

    p: int
    q: int
    rot: np.ndarray
    pivot: tuple[complex, complex]
    step_a: np.ndarray
    step_b: np.ndarray
    step_phi: np.ndarray
    vertices: np.ndarray
    R: float
    rho: float
    half: float


def _mul(a1, b1, a2, b2):
    """(a1, b1)·(a2, b2) for SU(1,1) matrices stored as their first rows."""
    return a1 * a2 + b1 * np.conj(b2), a1 * b2 + b1 * np.conj(a2)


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
    Q = quotient(p, q)
    ell = Q.prime
    X, Y = Q.X, Q.Y
    powX = [(1, 0, 0, 1)]
    for _ in range(p - 1):
        powX.append(_imul(powX[-1], X, ell))
    powY = [(1, 0, 0, 1)]
    for _ in range(q - 1):
        powY.append(_imul(powY[-1], Y, ell))
    step_phi = np.array([[_imul(powX[si], powY[ji], ell) for ji in range(q)] for si in range(p)], dtype=np.int64)
    g = Generators(p, q, rot, (pa, pb), step_a, step_b, step_phi, vertices, R, rho, half)
    _GEN_CACHE[(p, q)] = g
    return g


def _imul(m, n, ell):
    return (
        (m[0] * n[0] + m[1] * n[2]) % ell,
        (m[0] * n[1] + m[1] * n[3]) % ell,
        (m[2] * n[0] + m[3] * n[2]) % ell,
        (m[2] * n[1] + m[3] * n[3]) % ell,
    )


def _phi_mul(f, step, ell):
    """Products of mod-ℓ matrices stored as (n, 4) int arrays."""
    out = np.empty_like(f)
    out[:, 0] = (f[:, 0] * step[:, 0] + f[:, 1] * step[:, 2]) % ell
    out[:, 1] = (f[:, 0] * step[:, 1] + f[:, 1] * step[:, 3]) % ell
    out[:, 2] = (f[:, 2] * step[:, 0] + f[:, 3] * step[:, 2]) % ell
    out[:, 3] = (f[:, 2] * step[:, 1] + f[:, 3] * step[:, 3]) % ell
    return out


# --------------------------------------------------------------------------------------------
# locating the tile under a point


def locate(p: int, q: int, z: complex, max_steps: int = 100_000) -> tuple[complex, complex, tuple[int, int, int, int]]:
    """The tile containing the point z: ``(a, b, phi)`` with ``(a, b)`` its matrix (first row) and phi
    its image in the colouring quotient.  The matrix is a product of neighbour steps
    ``R(2πk/p)·pivot`` (so the tile's rotation is the walk's, not the ring convention)."""
    g = generators(p, q)
    ell = quotient(p, q).prime
    a, b = 1 + 0j, 0j
    phi = (1, 0, 0, 1)
    # neighbour centres seen from the central tile: step k = R(2πk/p)·pivot maps 0 to nb[k]
    na, nb = g.step_a[:, 1], g.step_b[:, 1]
    nbr = nb / np.conj(na)
    w = complex(z)
    for _ in range(max_steps):
        # distance ratio test: compare pseudo-distances |w − c|² / (1 − |c|²) (monotone in distance
        # for fixed w) between the centre 0 and the neighbours' centres
        d0 = abs(w) ** 2
        dn = np.abs(w - nbr) ** 2 / np.abs(1 - np.conj(nbr) * w) ** 2
        k = int(np.argmin(dn))
        if dn[k] >= d0 * (1 - 1e-12):
            return a, b, phi
        sa, sb = complex(na[k]), complex(nb[k])
        a, b = a * sa + b * sb.conjugate(), a * sb + b * sa.conjugate()
        n = abs(a) ** 2 - abs(b) ** 2
        if n > 0:
            a, b = a / math.sqrt(n), b / math.sqrt(n)
        phi = _imul(phi, tuple(int(v) for v in g.step_phi[k, 1]), ell)
        # w ← step⁻¹(w)
        w = (sa.conjugate() * w - sb) / (-sb.conjugate() * w + sa)
    raise ValueError(f"could not locate the tile under {z!r} within {max_steps} steps")


# --------------------------------------------------------------------------------------------
# ring generation


def _dist_to(c: complex, z: np.ndarray) -> np.ndarray:
    """Hyperbolic distance from c to each z (boundary-safe form)."""
    az = np.abs(z)
    num = np.abs(z - c)
    den = np.sqrt((1 - az) * (1 + az) * (1 - abs(c)) * (1 + abs(c)))
    return 2 * np.arcsinh(num / den)


def _min_size_radius(min_size: float, R: float) -> float:
    """Hyperbolic distance from the view centre within which a tile's Euclidean circumradius ≥ min_size.

    A hyperbolic disc of radius R centred at distance d from 0 has Euclidean radius
    ``(1 − x²) t / (1 − x² t²)`` with ``x = tanh(d/2)``, ``t = tanh(R/2)``, decreasing in d.
    """
    t = math.tanh(0.5 * R)
    s = float(min_size)
    if s > t:
        return -1.0
    # 1 − x² = s (1 − t²) / (t (1 − s t)); d = log((1 + x)² / (1 − x²))
    one_minus_x2 = s * (1 - t * t) / (t * (1 - s * t))
    x = math.sqrt(max(0.0, 1 - one_minus_x2))
    return math.log((1 + x) ** 2 / one_minus_x2)


def _rings(g: Generators, c: complex, radius: float | None, max_tiles: int | None):
    """Generate rings around the central tile until the stopping rule; return per-tile arrays.

    c is the view centre in the central tile's frame (inside the central tile).  Returns
    (a, b, phi, depth, dist) with the tiles in ring order.
    """
    p, q = g.p, g.q
    ell = quotient(p, q).prime
    a_parts = [np.array([1 + 0j])]
    b_parts = [np.array([0j])]
    phi_parts = [np.array([[1, 0, 0, 1]], dtype=np.int64)]
    total = 1
    # boundary of ring 0: the central tile's vertices, incoming edge (s−1 → s), one tile each
    Ba = np.full(p, 1 + 0j)
    Bb = np.zeros(p, dtype=complex)
    Bphi = np.tile(np.array([1, 0, 0, 1], dtype=np.int64), (p, 1))
    Bs = np.arange(p, dtype=np.int64)
    Bc = np.ones(p, dtype=np.int64)
    reach = g.half - g.rho  # a tile outside the boundary has its centre ≥ min vertex dist − this away
    depth = 0
    vr = math.tanh(0.5 * g.R)
    while True:
        if max_tiles is not None and total >= max_tiles:
            break
        if radius is not None:
            vz = _vertex_points(Ba, Bb, Bs, g, vr)
            if np.min(_dist_to(c, vz)) - reach > radius:
                break
        n_out = q - Bc
        key = np.flatnonzero(n_out >= 2)
        if len(key) == 0:  # pragma: no cover - impossible for hyperbolic {p,q}
            raise RuntimeError("degenerate ring boundary")
        run = np.diff(key, prepend=key[-1] - len(Bc))
        per = n_out[key] - 1
        total_new = int(per.sum())
        if total + total_new > MAX_GENERATED:
            raise ValueError(
                f"this request would generate more than {MAX_GENERATED} tiles; pass max_tiles (or a smaller radius / larger min_size)"
            )
        src = np.repeat(key, per)
        start = np.cumsum(per) - per
        jj = np.arange(total_new) - np.repeat(start, per) + 1  # 1 .. n_out-1
        kk = np.where(jj == 1, np.repeat(run, per), 0)  # edges shared with the previous ring
        s = Bs[src]
        sa = g.step_a[s, jj]
        sb = g.step_b[s, jj]
        Ia, Ib = Ba[src], Bb[src]
        Ta = Ia * sa + Ib * np.conj(sb)
        Tb = Ia * sb + Ib * np.conj(sa)
        Tphi = _phi_mul(Bphi[src], g.step_phi[s, jj], ell)
        m = p - kk - 1  # chain length (new vertices) of each tile
        if np.any(m < 1):  # pragma: no cover - would mean a tile closing a notch
            raise RuntimeError("unexpected ring structure")
        depth += 1
        a_parts.append(Ta)
        b_parts.append(Tb)
        phi_parts.append(Tphi)
        total += total_new
        # next boundary: tile t emits its chain vertices k+2 .. p−1 (m − 1 of them)
        emit = m - 1
        nB = int(emit.sum())
        tsrc = np.repeat(np.arange(total_new), emit)
        estart = np.cumsum(emit) - emit
        idx = np.arange(nB) - np.repeat(estart, emit) + np.repeat(kk, emit) + 2
        cnt = np.ones(nB, dtype=np.int64)
        # the last vertex (p − 1) of each emitting tile is shared with the following tiles whose
        # chain is that single vertex, and with the next emitting tile
        emitters = np.flatnonzero(emit > 0)
        gap = np.diff(emitters, append=emitters[0] + total_new) - 1
        last_pos = estart[emitters] + emit[emitters] - 1
        cnt[last_pos] = 2 + gap
        Ba, Bb, Bphi = Ta[tsrc], Tb[tsrc], Tphi[tsrc]
        Bs, Bc = idx, cnt
        if np.any(Bc > q):  # pragma: no cover
            raise RuntimeError("ring boundary count exceeds q")
    a = np.concatenate(a_parts)
    b = np.concatenate(b_parts)
    phi = np.concatenate(phi_parts)
    sizes = [len(x) for x in a_parts]
    dep = np.repeat(np.arange(len(sizes), dtype=np.int32), sizes)
    return a, b, phi, dep


def _vertex_points(Ba, Bb, Bs, g: Generators, vr: float) -> np.ndarray:
    v = g.vertices[Bs % g.p]
    return (Ba * v + Bb) / (np.conj(Bb) * v + np.conj(Ba))


# --------------------------------------------------------------------------------------------
# public entry point


def _as_view(view) -> tuple[np.ndarray, tuple[int, int, int, int] | None]:
    """(matrix, colour offset) from None, an SU(1,1) matrix, or an object with ``matrix``/``offset``."""
    if view is None:
        return np.eye(2, dtype=complex), None
    offset = getattr(view, "offset", None)
    mat = getattr(view, "matrix", view)
    m = np.asarray(mat, dtype=complex)
    if m.shape != (2, 2) or not np.all(np.isfinite(m)):
        raise ValueError(f"view must be a finite 2x2 SU(1,1) matrix, got shape {m.shape}")
    a, b = m[0, 0], m[0, 1]
    det = abs(a) ** 2 - abs(b) ** 2
    if not (abs(m[1, 0] - np.conj(b)) <= 1e-9 * abs(a) and abs(m[1, 1] - np.conj(a)) <= 1e-9 * abs(a)) or det <= 0:
        raise ValueError("view must have the SU(1,1) form [[a, b], [conj b, conj a]] with |a|^2 - |b|^2 > 0")
    s = 1 / math.sqrt(det)
    return np.array([[a * s, b * s], [np.conj(b) * s, np.conj(a) * s]]), offset


def tiles(
    p: int,
    q: int,
    *,
    radius: float | None = None,
    min_size: float | None = None,
    max_tiles: int | None = None,
    view=None,
    symmetry: str = "tile",
) -> Tiles:
    """Generate the tiles of the {p,q} tiling (or the motif copies of a symmetry mode).

    Parameters
    ----------
    p, q : int
        p-gons, q at each vertex; needs p, q ≥ 3 and (p − 2)(q − 2) > 4.
    radius : float, optional
        Keep exactly the tiles whose centre is within hyperbolic distance ``radius`` of the view
        centre (the point the view maps to 0).
    min_size : float, optional
        Keep every tile whose Euclidean circumradius on the disc, after the view, is at least
        ``min_size`` (e.g. 1 px over the disc's radius in px).  Equivalent to a radius, since the
        size decreases with the distance from the view centre.
    max_tiles : int, optional
        Bound the work: whole rings are generated outward until ``max_tiles`` tiles exist; the last
        ring is cut to the tiles nearest the view centre (ties by generation order).
    view : (2, 2) complex array or View, optional
        The Möbius map applied to the whole tiling when drawing.  Tiles are selected and culled as
        they appear after it, but the returned matrices do not include it.  A
        :class:`tiler.view.View` also carries the colour offset of its recentrings.
    symmetry : {"tile", "rotation", "kaleidoscope"}
        One copy per tile; p copies (the rotations R(2πk/p) of the tile's matrix); or 2p copies,
        the p rotations followed by the same p flagged ``reflected`` (``z ↦ g(conj z)``).

    When several limits are given a tile must satisfy all of them (``max_tiles`` last).  Ring 0 is
    the tile under the view centre; tiles come out ring by ring, each ring counterclockwise.
    """
    g = generators(p, q)
    p, q = g.p, g.q
    if symmetry not in SYMMETRIES:
        raise ValueError(f"symmetry must be one of {', '.join(SYMMETRIES)}, got {symmetry!r}")
    if radius is None and min_size is None and max_tiles is None:
        raise ValueError("give at least one of radius, min_size or max_tiles (otherwise the tiling is infinite)")
    limit = None
    if radius is not None:
        radius = float(radius)
        if not math.isfinite(radius) or radius < 0:
            raise ValueError(f"radius must be a finite number >= 0, got {radius!r}")
        limit = radius
    if min_size is not None:
        min_size = float(min_size)
        if not (min_size > 0 and math.isfinite(min_size)):
            raise ValueError(f"min_size must be a positive number, got {min_size!r}")
        r2 = _min_size_radius(min_size, g.R)
        limit = r2 if limit is None else min(limit, r2)
    if max_tiles is not None:
        if int(max_tiles) != max_tiles or max_tiles < 0:
            raise ValueError(f"max_tiles must be an integer >= 0, got {max_tiles!r}")
        max_tiles = int(max_tiles)
    if limit is not None and limit > MAX_RADIUS:
        raise ValueError(f"radius {limit:.3g} is beyond float64's reach on the disc (at most {MAX_RADIUS}); pan with a view instead")
    V, offset = _as_view(view)
    Q = quotient(p, q)
    ell = Q.prime

    # recentre: the tile G containing the view centre, and the centre in G's frame
    centre = complex(-V[0, 1] / V[0, 0])
    Ga, Gb, Gphi = locate(p, q, centre)
    c = (np.conj(Ga) * centre - Gb) / (-np.conj(Gb) * centre + Ga)

    if (limit is not None and limit < 0) or max_tiles == 0:
        a = b = np.zeros(0, complex)
        phi = np.zeros((0, 4), np.int64)
        dep = np.zeros(0, np.int32)
    else:
        a, b, phi, dep = _rings(g, complex(c), limit, max_tiles)
        centers_local = b / np.conj(a)
        keep = None
        if limit is not None:
            d = _dist_to(complex(c), centers_local)
            keep = d <= limit
        if max_tiles is not None and (keep is None and len(a) > max_tiles or keep is not None and keep.sum() > max_tiles):
            if keep is None:
                keep = np.ones(len(a), bool)
            # cut the last ring(s) to the nearest tiles
            d = _dist_to(complex(c), centers_local)
            idx = np.flatnonzero(keep)
            order = np.lexsort((idx, d[idx], dep[idx]))
            chosen = np.sort(idx[order[:max_tiles]])
            keep = np.zeros(len(a), bool)
            keep[chosen] = True
        if keep is not None:
            a, b, phi, dep = a[keep], b[keep], phi[keep], dep[keep]
        # to the tiling frame: G · M
        a, b = Ga * a + Gb * np.conj(b), Ga * b + Gb * np.conj(a)
        gphi = np.array(Gphi, dtype=np.int64)
        if offset is not None:
            gphi = np.array(_imul(tuple(int(v) for v in offset), tuple(int(v) for v in gphi), ell), dtype=np.int64)
        phi = _phi_mul(np.broadcast_to(gphi, phi.shape).copy(), phi, ell) if len(phi) else phi
    colors = Q.colors(phi[:, 0], phi[:, 2]) if len(phi) else np.zeros(0, np.int32)
    n = len(a)
    copies = {"tile": 1, "rotation": p, "kaleidoscope": 2 * p}[symmetry]
    tile_idx = np.repeat(np.arange(n), copies)
    if copies == 1:
        copy = np.zeros(n, np.int32)
        reflected = np.zeros(n, bool)
        ca, cb = a, b
    else:
        k = np.tile(np.arange(p), copies // p)
        copy = np.tile(k, n).astype(np.int32)
        reflected = np.tile(np.arange(copies) >= p, n)
        e = g.rot[copy]
        ca = a[tile_idx] * e
        cb = b[tile_idx] * np.conj(e)
    mats = np.empty((len(ca), 2, 2), dtype=complex)
    mats[:, 0, 0] = ca
    mats[:, 0, 1] = cb
    mats[:, 1, 0] = np.conj(cb)
    mats[:, 1, 1] = np.conj(ca)
    centers = b / np.conj(a)
    return Tiles(
        matrices=mats,
        centers=centers[tile_idx] if copies > 1 else centers,
        depth=dep[tile_idx] if copies > 1 else dep,
        reflected=reflected,
        colors=colors[tile_idx] if copies > 1 else colors,
        copy=copy,
        tile=tile_idx,
        p=p,
        q=q,
        symmetry=symmetry,
        n_colors=Q.n_colors,
        view=V,
    )

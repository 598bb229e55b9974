"""The {p,q} group generator: one SU(1,1) matrix per tile, ring by ring, vectorized, culled to the pixel.

:func:`tiles` selects tiles around the view centre from the ring program of :mod:`tiler.group.rings`
(no deduplication: every tile is produced once) and returns their matrices, centres, rings and
colours (:mod:`tiler.group.coloring`).  Which of a tile's p rotations its matrix carries: vertex 0 of the
central tile goes to the tile's attaching vertex, the last (counterclockwise, seen from ring 0)
of the vertices it shares with earlier rings (see :mod:`tiler.group.rings`), so a motif's vertex-0
side faces the ring's centre.  With a view, ring 0
is the tile under the view centre and carries the matrix :func:`locate` finds for it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from core.disc import compose_rows, mobius_rows
from tiler.group.coloring import quotient
from tiler.group.coloring import mod_mul
from tiler.group.rings import MAX_GENERATED, TooManyTiles, generators, program
from tiler.group.rings import nearest_k as _nearest_k

__all__ = ["Tiles", "tiles", "SYMMETRIES", "generators", "locate"]

from core.fit import SYMMETRIES  # noqa: E402  (re-exported: the placements core fits motifs into)

#: Refuse requests whose tiles would lie where float64 can no longer tell centres apart.
MAX_RADIUS = 30.0


@dataclass(frozen=True)
class Tiles:
    """Tiles (or motif copies) of a {p,q} tiling.

    Attributes
    ----------
    a, b : complex ndarray (N,)
        First row of each copy's SU(1,1) matrix ``g = [[a, b], [conj b, conj a]]``,
        ``|a|² − |b|² = 1``; the copy is ``z ↦ g(z)``, or ``z ↦ g(conj z)`` where ``reflected``.
        The view is *not* included; apply it when drawing.
    matrices : complex ndarray (N, 2, 2)
        The same matrices in full (built on first access).
    centers : complex ndarray (N,)
        Centre of the tile the copy lies in (``T(0)``), without the view.
    depth : int32 ndarray (N,)
        Ring index of that tile, counted from the tile containing the view centre (ring 0); ring
        n + 1 is every tile sharing a vertex with rings 0..n.
    reflected : bool ndarray (N,)
        True for the orientation-reversing copies of the kaleidoscope mode.
    colors : int32 ndarray (N,)
        (Computed on first access.)  Colour of the tile the copy lies in, ``0 .. n_colors − 1``; tiles sharing an edge always
        differ, and the colour belongs to the tile itself (it does not change with the view or when
        the tiling is regenerated around another tile).  A checkerboard (2 colours) when q is even;
        see :mod:`tiler.group.coloring` for odd q.  The central tile has colour 0.
    copy : int32 ndarray (N,)
        Which rotation of the tile the copy is: ``g = T R(2π·copy/p)``, ``T`` the tile's matrix
        (always 0 in ``tile`` mode).
    tile : int32 ndarray (N,)
        Index of the tile the copy lies in (copies of one tile are consecutive: the p rotations,
        then in kaleidoscope mode the same p reflected).
    p, q : int
    symmetry : str
    n_colors : int
        (Computed on first access.)
    view : complex ndarray (2, 2)
        The view the selection was made for (identity if none was given).
    """

    a: np.ndarray
    b: np.ndarray
    centers: np.ndarray
    depth: np.ndarray
    reflected: np.ndarray
    copy: np.ndarray
    tile: np.ndarray
    p: int
    q: int
    symmetry: str
    view: np.ndarray = field(repr=False)
    #: computes ``colors``; the colouring quotient is a search the geometry alone never needs
    color_source: Callable[[], np.ndarray] = field(repr=False, compare=False)

    def __len__(self) -> int:
        return len(self.a)

    def _repr_png_(self) -> bytes:
        """PNG of the tiles (coloured, with their edges) for Jupyter, drawn offscreen by the renderer."""
        from tiler.group import display

        return display.png(self)

    @cached_property
    def colors(self) -> np.ndarray:
        """Colour of each copy's tile, int32 (N,) (see the class docstring)."""
        return self.color_source()

    @cached_property
    def n_colors(self) -> int:
        """Number of colours of the tiling's colouring."""
        return quotient(self.p, self.q).n_colors

    @cached_property
    def matrices(self) -> np.ndarray:
        """The SU(1,1) matrices, complex (N, 2, 2)."""
        m = np.empty((len(self.a), 2, 2), dtype=complex)
        m[:, 0, 0] = self.a
        m[:, 0, 1] = self.b
        m[:, 1, 0] = np.conj(self.b)
        m[:, 1, 1] = np.conj(self.a)
        return m


# --------------------------------------------------------------------------------------------
# locating the tile under a point


def locate(p: int, q: int, z: complex, max_steps: int = 100_000) -> tuple[complex, complex, tuple[int, int, int, int]]:
    """The tile containing the point z: ``(a, b, phi)`` with ``(a, b)`` its matrix (first row) and phi
    its image in the colouring quotient.  The matrix is a product of neighbour steps
    ``R(2πk/p)·pivot`` (so the tile's rotation is the walk's, not the ring convention)."""
    a, b, steps = _walk(p, q, z, max_steps)
    return a, b, _walk_phi(p, q, steps)


def _walk_phi(p: int, q: int, steps) -> tuple[int, int, int, int]:
    """Image in the colouring quotient of the product of neighbour steps R(2πk/p)·pivot, k in steps."""
    phi = (1, 0, 0, 1)
    if steps:
        ell = quotient(p, q).prime
        sp = generators(p, q).step_phi
        for k in steps:
            phi = mod_mul(phi, tuple(int(v) for v in sp[k, 1]), ell)
    return phi


def _walk(p: int, q: int, z: complex, max_steps: int = 100_000) -> tuple[complex, complex, list[int]]:
    """:func:`locate` without the colouring: the tile's matrix and the walk's steps k."""
    g = generators(p, q)
    a, b = 1 + 0j, 0j
    steps: list[int] = []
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
            return a, b, steps
        sa, sb = complex(na[k]), complex(nb[k])
        # (no renormalization: for large |a| the computed |a|² − |b|² is noisier than the product)
        a, b = a * sa + b * sb.conjugate(), a * sb + b * sa.conjugate()
        steps.append(k)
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


def _beyond(c: complex, rot: np.ndarray, vz: np.ndarray, reach: float) -> bool:
    """Whether every rotation ``rot[k] · vz`` (``rot[k] = e^{2πik/p}``) of one sector's boundary lies farther than ``reach`` from c.

    The distance from c to a point of fixed modulus grows with their angle, so of the p
    rotations of each point only the one nearest c's argument can be the nearest: O(len(vz))
    work and memory, where the p × len(vz) points of all sectors would be 10⁹ for {1000,1000}.
    Points that rounding puts on or outside the rim are infinitely far.
    """
    p = len(rot)
    if abs(c) > 0:
        k = np.rint((np.angle(c) - np.angle(vz)) * (p / (2 * np.pi))).astype(np.int64) % p
        vz = rot[k] * vz
    with np.errstate(invalid="ignore", divide="ignore"):
        d = _dist_to(c, vz)
    d = np.where(np.isnan(d), np.inf, d)
    return bool(np.min(d) > reach)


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


def _nearest_in_ring(g, prog, r: int, c: complex, k: int) -> np.ndarray:
    """(p, m) mask of the k tiles of a ring nearest the view centre c (ties: by sector, then order).

    With c = 0 the p sectors are congruent, so the order of sector 0 decides: the nearest k//p
    tiles of sector 0 in every sector, and the next one in the first k % p sectors.
    """
    p = g.p
    ring = prog.ring(r)
    sa, sb = ring.a, ring.b
    m = ring.m
    mask = np.zeros((p, m), bool)
    if c == 0:
        order = prog.nearest(r, min(m, k // p + 1))
        full = order[: k // p]
        mask[:, full] = True
        if k % p:
            mask[: k % p, order[k // p]] = True
        return mask
    cen = g.rot2[:, None] * (sb / np.conj(sa))[None, :]
    mask.ravel()[_nearest_k(_dist_to(c, cen.ravel()), k)] = True
    return mask


def _assemble(g, prog, sec, cut):
    """All sectors of rings 0..len(sec)−1 (the last one masked by cut): a, b, depth, and the layout
    ``(sizes, cols, sub)`` (tiles per ring; the cut ring's columns kept and their mask) that
    :func:`_assemble_colors` follows."""
    p = g.p
    n_rings = len(sec)
    sizes = [1] + [p * len(sec[k][0]) for k in range(1, n_rings)]
    cols = sub = None
    if cut is not None:
        sizes[-1] = int(np.count_nonzero(cut))
        cols = np.flatnonzero(cut.any(axis=0))
        sub = cut[:, cols]
    total = sum(sizes)
    a = np.empty(total, complex)
    b = np.empty(total, complex)
    dep = np.empty(total, np.int32)
    a[0], b[0], dep[0] = 1, 0, 0
    e = g.rot[:, None]
    off = 1
    for k in range(1, n_rings):
        sa, sb = sec[k]
        n = sizes[k]
        if cut is not None and k == n_rings - 1:
            a[off:] = (e * sa[cols][None, :])[sub]
            b[off:] = (e * sb[cols][None, :])[sub]
        else:
            np.multiply(e, sa[None, :], out=a[off:off + n].reshape(p, -1))
            np.multiply(e, sb[None, :], out=b[off:off + n].reshape(p, -1))
        dep[off:off + n] = k
        off += n
    return a, b, dep, (sizes, cols, sub)


def _assemble_colors(p: int, prog, layout, table: np.ndarray) -> np.ndarray:
    """Colours of the tiles :func:`_assemble` laid out, in the same order."""
    sizes, cols, sub = layout
    n_rings = len(sizes)
    colors = np.empty(sum(sizes), np.int32)
    colors[0] = table[0, prog.points(0)[0]]
    off = 1
    for k in range(1, n_rings):
        points = prog.points(k)
        n = sizes[k]
        if cols is not None and k == n_rings - 1:
            colors[off:] = table[:, points[cols]][sub]
        else:
            colors[off:off + n].reshape(p, -1)[:] = table[:, points]
        off += n
    return colors


def _color_source(p: int, q: int, prog, offset, steps, layout, keep, tile_idx) -> Callable[[], np.ndarray]:
    """The deferred colouring of one :func:`tiles` result: the same selection, applied to colours."""

    def colors() -> np.ndarray:
        if layout is None:
            out = np.zeros(0, np.int32)
        else:
            ell = quotient(p, q).prime
            Gphi = _walk_phi(p, q, steps)
            lead = mod_mul(tuple(int(v) for v in offset), Gphi, ell) if offset is not None else Gphi
            out = _assemble_colors(p, prog, layout, prog.color_table(lead))
            if keep is not None:
                out = out[keep]
        return out if tile_idx is None else out[tile_idx]

    return colors


def _recentre(g, prog, V: np.ndarray) -> tuple[complex, complex, list[int], complex]:
    """The tile G containing the view centre (first row, walk steps) and the view centre in G's frame."""
    centre = complex(-V[0, 1] / V[0, 0])
    if abs(centre) < prog.inner:
        return 1 + 0j, 0j, [], centre
    Ga, Gb, steps = _walk(g.p, g.q, centre)
    return Ga, Gb, steps, complex(mobius_rows(np.conj(Ga), -Gb, centre))


def _select_rings(g, prog, c: complex, limit: float | None, max_tiles: int | None):
    """Sector-0 matrices of rings 0..n (about G) by the stopping rule of :func:`tiles`, and the
    (p, m) mask of the last ring's tiles kept when only ``max_tiles`` cuts it (else None)."""
    sec = [(prog.rings[0].a, prog.rings[0].b)]
    r = 0
    reach = g.half - g.rho  # a tile outside the boundary has its centre ≥ (min vertex dist − reach) away
    while True:
        if max_tiles is not None and prog.totals[r] >= max_tiles:
            break
        if limit is not None:
            ring = prog.rings[r]
            pa, pb = sec[r]
            ta, tb = pa[ring.btile], pb[ring.btile]
            v = g.vertices[ring.bvert]
            vz = mobius_rows(ta, tb, v)
            if _beyond(c, g.rot2, vz, reach + limit):
                break
        r += 1
        ring = prog.ring(r)
        sec.append((ring.a, ring.b))
    cut = None
    if limit is None and max_tiles is not None and prog.totals[r] > max_tiles:
        # only max_tiles cuts the last ring
        cut = _nearest_in_ring(g, prog, r, c, max_tiles - prog.totals[r - 1])
    return sec, cut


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
        :class:`tiler.group.view.View` also carries the colour offset of its recentrings.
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
        if max_tiles > MAX_GENERATED:
            raise ValueError(f"max_tiles must be at most {MAX_GENERATED:,}, got {max_tiles:,}")
    if limit is not None and limit > MAX_RADIUS:
        raise ValueError(f"radius {limit:.3g} is beyond float64's reach on the disc (at most {MAX_RADIUS}); pan with a view instead")
    if limit is not None and max_tiles is None:
        # tiles within the radius ≈ disc area / tile area (Gauss–Bonnet: (p − 2)π − 2πp/q)
        estimate = 2 * math.pi * (math.cosh(limit) - 1) / (math.pi * ((p - 2) - 2 * p / q))
        if estimate > 2 * MAX_GENERATED:
            raise TooManyTiles(
                f"about {estimate:.2g} tiles lie within radius {limit:.3g}; more than {MAX_GENERATED:,} "
                "tiles per call: ask for fewer (a smaller radius, a larger min_size, or max_tiles)"
            )
    V, offset = _as_view(view)

    prog = program(p, q)
    Ga, Gb, steps, c = _recentre(g, prog, V)
    cut = keep = layout = None  # (p, m) mask of the last ring's tiles kept / mask of the radius selection
    if (limit is not None and limit < 0) or max_tiles == 0:
        n_rings = 0
        a = b = np.zeros(0, complex)
        dep = np.zeros(0, np.int32)
    else:
        sec, cut = _select_rings(g, prog, c, limit, max_tiles)
        n_rings = len(sec)
        a, b, dep, layout = _assemble(g, prog, sec, cut)
        if limit is not None:
            # the radius (and then max_tiles: whole rings first, the last one cut to the nearest)
            d = _dist_to(c, b / np.conj(a))
            keep = d <= limit
            if max_tiles is not None and np.count_nonzero(keep) > max_tiles:
                idx = np.flatnonzero(keep)
                cum = np.cumsum(np.bincount(dep[idx], minlength=n_rings))
                last = int(np.searchsorted(cum, max_tiles, side="left"))
                inner = idx[dep[idx] < last]
                cand = idx[dep[idx] == last]
                chosen = cand[np.lexsort((cand, d[cand]))[: max_tiles - len(inner)]]
                keep = np.zeros(len(a), bool)
                keep[inner] = True
                keep[chosen] = True
            a, b, dep = a[keep], b[keep], dep[keep]
        if not (Ga == 1 and Gb == 0):
            a, b = compose_rows(Ga, Gb, a, b)
    centers = b / np.conj(a)
    n = len(a)
    copies = {"tile": 1, "rotation": p, "kaleidoscope": 2 * p}[symmetry]
    if copies == 1:
        tile_idx = np.arange(n, dtype=np.int32)
        copy = np.zeros(n, np.int32)
        reflected = np.zeros(n, bool)
        copy_idx = None
    else:
        tile_idx = np.repeat(np.arange(n, dtype=np.int32), copies)
        copy = np.tile(np.arange(copies, dtype=np.int32) % p, n)
        reflected = np.tile(np.arange(copies) >= p, n)
        rot = g.rot[copy]
        a = a[tile_idx] * rot
        b = b[tile_idx] * np.conj(rot)
        centers, dep = centers[tile_idx], dep[tile_idx]
        copy_idx = tile_idx
    return Tiles(
        a=a,
        b=b,
        centers=centers,
        depth=dep,
        reflected=reflected,
        copy=copy,
        tile=tile_idx,
        p=p,
        q=q,
        symmetry=symmetry,
        view=V,
        color_source=_color_source(p, q, prog, offset, steps, layout, keep, copy_idx),
    )

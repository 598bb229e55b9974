"""Views of a {p,q} tiling: Möbius pans and rotations kept small by recentring, renormalized each step.

A view is an SU(1,1) map ``V`` applied to the whole tiling.  Since every tile symmetry ``G`` maps
the tiling onto itself, ``V`` and ``V·G`` draw the same picture; :func:`recenter` picks the ``G``
whose tile contains the view centre ``V⁻¹(0)``, so the residual view ``V·G`` has its centre in the
central tile and stays a well-conditioned matrix however far one pans.  The colours of
:func:`tiler.group.tiles.tiles` belong to the tiles, so a :class:`View` also remembers the colour
quotient image of the accumulated ``G`` (``offset``) and passes it on: recentring never changes a
colour on screen.
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from core.regular import inradius
from tiler.group.coloring import mod_mul, quotient
from tiler.group.tiles import locate
from tiler.group.rings import generators

__all__ = ["View", "recenter"]


def _su11(a: complex, b: complex) -> np.ndarray:
    return np.array([[a, b], [b.conjugate(), a.conjugate()]], dtype=complex)


def _normalize(a: complex, b: complex) -> tuple[complex, complex]:
    n = (abs(a) - abs(b)) * (abs(a) + abs(b))
    if not n > 0:
        raise ValueError("matrix is not in SU(1,1) (|a|^2 - |b|^2 <= 0)")
    s = 1.0 / math.sqrt(n)
    return a * s, b * s


def _first_row(m) -> tuple[complex, complex]:
    m = np.asarray(getattr(m, "matrix", m), dtype=complex)
    if m.shape != (2, 2):
        raise ValueError(f"expected a 2x2 SU(1,1) matrix, got shape {m.shape}")
    # project onto the [[a, b], [conj b, conj a]] form
    a = 0.5 * (complex(m[0, 0]) + complex(m[1, 1]).conjugate())
    b = 0.5 * (complex(m[0, 1]) + complex(m[1, 0]).conjugate())
    return _normalize(a, b)


def recenter(view, p: int, q: int) -> tuple[np.ndarray, np.ndarray]:
    """Split a view as ``view = residual · tile⁻¹``.

    Returns ``(tile, residual)``: ``tile`` is the matrix of the tile containing the view centre
    ``view⁻¹(0)`` (a symmetry of the tiling), ``residual = view · tile`` (renormalized), whose
    centre lies in the central tile.  Drawing the tiling with ``residual`` gives the same picture
    as with ``view``; regenerate with ``tiles(..., view=residual)`` after large pans.
    """
    a, b = _first_row(view)
    ga, gb, _ = locate(p, q, -b / a)
    ra, rb = _normalize(a * ga + b * gb.conjugate(), a * gb + b * ga.conjugate())
    return _su11(ga, gb), _su11(ra, rb)


class View:
    """A pan/rotate view of the {p,q} tiling that never drifts and never grows.

    ``matrix`` is the residual SU(1,1) view (its centre always in the central tile); ``offset`` is
    the colour-quotient image of the tile symmetry absorbed by recentring.  Pass the View itself as
    ``tiles(..., view=v)`` so colours stay attached to the tiles.

    Parameters
    ----------
    p, q : int
    matrix : (2, 2) complex, optional
        Initial view (identity by default).
    """

    def __init__(self, p: int, q: int, matrix=None) -> None:
        g = generators(p, q)
        self.p, self.q = g.p, g.q
        self._ell = quotient(self.p, self.q).prime
        self._inner = math.tanh(0.5 * inradius(self.p, self.q))
        self._a, self._b = (1 + 0j, 0j) if matrix is None else _first_row(matrix)
        self.offset: tuple[int, int, int, int] = (1, 0, 0, 1)
        self.recentrings = 0
        self._recenter()

    @property
    def matrix(self) -> np.ndarray:
        """The residual view as a (2, 2) complex SU(1,1) matrix."""
        return _su11(self._a, self._b)

    @property
    def center(self) -> complex:
        """The view centre ``V⁻¹(0)`` in tiling coordinates of the residual (inside the central tile)."""
        return -self._b / self._a

    def compose(self, m) -> "View":
        """Apply the Möbius map ``m`` after the current view (``V ← m·V``), renormalize, recentre."""
        ma, mb = m if isinstance(m, tuple) else _first_row(m)
        a, b = self._a, self._b
        self._a, self._b = _normalize(ma * a + mb * b.conjugate(), ma * b + mb * a.conjugate())
        if abs(self._b) > self._inner * abs(self._a):
            self._recenter()
        return self

    def pan(self, z: complex) -> "View":
        """Move the picture so that what was at the disc centre goes to ``z`` (|z| < 1)."""
        z = complex(z)
        if not abs(z) < 1:
            raise ValueError(f"pan target must lie inside the unit disc, got {z!r}")
        s = 1.0 / math.sqrt((1 - abs(z)) * (1 + abs(z)))
        return self.compose((s + 0j, s * z))

    def rotate(self, theta: float) -> "View":
        """Rotate the picture by ``theta`` about the disc centre."""
        return self.compose((cmath.exp(0.5j * float(theta)), 0j))

    def _recenter(self) -> None:
        ga, gb, gphi = locate(self.p, self.q, -self._b / self._a)
        if gb == 0 and ga == 1:
            return
        a, b = self._a, self._b
        self._a, self._b = _normalize(a * ga + b * gb.conjugate(), a * gb + b * ga.conjugate())
        self.offset = mod_mul(self.offset, gphi, self._ell)
        self.recentrings += 1

    def __repr__(self) -> str:
        return f"View(p={self.p}, q={self.q}, a={self._a:.6g}, b={self._b:.6g}, recentrings={self.recentrings})"

"""Built-in motifs: named closed curves ready to blend.

Geometric shapes are generated in code; the silhouettes (bat, butterfly, fish, wolf, bird) and
the networks (``wolf-face``: outline, eyes and nose; ``bat-body``: wings and body) were drawn for
this project and ship as small SVG files in ``core/data/`` read by :mod:`core.svg`. A network's
curves all come with :func:`outline` (and so with the tiler); :func:`get` returns its first curve.

:func:`get` returns a curve in the disc at the default size: the drawing's bounding-box centre
at 0, scaled so that its farthest point lies at hyperbolic distance :data:`DEFAULT_RADIUS` = 2
from 0 (Euclidean radius ``tanh 1 ≈ 0.762``), counterclockwise, resampled to ``n`` vertices
equally spaced in hyperbolic arc length, starting at the outline's first point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Callable

import numpy as np
from numpy.typing import NDArray

from core.correspond import counterclockwise
from core.fit import fit_to_disc
from core.resample import resample

__all__ = ["DEFAULT_RADIUS", "names", "descriptions", "describe", "outline", "get", "is_shape"]

Complex = NDArray[np.complex128]

#: Hyperbolic radius about 0 that :func:`get` fits every shape into.
DEFAULT_RADIUS = 2.0

_SMOOTH = 2048  # samples of the code-generated smooth outlines


def _param(f: Callable[[np.ndarray], np.ndarray]) -> Callable[[], Complex]:
    return lambda: f(np.linspace(0.0, 2.0 * np.pi, _SMOOTH, endpoint=False))


def _regular(k: int, phase: float = math.pi / 2) -> Complex:
    return np.exp(1j * (phase + 2.0 * np.pi * np.arange(k) / k))


def _star(points: int = 5, inner: float = 0.45) -> Complex:
    ang = math.pi / 2 + np.pi * np.arange(2 * points) / points
    r = np.where(np.arange(2 * points) % 2 == 0, 1.0, inner)
    return r * np.exp(1j * ang)


def _heart(t: np.ndarray) -> Complex:
    x = 16.0 * np.sin(t) ** 3
    y = 13.0 * np.cos(t) - 5.0 * np.cos(2 * t) - 2.0 * np.cos(3 * t) - np.cos(4 * t)
    return x + 1j * y


@dataclass(frozen=True)
class _Shape:
    description: str
    make: Callable[[], Complex] | None = None  # code shapes
    svg: str | None = None  # file in core/data


_SHAPES: dict[str, _Shape] = {
    "circle": _Shape("circle (a hyperbolic circle about 0)", _param(lambda t: np.exp(1j * t))),
    "ellipse": _Shape("ellipse, axes 2:1, long axis horizontal", _param(lambda t: 2.0 * np.cos(t) + 1j * np.sin(t))),
    "square": _Shape("square with geodesic sides", lambda: _regular(4, math.pi / 4)),
    "triangle": _Shape("equilateral triangle with geodesic sides, apex up", lambda: _regular(3)),
    "star": _Shape("five-pointed star, inner radius 0.45 of the outer", lambda: _star()),
    "heart": _Shape("heart (the classic 16 sin³ t parametric curve)", _param(_heart)),
    "flower": _Shape("five-petal flower, r = 1 + 0.35 cos 5θ", _param(lambda t: (1.0 + 0.35 * np.cos(5 * t)) * np.exp(1j * (t + np.pi / 2)))),
    "bat": _Shape("bat with spread, scalloped wings (drawn for this project)", svg="bat.svg"),
    "butterfly": _Shape("butterfly with open fore- and hindwings (drawn for this project)", svg="butterfly.svg"),
    "fish": _Shape("fish swimming left, forked tail and fins (drawn for this project)", svg="fish.svg"),
    "wolf": _Shape("wolf's head, front view, pointed ears and cheek ruff (drawn for this project)", svg="wolf.svg"),
    "bird": _Shape("songbird perched, facing left (drawn for this project)", svg="bird.svg"),
    # networks (several closed curves; paper Figs. 1 and 9): get() returns the first, outline() all
    "wolf-face": _Shape("wolf's face: head outline, two eyes and a nose, 4 curves (drawn for this project)", svg="wolf-face.svg"),
    "bat-body": _Shape("bat with its body: two wings and the body with ears, 3 curves (drawn for this project)", svg="bat-body.svg"),
}


def names() -> list[str]:
    """Names of the built-in shapes, in listing order."""
    return list(_SHAPES)


def descriptions() -> dict[str, str]:
    """One-line description of every built-in shape."""
    return {k: v.description for k, v in _SHAPES.items()}


def is_shape(name: str) -> bool:
    """Whether ``name`` is a built-in shape."""
    return name in _SHAPES


def _lookup(name: str) -> _Shape:
    try:
        return _SHAPES[name]
    except KeyError:
        raise ValueError(f"unknown shape {name!r}; built-in shapes: {', '.join(_SHAPES)}") from None


def describe(name: str) -> str:
    """The one-line description of a built-in shape."""
    return _lookup(name).description


@lru_cache(maxsize=None)
def _outline(name: str) -> tuple[Complex, ...]:
    shape = _lookup(name)
    if shape.make is not None:
        return (np.asarray(shape.make(), dtype=np.complex128),)
    from core.svg import parse_svg

    ref = resources.files("core") / "data" / shape.svg
    with ref.open("rb") as fh:
        return tuple(parse_svg(fh, label=f"shape {name!r} ({shape.svg})"))


def outline(name: str) -> list[Complex]:
    """The shape's drawing: its curves in drawing coordinates (y up), densely sampled where smooth.

    Polygonal shapes (square, triangle, star) are their corner vertices; their sides become
    geodesics once fitted into the disc.
    """
    return [c.copy() for c in _outline(name)]


def get(name: str, n: int = 256, *, radius: float = DEFAULT_RADIUS) -> Complex:
    """A built-in shape as an ``n``-vertex counterclockwise curve in the disc (module docstring).

    Parameters
    ----------
    name : str
        One of :func:`names`.
    n : int
        Vertex count after resampling by hyperbolic arc length.
    radius : float
        Hyperbolic radius about 0 to fit the shape into (default :data:`DEFAULT_RADIUS`).

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known ones) or ``n < 3``.
    """
    curves = outline(name)
    fitted = fit_to_disc(curves, radius, label=f"shape {name!r}")
    return resample(counterclockwise(fitted[0]), n, label=f"shape {name!r}")

"""Colourings of the tiles (motif copies) by name, or by the caller's per-face values.

A colouring gives each drawn copy a colour index ``0 .. n_colors − 1``, which the renderer turns
into a colour through the style's palette (a colormap is sampled at ``n_colors`` points,
:mod:`tiler.render.palettes`):

- ``proper``: the tiling's proper colouring (:mod:`tiler.group.coloring`; neighbours across an
  edge differ, attached to the tiles, so it survives recentring), the default;
- ``kind``: one colour per face kind (uniform tilings; the regular {p,q} has one kind);
- ``ring``: the ring of the tile, counted from the tile under the view centre (ring 0): the
  distance from the centre, for a colormap;
- ``copy``: which of the p rotations of its tile the copy is (symmetry ``rotation`` or
  ``kaleidoscope``);
- ``mirror``: the copy's mirror parity, 0 direct and 1 mirrored (symmetry ``kaleidoscope``): the
  mirrored copies one colour, the direct ones another, as in Escher's Circle Limit I.

:func:`colored` returns the tiles with the colouring applied; it also takes a per-face integer
array (palette indices), a per-face float array (values, spread over 256 steps of the colormap
from their minimum to their maximum) or a function of the tiles returning either.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

__all__ = ["COLORINGS", "VALUE_STEPS", "Colored", "colored", "check_coloring", "colorings_for"]

#: Colourings by name, in the order the window's ``c`` key cycles them.
COLORINGS = ("proper", "kind", "ring", "copy", "mirror")

#: Colour steps a per-face float array is quantised to (a colormap is sampled at as many).
VALUE_STEPS = 256


def colorings_for(symmetry: str = "tile", uniform: bool = False) -> tuple[str, ...]:
    """The colourings that mean something for a symmetry mode (or a uniform tiling)."""
    if uniform:
        return ("proper", "kind", "ring")
    return tuple(c for c in COLORINGS if (c != "copy" or symmetry != "tile") and (c != "mirror" or symmetry == "kaleidoscope"))


def check_coloring(name: Any, symmetry: str = "tile", uniform: bool = False) -> None:
    """Raise ValueError (one line) unless ``name`` is a colouring that applies here."""
    if name not in COLORINGS:
        raise ValueError(f"coloring must be one of {', '.join(COLORINGS)}, got {name!r}")
    if name not in colorings_for(symmetry, uniform):
        if uniform:
            raise ValueError(f"coloring {name!r} is for the symmetry modes of a regular {{p,q}}; a uniform tiling "
                             "takes proper, kind or ring")
        need = "'rotation' or 'kaleidoscope'" if name == "copy" else "'kaleidoscope'"
        raise ValueError(f"coloring {name!r} needs symmetry {need}, got symmetry {symmetry!r}")


class Colored:
    """Tiles with other colours: every attribute is the base tiles', except ``colors`` and ``n_colors``."""

    def __init__(self, base: Any, colors: np.ndarray, n_colors: int, coloring: str) -> None:
        self._base = base
        self.colors = colors
        self.n_colors = n_colors
        self.coloring = coloring

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name == "_base":
            raise AttributeError(name)
        return getattr(self._base, name)

    def __len__(self) -> int:
        return len(self._base)

    def _repr_png_(self) -> bytes:
        """PNG of the tiles in these colours, for Jupyter (as :class:`tiler.Tiles`)."""
        from tiler.group import display

        return display.png(self)


def _from_values(values: Any, n: int) -> tuple[np.ndarray, int]:
    arr = np.asarray(values)
    if arr.shape != (n,):
        raise ValueError(f"a per-face colouring needs one value per tile ({n}), got shape {arr.shape}")
    if arr.dtype == bool:
        return arr.astype(np.int32), 2
    if np.issubdtype(arr.dtype, np.integer):
        if n and arr.min() < 0:
            raise ValueError(f"per-face colour indices must be >= 0, got {int(arr.min())}")
        return arr.astype(np.int32), int(arr.max()) + 1 if n else 0
    if not np.issubdtype(arr.dtype, np.floating):
        raise ValueError(f"a per-face colouring must be integers (palette indices) or floats (values), got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("per-face values must be finite")
    if n == 0:
        return np.zeros(0, np.int32), VALUE_STEPS
    lo, hi = float(arr.min()), float(arr.max())
    scaled = (arr - lo) / (hi - lo) if hi > lo else np.zeros(n)
    return np.rint(scaled * (VALUE_STEPS - 1)).astype(np.int32), VALUE_STEPS


def colored(tiles: Any, coloring: str | np.ndarray | Callable[[Any], Any] = "proper") -> Any:
    """The tiles coloured by ``coloring``: a name (:data:`COLORINGS`), a per-tile array or a function.

    Parameters
    ----------
    tiles : Tiles
        From :func:`tiler.tiles` (or anything the renderer draws: for the names other than
        ``proper`` it needs ``depth``, ``copy``, ``reflected``, ``symmetry`` as :class:`tiler.Tiles` has).
    coloring : str, array or callable
        A colouring's name; an int array (N,) of palette indices; a float array (N,) of values for
        a colormap (spread over :data:`VALUE_STEPS` colours, minimum to maximum); or a function of
        the tiles returning such an array.

    Returns
    -------
    The tiles themselves for ``"proper"``; else a :class:`Colored` view of them.
    """
    if callable(coloring):
        coloring = coloring(tiles)
    n = len(tiles)
    if not isinstance(coloring, str):
        colors, count = _from_values(coloring, n)
        return Colored(tiles, colors, count, "values")
    symmetry = getattr(tiles, "symmetry", None)
    if symmetry is None or not hasattr(tiles, "depth"):
        if coloring not in COLORINGS:
            check_coloring(coloring)
        if coloring == "proper":
            return tiles
        raise ValueError(f"coloring {coloring!r} needs tiles from tiler.tiles (uniform tilings: "
                         "tiler.render.uniform.face_instances(t, colors=...))")
    check_coloring(coloring, symmetry)
    if coloring == "proper":
        return tiles
    if coloring == "kind":
        return Colored(tiles, np.zeros(n, np.int32), 1, coloring)
    if coloring == "ring":
        depth = np.asarray(tiles.depth, dtype=np.int32)
        return Colored(tiles, depth, int(depth.max()) + 1 if n else 1, coloring)
    if coloring == "copy":
        return Colored(tiles, np.asarray(tiles.copy, dtype=np.int32), int(tiles.p), coloring)
    return Colored(tiles, np.asarray(tiles.reflected, dtype=np.int32), 2, coloring)

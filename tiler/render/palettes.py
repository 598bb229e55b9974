"""Named palettes and colormaps: what a tile's colour index turns into.

A style's ``palette`` is either a sequence of colours (index ``i`` draws ``palette[i % len]``) or a
name. Names are of two sorts:

- *palettes*, fixed lists of distinct colours (:data:`PALETTES`: ``default``, ``okabe-ito``,
  ``tab10``, ``pastel``, ``two-tone``), used as a sequence;
- *colormaps*, continuous ramps sampled at as many colours as the colouring uses (``n``): colour
  ``i`` of ``n`` is the map at ``i / (n − 1)`` (at ``i / n`` for the cyclic ones, :data:`CYCLIC`,
  whose ends meet). A few ship with the base install
  (:data:`COLORMAPS`: viridis, magma, plasma, inferno, cividis, twilight, as matplotlib's 256-entry
  tables); every other matplotlib colormap name works where matplotlib (the ``[plot]`` extra) is
  installed. A matplotlib colormap of at most 32 colours (``tab20``, ``Set3``, ...) is a palette.

:func:`palette_colors` resolves a palette to an ``(m, 4)`` float32 RGBA table; the renderer
uploads it as a texture (so tables of thousands of colours cost no more than eight) and the SVG
writer reads the same table.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from tiler.render.colormap_tables import TABLES

__all__ = ["PALETTES", "COLORMAPS", "CYCLIC", "MAX_COLORS", "palette_colors", "cached_colors", "check_palette", "is_colormap", "palette_names"]

#: Largest colour table (a texture of 1024 × 64 texels).
MAX_COLORS = 1 << 16

#: Fixed palettes by name.
PALETTES: dict[str, tuple[str, ...]] = {
    # Okabe–Ito inspired, lightened (the renderer's default, tiler.render.style.DEFAULT_PALETTE)
    "default": ("#e69f00", "#56b4e9", "#009e73", "#f0e442", "#0072b2", "#d55e00", "#cc79a7", "#999999"),
    "okabe-ito": ("#e69f00", "#56b4e9", "#009e73", "#f0e442", "#0072b2", "#d55e00", "#cc79a7", "#000000"),
    "tab10": ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
              "#bcbd22", "#17becf"),
    "pastel": ("#fbb4ae", "#b3cde3", "#ccebc5", "#decbe4", "#fed9a6", "#ffffcc", "#e5d8bd", "#fddaec"),
    # light and dark, for the mirror colouring (Escher's Circle Limit I)
    "two-tone": ("#e8c468", "#3b4a6b"),
}

#: Colormaps shipped with the base install.
COLORMAPS: tuple[str, ...] = tuple(TABLES)

#: Colormaps whose two ends are one colour: n colours are sampled at i / n, so the first and the
#: last differ (the copy colouring's p rotations around a tile stay p colours).
CYCLIC = frozenset({"twilight", "twilight_shifted", "hsv"})


def palette_names() -> list[str]:
    """The names that always work (no matplotlib needed): palettes, then colormaps."""
    return [*PALETTES, *COLORMAPS]


@lru_cache(maxsize=None)
def _table(name: str) -> NDArray[np.float32]:
    text = "".join(TABLES[name])
    rgb = np.array([[int(text[i + k : i + k + 2], 16) for k in (0, 2, 4)] for i in range(0, len(text), 6)], np.float32)
    out = np.ones((len(rgb), 4), np.float32)
    out[:, :3] = rgb / 255.0
    return out


def _matplotlib_cmap(name: str) -> Any:
    try:
        import matplotlib
    except ImportError:
        raise ValueError(
            f"unknown palette {name!r}: the built-in ones are {', '.join(palette_names())}; other matplotlib "
            "colormaps need matplotlib: pip install 'hyperblend-tiler[plot]'"
        ) from None
    try:
        return matplotlib.colormaps[name]
    except KeyError:
        raise ValueError(
            f"unknown palette {name!r}: neither a built-in one ({', '.join(palette_names())}) nor a matplotlib colormap"
        ) from None


def is_colormap(name: str) -> bool:
    """Whether the palette named ``name`` is a continuous colormap (sampled at the colouring's count)."""
    if name in PALETTES:
        return False
    if name in TABLES:
        return True
    cmap = _matplotlib_cmap(name)
    return not (hasattr(cmap, "colors") and cmap.N <= 32)


def check_palette(palette: Any) -> None:
    """Raise ValueError (one line) unless ``palette`` is a known name or a sequence of colours."""
    palette_colors(palette, 2)


def palette_colors(palette: str | Sequence[Any], n: int = 0) -> NDArray[np.float32]:
    """The RGBA table (m, 4) float32 that a colour index ``i`` reads as row ``i % m``.

    Parameters
    ----------
    palette : str or sequence of colours
        A name (see the module docstring) or the colours themselves.
    n : int
        The number of colours the colouring uses: a colormap is sampled at ``max(n, 1)`` points.
    """
    if isinstance(palette, str):
        name = palette.strip()
        if name in PALETTES:
            return _rgba_table(PALETTES[name])
        n = int(min(max(n, 1), MAX_COLORS))
        if name in CYCLIC:
            x = np.arange(n) / n
        else:
            x = np.linspace(0.0, 1.0, n) if n > 1 else np.zeros(1)
        if name in TABLES:
            table = _table(name)
            return table[np.minimum((x * len(table)).astype(int), len(table) - 1)]
        cmap = _matplotlib_cmap(name)
        if hasattr(cmap, "colors") and cmap.N <= 32:
            return _rgba_table(tuple(tuple(c) for c in cmap.colors))
        return np.asarray(cmap(x), dtype=np.float32).reshape(-1, 4)
    return _rgba_table(tuple(palette))


@lru_cache(maxsize=32)
def cached_colors(palette: str | tuple, n: int = 0) -> NDArray[np.float32]:
    """:func:`palette_colors` for a hashable palette (a name or a :class:`Style`'s tuple), remembered:
    frames alternating between palettes of thousands of colours convert each once. Read-only."""
    table = palette_colors(palette, n)
    table.flags.writeable = False
    return table


def _rgba_table(colors: tuple) -> NDArray[np.float32]:
    from tiler.render.style import rgba

    if not 1 <= len(colors) <= MAX_COLORS:
        raise ValueError(f"palette needs 1 to {MAX_COLORS} colours, got {len(colors)}")
    return np.array([rgba(c) for c in colors], dtype=np.float32)

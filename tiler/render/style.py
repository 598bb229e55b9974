"""How a frame looks: colours, palette, line widths, which layers are drawn, anti-aliasing.

Colours are RGB or RGBA tuples of floats in [0, 1] or ``#rrggbb`` / ``#rrggbbaa`` strings;
:class:`Style` normalises them to RGBA float tuples. Widths are in pixels *at the centre of
the disc*; the renderer scales a motif's or tiling edge's width by the local conformal factor
(``1 − |z|²`` relative to the centre), so lines thin out towards the boundary as a line of
constant hyperbolic width does.

Tile colouring: tile ``i`` is filled with ``palette[tiles.colors[i] % len(palette)]``; the group
generator assigns ``colors`` so that neighbouring tiles differ (for {p,q} a proper colouring of
the tile adjacency graph), so any palette with at least as many entries as colours used keeps
neighbours distinct. Other colourings (by ring, face kind, copy, mirror parity, or per-face
values) are :mod:`tiler.group.colorings`; a palette may also be a name, a fixed palette or a
colormap sampled at the colouring's number of colours (:mod:`tiler.render.palettes`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any, Sequence, Union

__all__ = ["Style", "rgba", "DEFAULT_PALETTE"]

Color = Union[str, Sequence[float]]

#: Eight light, mutually distinct colours (Okabe–Ito inspired, lightened) for tile fills.
DEFAULT_PALETTE: tuple[str, ...] = (
    "#e69f00",
    "#56b4e9",
    "#009e73",
    "#f0e442",
    "#0072b2",
    "#d55e00",
    "#cc79a7",
    "#999999",
)


def rgba(color: Color) -> tuple[float, float, float, float]:
    """Normalise a colour to an RGBA tuple of floats in [0, 1].

    Raises
    ------
    ValueError
        For anything that is not ``#rgb``/``#rrggbb``/``#rrggbbaa`` or 3/4 numbers in [0, 1].
    """
    if isinstance(color, str):
        text = color.strip().lstrip("#")
        if len(text) == 3:
            text = "".join(ch * 2 for ch in text)
        if len(text) not in (6, 8) or any(ch not in "0123456789abcdefABCDEF" for ch in text):
            raise ValueError(f"colour {color!r} is not #rgb, #rrggbb or #rrggbbaa")
        values = [int(text[i : i + 2], 16) / 255.0 for i in range(0, len(text), 2)]
    else:
        try:
            values = [float(v) for v in color]
        except TypeError:
            raise ValueError(f"colour {color!r} is neither a #hex string nor a sequence of numbers") from None
        if len(values) not in (3, 4) or not all(0.0 <= v <= 1.0 for v in values):
            raise ValueError(f"colour {color!r} needs 3 or 4 components in [0, 1]")
    if len(values) == 3:
        values.append(1.0)
    return (values[0], values[1], values[2], values[3])


@dataclass(frozen=True)
class Style:
    """Appearance of a rendered frame (all fields have good defaults).

    Parameters
    ----------
    background : colour
        Outside the disc.
    disc_color : colour
        Inside the disc, behind the tiles.
    palette : sequence of colours, or a name
        Tile fill colours, indexed by ``tiles.colors % len(palette)`` (up to
        :data:`tiler.render.palettes.MAX_COLORS`); or a palette or colormap name such as
        ``"tab10"`` or ``"viridis"`` (:mod:`tiler.render.palettes`).
    fill : bool
        Fill the motif's interior in each tile.
    outlines : bool
        Draw the motif's curves.
    line_color, line_width : colour, float
        Motif outline colour and width in pixels at the disc's centre.
    edges : bool
        Draw the tiling's edges (geodesic arcs).
    edge_color, edge_width : colour, float
        Tiling edge colour and width at the centre.
    boundary : bool
        Draw the disc's boundary circle.
    boundary_color, boundary_width : colour, float
        Its colour and (constant) width in pixels.
    msaa : int
        Multisample count (0 or 1 = off); clamped to the context's ``max_samples``. The
        shaders anti-alias lines and the disc by their own coverage either way.
    min_tile_px : float
        Tiles whose copy of the motif has a radius (about the tile's centre) under this many
        pixels are not drawn: as :func:`tiler.tiles` with ``min_size`` = 1 px over the disc's
        radius, which drops tiles whose circumradius is under a pixel.
    lod_px : float
        Level of detail: a copy is drawn from a level whose segments would be about this many
        pixels long if the motif's vertices were evenly spread; each level keeps, of the
        motif's own vertices, those that stay within ``lod_px / 24`` px (0.125 px by default)
        of its finest polygon, so straight sides take long chords and sharp corners are kept
        (:mod:`tiler.render.simplify`). Smaller is finer and slower.
    margin_px : float
        Gap between the disc and the shorter side of the image.
    """

    background: Color = "#1d1f24"
    disc_color: Color = "#fbf8f1"
    palette: Union[str, Sequence[Color]] = DEFAULT_PALETTE
    fill: bool = True
    outlines: bool = True
    line_color: Color = "#1b1b1f"
    line_width: float = 2.0
    edges: bool = False
    edge_color: Color = "#8a8f99"
    edge_width: float = 1.0
    boundary: bool = True
    boundary_color: Color = "#1b1b1f"
    boundary_width: float = 1.5
    msaa: int = 0
    min_tile_px: float = 1.0
    lod_px: float = 3.0
    margin_px: float = 2.0

    def __post_init__(self) -> None:
        for name in ("background", "disc_color", "line_color", "edge_color", "boundary_color"):
            object.__setattr__(self, name, rgba(getattr(self, name)))
        from tiler.render.palettes import MAX_COLORS, check_palette

        if isinstance(self.palette, str):
            check_palette(self.palette)
            palette: Any = self.palette.strip()
        else:
            palette = tuple(rgba(c) for c in self.palette)
            if not 1 <= len(palette) <= MAX_COLORS:
                raise ValueError(f"palette needs 1 to {MAX_COLORS} colours, got {len(palette)}")
        object.__setattr__(self, "palette", palette)
        for name in ("line_width", "edge_width", "boundary_width", "margin_px"):
            value = float(getattr(self, name))
            if not value >= 0.0 or value == float("inf"):
                raise ValueError(f"{name} must be a finite number >= 0, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        for name in ("min_tile_px", "lod_px"):
            value = float(getattr(self, name))
            if not value > 0.0 or value == float("inf"):
                raise ValueError(f"{name} must be a finite number > 0, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        if int(self.msaa) != self.msaa or self.msaa < 0:
            raise ValueError(f"msaa must be a sample count >= 0, got {self.msaa!r}")
        object.__setattr__(self, "msaa", int(self.msaa))

    def with_(self, **changes: Any) -> "Style":
        """A copy with some fields changed (validated like the original)."""
        known = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ValueError(f"unknown style field(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
        return replace(self, **changes)

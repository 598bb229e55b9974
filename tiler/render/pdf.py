"""The renderer's frame as a vector PDF (for print shops), through the SVG writer and cairosvg.

The PDF is :func:`tiler.render.svg.svg_frame`'s picture converted by cairosvg (cairo's PDF
surface): the same exact arcs, polylines, colours and stroke widths. Its page is the image
size at 96 px per inch (CSS pixels), i.e. ``0.75 pt`` per pixel: a 1024×1024 still is a
768×768 pt page (about 27 cm square). cairosvg needs the cairo C library; both come with
``pip install 'hyperblend-tiler[pdf]'`` and the system's cairo (``apt-get install libcairo2``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from tiler.atomic import atomic_path
from tiler.render.style import Style
from tiler.render.svg import svg_frame

__all__ = ["PDF_EXTRA", "PT_PER_PX", "svg_to_pdf", "write_pdf"]

#: Points per image pixel on the PDF page (96 px per inch, 72 pt per inch).
PT_PER_PX = 0.75
#: What to install for PDF output.
PDF_EXTRA = "pip install 'hyperblend-tiler[pdf]' and the cairo library, e.g. 'apt-get install libcairo2'"


def _cairosvg() -> Any:
    try:
        import cairosvg
    except (ImportError, OSError) as exc:  # OSError: cairocffi found no libcairo
        raise RuntimeError(f"PDF output needs cairosvg and the cairo library ({PDF_EXTRA}): {exc}") from None
    return cairosvg


def svg_to_pdf(svg: str) -> bytes:
    """PDF bytes of an SVG document (one page, the SVG's size at 96 px per inch)."""
    return _cairosvg().svg2pdf(bytestring=svg.encode("utf-8"), dpi=96)


def write_pdf(path: str | os.PathLike, motifs: Any, tiles: Any, *, size: tuple[int, int], view: Any = None,
              style: Style | None = None, model: Any = None) -> Path:
    """Write the frame :func:`tiler.render.svg.svg_frame` draws (in ``model``, default the disc) as a PDF, atomically (a
    temporary file beside ``path``, renamed onto it only when complete)."""
    data = svg_to_pdf(svg_frame(motifs, tiles, size=size, view=view, style=style, model=model))
    with atomic_path(path) as tmp:
        Path(tmp).write_bytes(data)
    return Path(path)

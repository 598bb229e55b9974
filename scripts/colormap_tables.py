"""Write tiler/render/colormap_tables.py: matplotlib's perceptual colormaps as their own tables (256 entries; twilight 510).

The base install ships these few so that ``--palette viridis`` works without matplotlib (the
``[plot]`` extra); any other matplotlib colormap is looked up at run time where it is installed.
Run from the repository root: ``python scripts/colormap_tables.py``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

NAMES = ("viridis", "magma", "plasma", "inferno", "cividis", "twilight")


def main() -> None:
    lines = [
        '"""RGB tables of a few matplotlib colormaps (written by scripts/colormap_tables.py; do not edit).',
        "",
        "Each value is the colormap's N colours as 6 hex digits each, concatenated; matplotlib reads",
        "its N-entry table as ``table[min(int(x * N), N - 1)]``, and so does tiler.render.palettes.",
        '"""',
        "",
        "TABLES = {",
    ]
    for name in NAMES:
        cm = matplotlib.colormaps[name]
        # entry i of matplotlib's N-entry table, read at the middle of its interval
        rgb = np.round(255 * np.asarray(cm((np.arange(cm.N) + 0.5) / cm.N))[:, :3]).astype(int)
        hexes = "".join(f"{r:02x}{g:02x}{b:02x}" for r, g, b in rgb)
        chunks = [hexes[i : i + 96] for i in range(0, len(hexes), 96)]
        lines.append(f'    "{name}": (')
        lines += [f'        "{c}"' for c in chunks]
        lines.append("    ),")
    lines.append("}")
    Path("tiler/render/colormap_tables.py").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()

"""Write tiler/render/colormap_tables.py: matplotlib's perceptual colormaps as 256-entry tables.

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
        '"""256-entry RGB tables of a few matplotlib colormaps (written by scripts/colormap_tables.py; do not edit).',
        "",
        "Each value is 256 colours as 6 hex digits each, concatenated; matplotlib's colormaps are",
        "256-entry tables too, looked up as ``table[min(int(x * 256), 255)]``.",
        '"""',
        "",
        "TABLES = {",
    ]
    for name in NAMES:
        cm = matplotlib.colormaps[name]
        rgb = np.round(255 * np.asarray(cm(np.arange(256) / 255.0))[:, :3]).astype(int)
        hexes = "".join(f"{r:02x}{g:02x}{b:02x}" for r, g, b in rgb)
        chunks = [hexes[i : i + 96] for i in range(0, len(hexes), 96)]
        lines.append(f'    "{name}": (')
        lines += [f'        "{c}"' for c in chunks]
        lines.append("    ),")
    lines.append("}")
    Path("tiler/render/colormap_tables.py").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()

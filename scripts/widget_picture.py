"""Regenerate docs/notebook-widget.png: the live widget's frame after a drag, at t = 0.7.

The frame is what the widget streams to the browser (its jupyter_rfb canvas); the play button
and the t slider sit below it in the notebook. Run from the repository root:
``python3 scripts/widget_picture.py``.
"""

from __future__ import annotations

from pathlib import Path

import tiler
from tiler.animate.export import save_png
from tiler.animate.widget import LiveView

OUT = Path(__file__).resolve().parents[1] / "docs" / "notebook-widget.png"

if __name__ == "__main__":
    live = LiveView(tiler.Scene(source="fish", target="bird", p=4, q=5, symmetry="kaleidoscope", size=(480, 480)))
    live.t = 0.7
    for kind, x, y in (("pointer_down", 240, 240), ("pointer_move", 300, 200), ("pointer_up", 300, 200)):
        live.handle_event({"type": kind, "x": x, "y": y})
    save_png(live.frame(), OUT)
    print(f"wrote {OUT}")

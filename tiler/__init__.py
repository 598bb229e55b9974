"""GPU/OpenGL hyperbolic tiling animator: {p,q} group generator, renderer, window, video, CLI.

Heavy or GL-touching pieces are imported lazily, so ``import tiler`` makes no GL call.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

__version__ = "0.1.0"

#: Public names and the submodule that defines each; loaded on first access.
_LAZY = {
    # {p,q} group generator (issue 4)
    "tiles": "tiler.groups",
    "Tiles": "tiler.groups",
    "View": "tiler.view",
    "recenter": "tiler.view",
    "edges": "tiler.edges",
    "Edges": "tiler.edges",
    # GPU renderer (issue 5)
    "Renderer": "tiler.render",
    "Style": "tiler.style",
    "create_context": "tiler.context",
    # animation: scenes, timeline, video, window (issue 6)
    "Scene": "tiler.scene",
    "load_scene": "tiler.scene",
    "save_scene": "tiler.scene",
    "Timeline": "tiler.timeline",
    "render_video": "tiler.api",
    "render_still": "tiler.api",
    "Animation": "tiler.api",
    "run_window": "tiler.window",
    # curves in and out (issue 3)
    "motif_pair": "tiler.motifs",
}


def __getattr__(name: str) -> Any:
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'tiler' has no attribute {name!r}") from None
    return getattr(import_module(module), name)


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_LAZY))

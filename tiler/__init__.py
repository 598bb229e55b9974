"""GPU/OpenGL hyperbolic tiling animator: {p,q} group generator, renderer, animation, command line.

The package is four layers, each importing only the ones below it (``tests/test_layout.py``
keeps the rule):

- :mod:`tiler.group`: the {p,q} group generator (tiles, rings, colourings, views, adjacency);
- :mod:`tiler.render`: the GPU renderer and the SVG writer over one set of frame inputs;
- :mod:`tiler.animate`: scenes, the clock, camera and motif track, video, window and exports;
- :mod:`tiler.cli`: the ``tiler`` command line (the only importer of argparse), over the
  measuring functions of :mod:`tiler.bench`.

The public names below are loaded lazily, so ``import tiler`` makes no GL call.
"""

from __future__ import annotations

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("hyperblend-tiler")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

#: Public names and the module that defines each; loaded on first access.
_LAZY = {
    # the {p,q} group
    "tiles": "tiler.group.tiles",
    "Tiles": "tiler.group.tiles",
    "View": "tiler.group.view",
    "recenter": "tiler.group.view",
    "edges": "tiler.group.edges",
    "Edges": "tiler.group.edges",
    "tiling": "tiler.group.wythoff",
    "Tiling": "tiler.group.wythoff",
    "colored": "tiler.group.colorings",
    "COLORINGS": "tiler.group.colorings",
    # the renderer
    "Renderer": "tiler.render.renderer",
    "FrameStats": "tiler.render.renderer",
    "Style": "tiler.render.style",
    "create_context": "tiler.render.context",
    "write_svg": "tiler.render.svg",
    "write_pdf": "tiler.render.pdf",
    "Model": "tiler.render.models",
    "MODEL_NAMES": "tiler.render.models",
    "MotifLoop": "tiler.render.loop_layer",
    # the animation
    "Scene": "tiler.animate.scene",
    "load_scene": "tiler.animate.scene",
    "save_scene": "tiler.animate.scene",
    "Timeline": "tiler.animate.clock",
    "Keyframe": "tiler.animate.camera",
    "ViewPath": "tiler.animate.camera",
    "Animation": "tiler.animate.animation",
    "render_video": "tiler.animate.export",
    "render_still": "tiler.animate.export",
    "RenderReport": "tiler.animate.export",
    "run_window": "tiler.animate.window",
    "motif_pair": "tiler.animate.motifs",
    "Ripple": "tiler.animate.ripple",
    # notebooks
    "show": "tiler.animate.notebook",
    "widget": "tiler.animate.widget",
}

__all__ = sorted(_LAZY) + ["__version__"]

# Tiles (tiler.group) display as PNG through the notebook helpers, three layers up: named here,
# imported on the first display only.
from tiler.group import display as _display  # noqa: E402

_display.provide("png", "tiler.animate.notebook:png")


def __getattr__(name: str) -> Any:
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'tiler' has no attribute {name!r}") from None
    value = getattr(import_module(module), name)
    globals()[name] = value  # later lookups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))

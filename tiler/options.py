"""One option vocabulary for every ``tiler`` subcommand.

Each ``add_*`` function adds a group of options with the same names, defaults and help texts
everywhere they appear (still, render, window, blend, demo, bench). Defaults left as ``None``
mean "take it from the scene file, else from :data:`DEFAULTS`".
"""

from __future__ import annotations

import argparse

#: Built-in defaults, used where neither a flag nor a scene file gives a value.
DEFAULTS = {
    "source": "bat",
    "target": "butterfly",
    "method": "angle",
    "n": 256,
    "p": 7,
    "q": 3,
    "symmetry": "tile",
    "size": (1024, 1024),
    "t": 0.5,
}

METHODS = ("angle", "curvature")
SYMMETRIES = ("tile", "rotation", "kaleidoscope")


def parse_size(text: str) -> tuple[int, int]:
    """Parse ``WxH`` (e.g. ``1280x720``) into ``(width, height)``."""
    try:
        w, h = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1280x720, got {text!r}") from None
    if w <= 0 or h <= 0 or w > 16384 or h > 16384:
        raise argparse.ArgumentTypeError(f"size {text!r} out of range (1..16384 per side)")
    return w, h


def add_motif_options(parser: argparse.ArgumentParser) -> None:
    """--source, --target, --method, --n: the two curves and how they are blended."""
    g = parser.add_argument_group("motif")
    g.add_argument("--source", metavar="A", help=f"source curve: a built-in shape name (see 'tiler shapes') or an SVG file (default: {DEFAULTS['source']})")
    g.add_argument("--target", metavar="B", help=f"target curve: a built-in shape name or an SVG file (default: {DEFAULTS['target']})")
    g.add_argument("--method", choices=METHODS, help="angle: Algorithm 1 (lengths + exterior angles); curvature: Algorithm 2 (lengths + geodesic curvature) (default: angle)")
    g.add_argument("--n", type=int, metavar="N", help=f"vertices per curve after resampling by hyperbolic arc length (default: {DEFAULTS['n']})")


def add_tiling_options(parser: argparse.ArgumentParser) -> None:
    """--p, --q, --symmetry: the {p,q} tiling and how the motif is placed in it."""
    g = parser.add_argument_group("tiling")
    g.add_argument("--p", type=int, metavar="P", help=f"sides of each tile (default: {DEFAULTS['p']})")
    g.add_argument("--q", type=int, metavar="Q", help=f"tiles meeting at each vertex; (p-2)(q-2) > 4 (default: {DEFAULTS['q']})")
    g.add_argument("--symmetry", choices=SYMMETRIES, help="tile: one copy per tile; rotation: p copies per tile; kaleidoscope: 2p copies with mirrored ones (default: tile)")


def add_size_option(parser: argparse.ArgumentParser, default: str = "1024x1024") -> None:
    """--size WxH."""
    parser.add_argument("--size", type=parse_size, metavar="WxH", help=f"image size in pixels (default: {default})")


def add_scene_option(parser: argparse.ArgumentParser) -> None:
    """--scene FILE.toml: every option in one file; flags override it."""
    parser.add_argument("--scene", metavar="FILE.toml", help="read options from a scene file (flags given on the command line override it)")


def add_json_option(parser: argparse.ArgumentParser) -> None:
    """--json: machine-readable output (benchmarks)."""
    parser.add_argument("--json", action="store_true", help="print the results as JSON instead of a table")

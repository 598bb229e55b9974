"""One option vocabulary for every ``tiler`` subcommand.

Each ``add_*`` function adds a group of options with the same names, defaults and help texts
everywhere they appear (still, render, window, blend, demo, bench). Defaults left as ``None``
mean "take it from the scene file, else from :data:`DEFAULTS`".
"""

from __future__ import annotations

import argparse
from typing import Any

from tiler.defaults import ALIGNS, DEFAULTS, METHODS, SYMMETRIES, parse_size

def size_type(text: str) -> tuple[int, int]:
    """argparse ``type=`` for ``WxH``: :func:`tiler.defaults.parse_size` with argparse's error."""
    try:
        return parse_size(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def scene_inputs(args: argparse.Namespace, scene: Any) -> list[tuple[str, Any]]:
    """Every file a command's scene reads, with the option or key naming it, for
    :func:`tiler.collisions.check_distinct`: the scene file, source, target and each
    ``[[motif]]``/``--sequence`` keyframe (built-in names are not files and are skipped there)."""
    inputs = [("--source", scene.source), ("--target", scene.target), ("--scene", getattr(args, "scene", None))]
    inputs += [(f"motif {k} ({key.shape})", key.shape) for k, key in enumerate(getattr(scene, "motifs", ()))]
    inputs += [(f"faces.{kind}.{key}", v) for kind, pair in getattr(scene, "faces", {}).items() for key, v in pair.items()]
    return inputs


def scene_from_args(args: argparse.Namespace) -> Any:
    """The scene of a command line: ``--scene FILE`` (if given) with every flag given overriding it."""
    from tiler.animate.scene import Scene, load_scene

    path = getattr(args, "scene", None)
    scene = load_scene(path) if path else Scene()
    return scene.with_overrides(**{k: v for k, v in vars(args).items() if v is not None})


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
    g.add_argument("--tiling", metavar="NAME", help="a uniform tiling instead of {p,q}: t{7,3}, r{5,4}, rr{7,3}, sr{7,3}, ... (see 'tiler tilings')")
    g.add_argument("--motif-on", metavar="KIND", help="the kind of face of --tiling carrying the motif, e.g. heptagon, or 'all': every kind, each fitted to its own face (default: its first kind)")


def add_size_option(parser: argparse.ArgumentParser, default: str = "1024x1024") -> None:
    """--size WxH."""
    parser.add_argument("--size", type=size_type, metavar="WxH", help=f"image size in pixels (default: {default})")


def add_scene_option(parser: argparse.ArgumentParser) -> None:
    """--scene FILE.toml: every option in one file; flags override it."""
    parser.add_argument("--scene", metavar="FILE.toml", help="read options from a scene file (flags given on the command line override it)")


def add_json_option(parser: argparse.ArgumentParser) -> None:
    """--json: machine-readable output (benchmarks)."""
    parser.add_argument("--json", action="store_true", help="print the results as JSON instead of a table")


def _model_type(text: str) -> str:
    """argparse ``type=`` for --model: a model name (or alias), canonicalised."""
    from tiler.render.models import as_model

    try:
        return as_model(text).name
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _zoom_type(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"zoom must be a number > 0, got {text!r}") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"zoom must be a finite number > 0, got {text!r}")
    return value


def _pan_type(text: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"pan must look like X,Y (two numbers), got {text!r}") from None
    return (x, y)


def add_model_options(parser: argparse.ArgumentParser) -> None:
    """--model, --zoom, --pan: the projection model and its screen window (scene keys model, zoom, pan)."""
    from tiler.render.models import MODEL_NAMES

    g = parser.add_argument_group("projection model")
    g.add_argument("--model", type=_model_type, metavar="{" + ",".join(MODEL_NAMES) + "}",
                   help="projection model the tiling is drawn in (default: disc)")
    g.add_argument("--zoom", type=_zoom_type, metavar="Z", help="scale of the model's screen window, for the unbounded models half-plane, band, gans, azimuthal (default: 1)")
    g.add_argument("--pan", type=_pan_type, metavar="X,Y", help="model-plane point shown at the image centre, in disc radii (default: 0,0)")


def add_timeline_options(parser: argparse.ArgumentParser) -> None:
    """--duration, --fps, --easing, --hold, --loop: the animation's timeline (scene [timeline])."""
    from tiler.animate.clock import EASINGS, MODES, Timeline

    d = Timeline()
    g = parser.add_argument_group("timeline")
    g.add_argument("--duration", type=float, metavar="SECONDS", help=f"length of one loop in seconds (default: {d.duration:g})")
    g.add_argument("--fps", type=float, metavar="FPS", help=f"frames per second (default: {d.fps:g})")
    g.add_argument("--easing", choices=tuple(EASINGS), help=f"shape of each transition of t (default: {d.easing})")
    g.add_argument("--hold", type=float, metavar="SECONDS", help="seconds t stays at each end (default: 0.5, at most duration/8)")
    g.add_argument("--loop", choices=MODES, help="pingpong: t goes 0 -> 1 -> 0 and the video loops seamlessly; once: 0 -> 1; cycle: 0 -> 1 and a sequence's last motif blends back into its first (default: pingpong)")


def add_sequence_options(parser: argparse.ArgumentParser) -> None:
    """--sequence, --to-infinity, --pairing, --align: sequences of motifs, blending to infinity, networks (scene version 2)."""
    g = parser.add_argument_group("sequence")
    g.add_argument("--sequence", metavar="A,B,C", help="blend a sequence of motifs (shape names or SVG files, comma-separated) instead of --source/--target; with --loop pingpong A -> B -> C -> B -> A, once A -> B -> C, cycle A -> B -> C -> A")
    g.add_argument("--to-infinity", type=float, metavar="DEGREES", dest="to_infinity", help="blend the source to infinity: it travels along the geodesic from its centroid in this direction (degrees) until |z| = 1 - 1e-9 (target = \"infinity\")")
    g.add_argument("--pairing", choices=("order", "nearest"), help="how the curves of two networks pair up: by document order or by nearest centroid; extra curves grow from a point (default: order)")
    g.add_argument("--align", choices=ALIGNS, help=f"correspondence of each curve pair: shift (equal arc-length samples, one cyclic shift) or features (corners map to corners, dynamic programming over the exterior-angle profiles) (default: {DEFAULTS['align']} for --source/--target, shift for --sequence, --loop cycle and --to-infinity)")


def _wavelength_type(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"wavelength must be a nonzero number, got {text!r}") from None
    if value == 0 or value != value or abs(value) == float("inf"):
        raise argparse.ArgumentTypeError(f"wavelength must be a finite nonzero number (negative: inward), got {text!r}")
    return value


def add_ripple_options(parser: argparse.ArgumentParser) -> None:
    """--ripple, --ripple-wavelength, --ripple-arms, --ripple-steps: t varying across the tiling (scene version 2)."""
    from tiler.animate.ripple import RIPPLES

    g = parser.add_argument_group("ripple (each tile at its own phase of the loop)")
    g.add_argument("--ripple", choices=RIPPLES, help="make the morph travel through the tiling: ring (by the tile's ring), distance (by hyperbolic distance from the view centre), angle (round the view centre), spiral (angle + distance); none: every tile at the same t (default: none)")
    g.add_argument("--ripple-wavelength", type=_wavelength_type, metavar="W", dest="ripple_wavelength", help="rings (ring) or hyperbolic distance (distance, spiral) between wave fronts, one loop of phase; negative: waves run inward (default: 4)")
    g.add_argument("--ripple-arms", type=int, metavar="N", dest="ripple_arms", help="waves round the view centre for angle and spiral, a whole number >= 1 (default: 1)")
    g.add_argument("--ripple-steps", type=int, metavar="K", dest="ripple_steps", help="distinct phases: motifs solved once per loop (default: the loop's frame count, so every frame is exact)")


def _palette_type(text: str) -> Any:
    """argparse ``type=`` for --palette: a palette or colormap name, or colours separated by commas."""
    from tiler.render.palettes import check_palette

    value: Any = tuple(c.strip() for c in text.split(",")) if "," in text or text.startswith("#") else text
    try:
        check_palette(value)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return value


def add_coloring_options(parser: argparse.ArgumentParser) -> None:
    """--coloring, --palette: how the tiles are coloured (scene key coloring, [style] palette)."""
    from tiler.group.colorings import COLORINGS
    from tiler.render.palettes import palette_names

    g = parser.add_argument_group("colouring")
    g.add_argument("--coloring", choices=COLORINGS,
                   help="proper: neighbours differ; kind: by face kind; ring: by distance from the centre (colormap); "
                        "copy: by rotation copy (--symmetry rotation); mirror: mirrored copies one colour "
                        "(--symmetry kaleidoscope) (default: proper)")
    g.add_argument("--palette", type=_palette_type, metavar="NAME",
                   help=f"fill colours: {', '.join(palette_names())}, any matplotlib colormap (with the [plot] "
                        "extra), or #rrggbb colours separated by commas (default: default; viridis for --coloring ring)")

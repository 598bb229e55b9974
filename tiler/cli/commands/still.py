"""``tiler still``: one frame of the animation — the in-between motif at t over the tiling — as PNG or SVG."""

from __future__ import annotations

import argparse

from tiler.cli.options import DEFAULTS, add_coloring_options, add_model_options, add_motif_options, add_ripple_options, add_sequence_options, add_scene_option, add_size_option, add_tiling_options, scene_from_args, scene_inputs
from tiler.render.tiled import TRANSPARENCY

EXAMPLES = """\
examples:
  tiler still --out bat-butterfly.png
  tiler still --source heart --target star --t 0.3 --p 5 --q 4 --out heart-star.png
  tiler still --symmetry kaleidoscope --method curvature --size 2048x2048 --out print.svg
  tiler still --scene my-scene.toml --t 0.8 --out frame.png
  tiler still --size 2048x2048 --out poster.pdf

.png is the GPU renderer's image (offscreen, EGL); .svg writes the same frame as vector
paths (same tiles, level of detail and colours; tiling edges and the rim as exact arcs), for
print; .pdf is that SVG as one vector PDF page (0.75 pt per pixel; needs the [pdf] extra).
The file appears only when complete.
"""


def _unit_interval(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"t must be a number in [0, 1], got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"t must lie in [0, 1] (0 = source, 1 = target), got {text!r}")
    return value


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "still",
        help="draw one frame (the motif at t over the tiling) as PNG or SVG",
        description="Blend the source and target curves at t, tile the disc with the in-between motif, and write one image.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_motif_options(parser)
    add_sequence_options(parser)
    add_ripple_options(parser)
    parser.add_argument("--t", type=_unit_interval, metavar="T", help=f"blend time in [0, 1]: 0 = source, 1 = target (default: {DEFAULTS['t']})")
    add_tiling_options(parser)
    add_coloring_options(parser)
    add_size_option(parser)
    add_scene_option(parser)
    add_model_options(parser)
    parser.add_argument("--out", required=True, metavar="FILE.png|FILE.svg|FILE.pdf",
                        help="output image: .png (raster), .svg (vector paths, exact arcs) or .pdf (the SVG as a vector PDF page)")
    parser.add_argument("--supersample", type=int, default=1, metavar="N", help="PNG: draw at N times the size and average N x N pixels (default: 1)")
    parser.add_argument("--transparent", nargs="?", const="outside", choices=TRANSPARENCY, metavar="outside|all",
                        help="PNG: transparent (alpha 0) outside the disc; 'all': the disc's own colour too, "
                             "so only the tiling's ink is opaque (default with no value: outside)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tiler.animate.animation import Animation
    from tiler.animate.export import save_png
    from tiler.defaults import STILL_SIZE
    from tiler.paths import check_output_file
    from tiler.render.style import Style

    path = check_output_file(args.out, (".png", ".svg", ".pdf"), what="--out")
    kind = path.suffix.lower().lstrip(".")
    scene = scene_from_args(args)
    from tiler.collisions import check_distinct, check_replaceable

    check_distinct([("--out", args.out)], scene_inputs(args, scene))
    check_replaceable(args.out, what="--out")
    size = tuple(scene.size or STILL_SIZE)
    if kind in ("svg", "pdf") and (args.supersample != 1 or args.transparent):
        raise ValueError("--supersample and --transparent apply to .png stills")
    if args.supersample < 1:
        raise ValueError(f"--supersample must be a whole number >= 1, got {args.supersample}")
    if kind == "png":
        from tiler.defaults import check_still_memory

        check_still_memory(size, supersample=args.supersample)  # before any solving
    if (callable(scene.ripple) or scene.ripple != "none") and kind != "png":
        raise ValueError(f"a ripple is drawn by the GPU renderer: write the still as .png, not .{kind}")
    anim = Animation(scene, size, strict=True)
    style = anim.style or Style()
    if args.transparent:
        from tiler.render.tiled import transparent_style

        style = transparent_style(style, disc=args.transparent == "all")
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    motif = anim.still(scene.t, tiles, view.matrix)
    if kind == "svg":
        from tiler.render.svg import write_svg

        write_svg(path, motif, tiles, size=size, view=view.matrix, style=style, model=anim.model(0.0))
    elif kind == "pdf":
        from tiler.render.pdf import write_pdf

        write_pdf(path, motif, tiles, size=size, view=view.matrix, style=style, model=anim.model(0.0))
    else:
        from tiler.render.tiled import render_large

        image = render_large(motif, tiles, size, view=view.matrix, style=style, supersample=args.supersample,
                             model=anim.model(0.0))
        save_png(image, path)
    print(f"wrote {path} ({size[0]}x{size[1]}, {{{scene.p},{scene.q}}} {scene.symmetry}, {scene.source} -> {scene.target} at t = {scene.t:g}, {len(tiles)} tiles)")
    return 0

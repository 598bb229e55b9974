"""``tiler window``: the animation in a realtime window."""

from __future__ import annotations

import argparse

from tiler.cli.options import (
    add_coloring_options,
    add_model_options,
    add_motif_options,
    add_ripple_options,
    add_sequence_options,
    add_scene_option,
    add_size_option,
    add_tiling_options,
    add_timeline_options,
    scene_from_args,
)

EXAMPLES = """\
examples:
  tiler window
  tiler window --source heart --target star --p 5 --q 4
  tiler window --scene my-scene.toml
  tiler window --frames 60 --screenshot shot.png     (draw 60 frames at the fixed 1/fps step, save, exit)

On a machine without a display run it under Xvfb:
  xvfb-run -s "-screen 0 1280x1024x24" tiler window --frames 60 --screenshot shot.png
"""


def register(sub: argparse._SubParsersAction) -> None:
    from tiler.animate.window import CONTROLS

    parser = sub.add_parser(
        "window",
        help="show the animation in a realtime window (glfw)",
        description="Show the blend animation in a resizable realtime window.\n\n" + CONTROLS,
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_motif_options(parser)
    add_sequence_options(parser)
    add_ripple_options(parser)
    add_tiling_options(parser)
    add_coloring_options(parser)
    add_timeline_options(parser)
    add_size_option(parser)
    add_scene_option(parser)
    add_model_options(parser)
    parser.add_argument("--strict", action="store_true", help="stop with an error at a frame whose in-between curve cannot be closed")
    parser.add_argument("--frames", type=int, metavar="N", help="draw N frames, advancing t by the fixed step 1/fps, then exit")
    parser.add_argument("--screenshot", metavar="FILE.png", help="with --frames: save the last frame as a PNG")
    parser.add_argument("--stats-json", metavar="FILE", help=argparse.SUPPRESS)  # frame times, for 'tiler bench video'
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import json

    from tiler.animate.window import run_window

    scene = scene_from_args(args)
    stats = run_window(scene, frames=args.frames, screenshot=args.screenshot, strict=args.strict)
    if args.frames is not None:
        msg = f"drew {stats.frames} frames at {stats.framebuffer_size[0]}x{stats.framebuffer_size[1]}, median {stats.median_ms:.1f} ms/frame"
        if stats.screenshot:
            msg += f"; wrote {stats.screenshot}"
        print(msg)
    if args.stats_json:
        with open(args.stats_json, "w", encoding="utf-8") as fh:
            json.dump(
                {
                    "frames": stats.frames,
                    "frame_times_s": stats.frame_times,
                    "median_ms": stats.median_ms,
                    "framebuffer_size": list(stats.framebuffer_size),
                },
                fh,
            )
    return 0

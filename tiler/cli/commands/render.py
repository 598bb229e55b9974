"""``tiler render``: one loop of the animation as an MP4, a GIF or numbered PNGs."""

from __future__ import annotations

import argparse
import sys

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
    scene_inputs,
)

EXAMPLES = """\
examples:
  tiler render --out bat-butterfly.mp4
  tiler render --source heart --target star --p 5 --q 4 --duration 6 --out heart-star.mp4
  tiler render --method curvature --size 640x640 --fps 25 --out loop.gif
  tiler render --scene my-scene.toml --out frames/        (numbered PNGs)
  tiler render --ripple distance --ripple-wavelength 3 --out wave.mp4   (the morph travels outward)

The video loops seamlessly: t goes 0 -> 1 -> 0 (--loop once for 0 -> 1). The file appears
only when complete; an interrupted render leaves nothing under the asked name.
"""


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "render",
        help="render the animation offscreen to an MP4, a GIF or numbered PNGs",
        description="Render one loop of the blend animation offscreen (EGL) and stream it to a video encoder.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_motif_options(parser)
    add_sequence_options(parser)
    add_ripple_options(parser)
    add_tiling_options(parser)
    add_coloring_options(parser)
    add_timeline_options(parser)
    add_size_option(parser, default="1280x720")
    add_scene_option(parser)
    add_model_options(parser)
    parser.add_argument("--strict", action="store_true", help="stop with an error at a frame whose in-between curve cannot be closed (default: hold the last closed motif and warn)")
    parser.add_argument("--out", required=True, metavar="FILE.mp4|FILE.gif|DIR/", help="output: .mp4 (H.264), .webm (VP9), .webp, .apng, .mov (ProRes 4444 with alpha), .gif, or a folder ending in / for frame-00000.png ...")
    g = parser.add_argument_group("encoding")
    g.add_argument("--quality", choices=("low", "medium", "high"), default="medium", help="preset of the lossy codecs: H.264/VP9 crf, WebP quality (default: medium)")
    g.add_argument("--crf", type=int, metavar="N", help="constant rate factor of .mp4 (0..51, default 20) or .webm (0..63), overriding --quality")
    g.add_argument("--colors", type=int, metavar="N", help="GIF palette size, 2..256 (default: 256)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tiler.animate.export import render_video

    scene = scene_from_args(args)
    from tiler.collisions import check_distinct

    check_distinct([("--out", args.out)], scene_inputs(args, scene))
    from tiler.defaults import VIDEO_SIZE
    from tiler.limits import check_video_size

    check_video_size(args.out, tuple(scene.size or VIDEO_SIZE))
    report = render_video(scene, args.out, strict=args.strict, quality=args.quality, crf=args.crf, colors=args.colors)
    if report.summary:
        print(f"tiler: warning: {report.summary}", file=sys.stderr)
    w, h = report.size
    print(
        f"wrote {report.path} ({report.frames} frames, {w}x{h}, {report.fps:g} fps) "
        f"in {report.seconds:.1f} s ({report.encoded_fps:.1f} frames/s)"
    )
    return 0

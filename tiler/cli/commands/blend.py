"""``tiler blend``: in-between curves of two motifs as SVG, JSON or PNG, plus the paper's diagnostics."""

from __future__ import annotations

import argparse
import json
import os
from typing import Sequence

import numpy as np

from tiler.cli.errors import CliError
from tiler.atomic import write_text
from tiler.cli.options import ALIGNS, DEFAULTS, add_motif_options, add_tiling_options

EXAMPLES = """\
examples:
  tiler blend --out bat-butterfly.svg                   (bat -> butterfly, 6 frames)
  tiler blend --source heart --target star --method curvature --frames 11 --out hs.json
  tiler blend --source drawing.svg --target wolf --n 400 --out morph.png --plot diag.png
  tiler blend --source bat --target fish --p 7 --q 3 --symmetry rotation --out motif.svg

Frames are at t = 0, 1/(K-1), ..., 1. Without --p/--q/--symmetry the curves are fitted at the
default size (hyperbolic radius 2 about 0); with any of them, into the region one motif copy
gets in that tiling. The output format follows the extension of --out; files appear only when
complete. Each frame reports its closure error and its count of self-intersecting edge pairs.
"""

FORMATS = (".svg", ".json", ".png")


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "blend",
        help="blend two curves (built-in shapes or SVG files) and write the in-betweens",
        description="Blend two closed curves on the Poincaré disc (Algorithm 1 or 2) and write the frames.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_motif_options(parser)
    add_tiling_options(parser)
    parser.add_argument("--frames", type=int, default=6, metavar="K", help="number of frames, t = 0 .. 1 evenly (default: 6)")
    parser.add_argument("--pairing", choices=("order", "nearest"), default="order", help="how curves of two networks pair up: by document order or by nearest centroid (default: order)")
    parser.add_argument("--align", choices=ALIGNS, default=DEFAULTS["align"], help=f"correspondence of each curve pair: shift (equal arc-length samples, one cyclic shift) or features (corners map to corners) (default: {DEFAULTS['align']})")
    parser.add_argument("--out", required=True, metavar="FILE.svg|.json|.png", help="output file; the format follows the extension")
    parser.add_argument("--plot", metavar="FILE.png", help="also write the diagnostics (paper figs. 6-7) for both methods")
    parser.set_defaults(func=run)


def _path_data(z: np.ndarray) -> str:
    # SVG y points down: write (x, -y) so the picture matches the disc's orientation
    pts = " L".join(f"{x:.9f},{-y:.9f}" for x, y in zip(z.real, z.imag))
    return f"M{pts} Z"


def svg_document(frames: Sequence[dict]) -> str:
    """The unit circle and one path per frame and curve, stroked along a colour ramp over t."""
    from tiler.animate.plot import ramp

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="-1.05 -1.05 2.1 2.1" width="800" height="800">',
        '  <circle cx="0" cy="0" r="1" fill="none" stroke="#333333" stroke-width="0.004"/>',
    ]
    for f in frames:
        r, g, b = (int(round(255 * c)) for c in ramp(f["t"]))
        out.append(
            f'  <path class="frame" data-t="{f["t"]:.12g}" data-curve="{f["curve"]}" '
            f'fill="none" stroke="#{r:02x}{g:02x}{b:02x}" stroke-width="0.004" d="{_path_data(f["z"])}"/>'
        )
    out.append("</svg>")
    return "\n".join(out) + "\n"


def json_document(frames: Sequence[dict], meta: dict) -> str:
    records = [
        {
            "t": f["t"],
            "curve": f["curve"],
            "method": f["method"],
            "vertices": [[float(x), float(y)] for x, y in zip(f["z"].real, f["z"].imag)],
            "objective": f["objective"],
            "closure_error": f["closure_error"],
            "self_intersections": f["self_intersections"],
            "iterations": f["iterations"],
            "minimal": f["minimal"],
        }
        for f in frames
    ]
    return json.dumps({**meta, "frames": records}, indent=1) + "\n"


def run(args: argparse.Namespace) -> int:
    from core import self_intersections
    from core.blend import Blender
    from tiler.animate.motifs import motif_pair
    from tiler.paths import check_output_file

    out = args.out
    ext = os.path.splitext(out)[1].lower()
    if ext not in FORMATS:
        raise CliError(f"--out {out!r}: unknown format {ext or '(none)'}; use .svg, .json or .png")
    if args.plot is not None and os.path.splitext(args.plot)[1].lower() != ".png":
        raise CliError(f"--plot {args.plot!r}: the diagnostics are a .png file")
    check_output_file(out, FORMATS, what="--out")
    if args.plot is not None:
        check_output_file(args.plot, (".png",), what="--plot")
    from tiler.collisions import check_distinct, check_replaceable

    check_distinct([("--out", out), ("--plot", args.plot)], [("--source", args.source), ("--target", args.target)])
    check_replaceable(out, what="--out")
    if args.plot is not None:
        check_replaceable(args.plot, what="--plot")
    if args.frames < 1:
        raise CliError(f"--frames must be >= 1, got {args.frames}")
    n = DEFAULTS["n"] if args.n is None else args.n
    if n < 3:
        raise CliError(f"--n must be >= 3, got {n}")
    from tiler.limits import check_blend_work, check_n

    check_n(n)
    check_blend_work(args.frames, 1, n)
    source = args.source or DEFAULTS["source"]
    target = args.target or DEFAULTS["target"]
    method = args.method or DEFAULTS["method"]

    sources, targets = motif_pair(source, target, n=n, p=args.p, q=args.q, symmetry=args.symmetry, pairing=args.pairing, align=args.align)
    check_blend_work(args.frames, len(sources), n)
    ts = [DEFAULTS["t"]] if args.frames == 1 else list(np.linspace(0.0, 1.0, args.frames))
    blenders = [Blender(s, g, method=method) for s, g in zip(sources, targets)]
    frames = []
    for t in ts:
        for k, b in enumerate(blenders):
            res = b.at(float(t))
            frames.append(
                {
                    "t": float(t),
                    "curve": k,
                    "method": method,
                    "z": np.asarray(res.vertices),
                    "objective": float(res.objective),
                    "closure_error": float(res.closure_error),
                    "iterations": int(res.iterations),
                    "minimal": res.minimal,
                    "self_intersections": self_intersections(res.vertices),
                }
            )
    meta = {"source": source, "target": target, "method": method, "n": n, "curves": len(sources)}

    if ext == ".svg":
        write_text(out, svg_document(frames))
    elif ext == ".json":
        write_text(out, json_document(frames, meta))
    else:
        from tiler.animate.plot import frames_png

        frames_png([(f["t"], [f["z"]]) for f in frames], out)
    if args.plot is not None:
        from tiler.animate.plot import diagnostics_png

        diagnostics_png(sources, targets, args.plot)

    for f in frames:
        curve = f" curve {f['curve']}" if len(sources) > 1 else ""
        print(
            f"t = {f['t']:.4f}{curve}: closure error {f['closure_error']:.2e}, objective {f['objective']:.4g}, "
            f"{f['iterations']} iterations, self-intersections {f['self_intersections']}"
            + ("; closed, but not a strict local minimum (not the smallest correction)" if f["minimal"] is False else "")
        )
    crossing = sum(1 for f in frames if f["self_intersections"])
    print(f"wrote {out} ({len(ts)} frames, {len(sources)} curve(s), n = {n}, {method})"
          + (f"; {crossing} curve(s) self-intersect" if crossing else "")
          + (f"; diagnostics in {args.plot}" if args.plot else ""))
    return 0

"""``tiler bench``: speed benchmarks, printed as tables or ``--json``.

The measuring lives in :mod:`tiler.bench` (plain functions with keyword arguments, importable
without argparse); this module only parses the options and prints the result.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
from collections.abc import Callable
from typing import Any

from tiler.cli.options import add_json_option, add_size_option


def _core(parser: argparse.ArgumentParser) -> Callable[[argparse.Namespace], dict[str, Any]]:
    parser.add_argument("--full", action="store_true", help="also time SLSQP at n = 353 (minutes)")
    parser.add_argument("--repeat", type=int, default=7, metavar="R", help="timed repetitions per point (default: 7)")
    g = parser.add_argument_group("robustness (instead of speed)")
    g.add_argument("--robust", action="store_true",
                   help="held-out random pairs (Fourier, star, jagged, non-convex; random Moebius placements; n 3-2000): "
                        "unlisted jumps in t, folds, false failures, curves of another turning number, non-minima, worse than another closed solution")
    g.add_argument("--pairs", type=int, default=40, metavar="K", help="with --robust: random pairs (default: 40)")
    g.add_argument("--seed", type=int, default=0, metavar="S", help="with --robust: random seed (default: 0)")
    g.add_argument("--quick", action="store_true", help="with --robust: a few small pairs (seconds)")
    g.add_argument("--large", action="store_true",
                   help="with --robust: also circle, ellipse, star, heart of hyperbolic radius 0.5-5, n = 256, each failure "
                        "checked by an SQP from 0 and by multiple shooting from four start vertices (about 20 minutes)")

    def kwargs(args: argparse.Namespace) -> dict[str, Any]:
        if args.robust:
            return {"module": "tiler.bench.robust", "pairs": args.pairs, "seed": args.seed, "quick": args.quick,
                    "large": args.large}
        return {"repeat": args.repeat, "full": args.full}

    return kwargs


def _tiles(parser: argparse.ArgumentParser) -> Callable[[argparse.Namespace], dict[str, Any]]:
    parser.add_argument("--repeat", type=int, default=7, metavar="N", help="runs per row below 10^6 tiles; the median is reported (default: 7; 3 at 10^6)")
    parser.add_argument("--tiling", action="append", metavar="NAME",
                        help="time ~10^5 faces of a uniform tiling instead, e.g. 't{7,3}' (repeatable; see 'tiler tilings')")
    return lambda args: {"repeat": args.repeat, **({"tiling": args.tiling} if args.tiling else {})}


def _render(parser: argparse.ArgumentParser) -> Callable[[argparse.Namespace], dict[str, Any]]:
    parser.add_argument("--frames", type=int, default=30, metavar="N", help="frames timed per row; the median is reported (default: 30)")
    parser.add_argument("--no-baseline", action="store_true", help="skip hypertiling's matplotlib plots (they take ~10-30 s)")
    add_size_option(parser)
    from tiler.render.models import MODEL_NAMES

    parser.add_argument("--model", nargs="+", metavar="NAME", choices=(*MODEL_NAMES, "all"),
                        help=f"also time the default style in these projection models beside the disc ({', '.join(MODEL_NAMES)}, or all)")
    parser.add_argument("--ripple", action="store_true",
                        help="instead: a ripple over {7,3} (32 distinct phases on screen), interleaved with the plain frame (target >= 30 fps at 1024^2)")
    parser.add_argument("--tiling", action="append", metavar="NAME[:KIND]",
                        help="the uniform tilings timed with the motif on one face kind (or all), alternating with {7,3} "
                             "(repeatable; default: 'rr{7,3}:heptagon')")

    def kwargs(args: argparse.Namespace) -> dict[str, Any]:
        if args.ripple:
            return {"function": "measure_ripple", "frames": args.frames, **({"size": tuple(args.size)} if args.size else {})}
        out: dict[str, Any] = {"frames": args.frames, "baseline": not args.no_baseline}
        if args.tiling:
            out["tilings"] = tuple(args.tiling)
        if args.size:
            out["size"] = tuple(args.size)
        if args.model:
            out["models"] = MODEL_NAMES if "all" in args.model else tuple(args.model)
        return out

    return kwargs


def _video(parser: argparse.ArgumentParser) -> Callable[[argparse.Namespace], dict[str, Any]]:
    parser.add_argument("--repeat", type=int, default=3, metavar="N", help="runs per row; the median is reported (default: 3)")
    parser.add_argument("--window-frames", type=int, default=60, metavar="N", help="frames drawn for the window row (default: 60)")
    parser.add_argument("--formats", metavar="EXT,...", help="video formats timed in the encode rows, e.g. mp4,webm (default: all)")
    parser.add_argument("--no-window", action="store_true", help="skip the window row")
    add_size_option(parser, default="1280x720")

    def kwargs(args: argparse.Namespace) -> dict[str, Any]:
        out: dict[str, Any] = {"repeat": args.repeat, "window_frames": args.window_frames, "window": not args.no_window}
        if args.size:
            out["size"] = tuple(args.size)
        if args.formats:
            out["formats"] = tuple(f.strip() for f in args.formats.split(",") if f.strip())
        return out

    return kwargs


#: name: (help, examples, option adder returning the measure() keyword arguments)
BENCHMARKS: dict[str, tuple[str, str, Callable[[argparse.ArgumentParser], Callable[[argparse.Namespace], dict[str, Any]]]]] = {
    "core": ("closing solver: time per blend, SLSQP ratio, convergence (or --robust)",
             "tiler bench core\n  tiler bench core --json --repeat 3\n  tiler bench core --robust --pairs 40", _core),
    "tiles": ("{p,q} tile generation speed, side by side with hypertiling",
              "tiler bench tiles\n  tiler bench tiles --json --repeat 3", _tiles),
    "render": ("renderer frames per second at 1024², side by side with hypertiling's matplotlib plots",
               "tiler bench render\n  tiler bench render --json --frames 60\n  tiler bench render --size 1920x1080 --no-baseline   (the GPU figure)\n  tiler bench render --ripple",
               _render),
    "video": ("the default 4 s / 30 fps / 1280x720 render and the window's frame time",
              "tiler bench video\n  tiler bench video --json --repeat 1", _video),
}


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "bench",
        help="run a benchmark (core solver, tile generation, rendering, video)",
        description="Speed benchmarks: medians over repeated runs, with a baseline measured in the same run.",
    )
    bench_sub = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK")
    for name, (help_text, examples, add_options) in BENCHMARKS.items():
        module = f"tiler.bench.{name}"
        description = (importlib.util.find_spec(module) and _first_paragraph(module)) or help_text
        p = bench_sub.add_parser(name, help=help_text, description=description,
                                 epilog=f"example:\n  {examples}", formatter_class=argparse.RawDescriptionHelpFormatter)
        kwargs = add_options(p)
        add_json_option(p)
        p.set_defaults(func=_runner(module, kwargs))
    parser.set_defaults(func=lambda args: parser.print_help() or 2)


def _first_paragraph(module: str) -> str:
    # the module docstring without importing the module (it may pull in numpy, GL, ...)
    import ast

    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        return ""
    with open(spec.origin, encoding="utf-8") as f:
        doc = ast.get_docstring(ast.parse(f.read())) or ""
    return doc.split("\n\n")[0]


def _runner(module: str, kwargs: Callable[[argparse.Namespace], dict[str, Any]]) -> Callable[[argparse.Namespace], int]:
    def run(args: argparse.Namespace) -> int:
        options = kwargs(args)
        bench = importlib.import_module(options.pop("module", module))
        result = getattr(bench, options.pop("function", "measure"))(**options)
        print(json.dumps(result, indent=2) if args.json else bench.report(result), end="" if not args.json else "\n")
        return 0

    return run

"""``tiler bench``: speed benchmarks, printed as tables or ``--json``."""

from __future__ import annotations

import argparse
import importlib

#: Benchmarks in the order ``tiler bench --help`` lists them (modules under tiler/bench/).
BENCHMARKS = ("core", "tiles", "render", "video")


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "bench",
        help="run a benchmark (core solver, tile generation, rendering, video)",
        description="Speed benchmarks: medians over repeated runs, with a baseline measured in the same run.",
    )
    bench_sub = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK")
    for name in BENCHMARKS:
        try:
            module = importlib.import_module(f"tiler.bench.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"tiler.bench.{name}":
                raise
            continue
        module.register(bench_sub)
    parser.set_defaults(func=lambda args: parser.print_help() or 2)

"""``tiler tilings``: the uniform tilings (Wythoff's construction) and their duals, one line each."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "tilings",
        help="list the uniform tilings of a {p,q} (truncated, rectified, snub, ..., and duals)",
        description=(
            "List the tilings Wythoff's construction makes on the (2, p, q) triangle group: name, "
            "face kinds and vertex configuration. Names work in the Python API as "
            "tiler.tiling(NAME, min_size=...); t{q,p} may also be written 2t{p,q}, and ring "
            "notation like x7x3o is accepted."
        ),
    )
    parser.add_argument("--p", type=int, default=7, help="polygon sides of the regular {p,q} (default: 7)")
    parser.add_argument("--q", type=int, default=3, help="polygons at each vertex (default: 3)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tiler.group.wythoff import tiling_names

    rows = tiling_names(args.p, args.q)
    width = max(len(name) for name, _ in rows)
    for name, text in rows:
        print(f"{name:<{width}}  {text}")
    return 0

"""``tiler shapes``: the built-in motifs, with their vertex counts and a one-line description."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "shapes",
        help="list the built-in shapes usable as --source / --target",
        description=(
            "List the built-in shapes: name, vertex count of the stored outline (dense samples for "
            "smooth and drawn outlines, the corners for polygons), and a description. Any of them, "
            "or an SVG file, can be passed to --source and --target."
        ),
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from core import shapes

    rows = [(name, sum(c.size for c in shapes.outline(name)), shapes.describe(name)) for name in shapes.names()]
    width = max(len(r[0]) for r in rows)
    print(f"{'name':<{width}}  {'vertices':>8}  description")
    for name, count, text in rows:
        print(f"{name:<{width}}  {count:>8}  {text}")
    return 0

#!/usr/bin/env python3
"""Regenerate the README's gallery: PNG stills and one looping GIF in docs/, all rendered by the tool.

    python3 scripts/gallery.py            # writes docs/gallery-*.png and docs/gallery-loop.gif
    python3 scripts/gallery.py --out-dir /tmp/gallery
    python3 scripts/gallery.py --colorings  # only docs/gallery-coloring-*.png

Each picture is a scene (the same keys as a ``--scene`` file), rendered through the public API
(:func:`tiler.render_still`, :func:`tiler.render_video`), so the gallery shows exactly what the
commands produce.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

#: file name -> (scene, caption). Stills at 640x640, t given per scene.
STILLS = {
    "gallery-bat-butterfly.png": (
        {"source": "bat", "target": "butterfly", "p": 7, "q": 3, "t": 0.5},
        "bat → butterfly, t = 0.5, {7,3}, Algorithm 1 (angles)",
    ),
    "gallery-heart-star.png": (
        {"source": "heart", "target": "star", "p": 5, "q": 4, "symmetry": "rotation", "t": 0.5},
        "heart → star, t = 0.5, {5,4}, rotation symmetry",
    ),
    "gallery-fish-bird.png": (
        {"source": "fish", "target": "bird", "p": 4, "q": 5, "symmetry": "kaleidoscope", "t": 0.4, "method": "curvature"},
        "fish → bird, t = 0.4, {4,5}, kaleidoscope, Algorithm 2 (curvature)",
    ),
    "gallery-wolf-flower.png": (
        {"source": "wolf", "target": "flower", "p": 8, "q": 3, "t": 0.6, "style": {"edges": True}},
        "wolf → flower, t = 0.6, {8,3}, with the tiling's edges",
    ),
}

#: Uniform tilings (Wythoff's construction), the motif on one kind of face, the tiling's edges drawn.
UNIFORM = {
    "gallery-t73.png": (
        {"source": "fish", "target": "bird", "tiling": "t{7,3}", "motif_on": "14-gon", "t": 0.3, "style": {"edges": True}},
        "fish → bird on the 14-gons of t{7,3} (3.14.14)",
    ),
    "gallery-rr73.png": (
        {"source": "bat", "target": "butterfly", "tiling": "rr{7,3}", "motif_on": "heptagon", "t": 0.5, "style": {"edges": True}},
        "bat → butterfly on the heptagons of rr{7,3} (3.4.7.4)",
    ),
    "gallery-sr54.png": (
        {"source": "heart", "target": "star", "tiling": "sr{5,4}", "motif_on": "pentagon", "t": 0.5, "style": {"edges": True}},
        "heart → star on the pentagons of the snub sr{5,4} (3.3.4.3.5)",
    ),
    "gallery-tr54.png": (
        {"source": "wolf", "target": "flower", "tiling": "tr{5,4}", "motif_on": "decagon", "t": 0.6, "style": {"edges": True}},
        "wolf → flower on the decagons of tr{5,4} (4.8.10)",
    ),
    "gallery-rr73-all.png": (
        {"source": "fish", "target": "bird", "tiling": "rr{7,3}", "motif_on": "all", "t": 0.3, "style": {"edges": True},
         "faces": {"square": {"source": "heart", "target": "star"}}, "size": "480x480"},
        "fish → bird on the heptagons and triangles, heart → star on the squares of rr{7,3}, each fitted to its face",
    ),
}

#: Three colourings (tiler.group.colorings), at 320x320: by ring with a colormap, by rotation copy,
#: by mirror parity (the mirrored copies one colour, as in Escher's Circle Limit I).
COLORINGS = {
    "gallery-coloring-ring.png": (
        {"source": "bat", "target": "butterfly", "p": 7, "q": 3, "t": 0.5, "coloring": "ring",
         "style": {"palette": "viridis"}},
        "bat → butterfly on {7,3}, coloured by ring (viridis)",
    ),
    "gallery-coloring-copy.png": (
        {"source": "heart", "target": "star", "p": 5, "q": 4, "symmetry": "rotation", "t": 0.5, "coloring": "copy",
         "style": {"palette": "twilight"}},
        "heart → star on {5,4}, rotation symmetry, coloured by copy (twilight)",
    ),
    "gallery-coloring-mirror.png": (
        {"source": "fish", "target": "bird", "p": 4, "q": 5, "symmetry": "kaleidoscope", "t": 0.4, "coloring": "mirror",
         "style": {"palette": "two-tone"}},
        "fish → bird on {4,5}, kaleidoscope, coloured by mirror parity (two-tone)",
    ),
}

#: One still per projection model (tiler.render.models), the same scene in each, at 320x320.
MODELS = {
    f"gallery-model-{name}.png": (
        {"source": "bat", "target": "butterfly", "p": 7, "q": 3, "t": 0.5, "model": name, "style": {"edges": True},
         **window},
        f"the {name} model",
    )
    for name, window in (("disc", {}), ("half-plane", {"zoom": 0.5, "pan": [0.0, 1.0]}), ("klein", {}), ("band", {}),
                         ("hyperboloid", {}), ("hemisphere", {}), ("gans", {"zoom": 0.35}), ("azimuthal", {"zoom": 0.5}))
}

#: The GIF: one ping-pong loop, small enough for a README.
GIF = (
    "gallery-loop.gif",
    {"source": "bat", "target": "butterfly", "p": 7, "q": 3, "size": "320x320",
     "timeline": {"duration": 3.0, "fps": 15, "hold": 0.3}},
    "bat → butterfly → bat, one seamless loop (3 s, 15 fps)",
)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out-dir", default=str(ROOT / "docs"), help="where to write (default: docs/)")
    parser.add_argument("--size", default="640x640", help="size of the stills (default: 640x640)")
    parser.add_argument("--uniform-only", action="store_true", help="only the uniform tilings' stills")
    parser.add_argument("--models", action="store_true", help="only the projection models' pictures")
    parser.add_argument("--colorings", action="store_true", help="only the colourings' pictures")
    parser.add_argument("--only", action="append", metavar="FILE", help="only this still (e.g. gallery-rr73-all.png; repeatable)")
    args = parser.parse_args(argv)

    import tiler

    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if args.only:
        stills = {k: v for k, v in {**STILLS, **UNIFORM}.items() if k in args.only}
        if len(stills) != len(set(args.only)):
            parser.error(f"--only: unknown still(s) {sorted(set(args.only) - set(stills))}")
        args.uniform_only, uniform = True, stills
    else:
        uniform = UNIFORM
    if not args.uniform_only and not args.models:
        for name, (data, caption) in COLORINGS.items():
            start = time.perf_counter()
            tiler.render_still(tiler.Scene.from_dict({**data, "size": "320x320"}), out / name)
            print(f"wrote {out / name}  ({caption}; {time.perf_counter() - start:.1f} s)")
    if args.colorings:
        return 0
    if not args.uniform_only:
        for name, (data, caption) in MODELS.items():
            start = time.perf_counter()
            tiler.render_still(tiler.Scene.from_dict({**data, "size": "320x320"}), out / name)
            print(f"wrote {out / name}  ({caption}; {time.perf_counter() - start:.1f} s)")
    if args.models:
        return 0
    stills = uniform if args.uniform_only else {**STILLS, **UNIFORM}
    for name, (data, caption) in stills.items():
        start = time.perf_counter()
        scene = tiler.Scene.from_dict({"size": args.size, **data})  # (a still may name its own size)
        tiler.render_still(scene, out / name)
        print(f"wrote {out / name}  ({caption}; {time.perf_counter() - start:.1f} s)")
    if args.uniform_only:
        return 0
    name, data, caption = GIF
    report = tiler.render_video(tiler.Scene.from_dict(data), out / name, progress=False)
    print(f"wrote {out / name}  ({caption}; {report.frames} frames, {report.seconds:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

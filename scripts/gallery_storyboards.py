#!/usr/bin/env python3
"""Regenerate the README's storyboard gallery: sequences, blending to infinity, networks, aligned corners, ripples.

    python3 scripts/gallery_storyboards.py            # writes docs/story-*.png and docs/story-*.gif
    python3 scripts/gallery_storyboards.py --out-dir /tmp/gallery
    python3 scripts/gallery_storyboards.py --only story-ripple.gif

Every picture is a scene (the keys of a version-2 ``--scene`` file) rendered through the public
API (:func:`tiler.render_still`, :func:`tiler.render_video`), so it shows what the commands make.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

_SEQ = [{"shape": "bat"}, {"shape": "butterfly"}, {"shape": "fish"}]

#: file name -> (scene, caption). Stills at 480x480.
STILLS = {
    "story-infinity-0.png": ({"version": 2, "source": "bat", "target": "infinity", "direction": 30.0, "t": 0.0}, "t = 0"),
    "story-infinity-1.png": ({"version": 2, "source": "bat", "target": "infinity", "direction": 30.0, "t": 0.3}, "t = 0.3"),
    "story-infinity-2.png": ({"version": 2, "source": "bat", "target": "infinity", "direction": 30.0, "t": 0.6}, "t = 0.6"),
    "story-wolf-bat.png": (
        {"version": 2, "source": "wolf-face", "target": "bat-body", "pairing": "nearest", "t": 0.5, "p": 5, "q": 4},
        "wolf-face (4 curves) → bat-body (3 curves) at t = 0.5, the nose shrinking to a point",
    ),
    "story-align-shift.png": ({"version": 2, "source": "bat", "target": "butterfly", "t": 0.5, "align": "shift"}, "align = shift"),
    "story-align-features.png": ({"version": 2, "source": "bat", "target": "butterfly", "t": 0.5, "align": "features"}, "align = features"),
}

GIFS = {
    "story-sequence.gif": (
        {"version": 2, "motif": _SEQ, "p": 7, "q": 3, "size": "320x320",
         "timeline": {"duration": 6.0, "fps": 12, "mode": "cycle", "hold": 0.3}},
        "bat → butterfly → fish → bat (--loop cycle), 6 s",
    ),
    "story-infinity.gif": (
        {"version": 2, "source": "bat", "target": "infinity", "direction": 30.0, "size": "320x320",
         "timeline": {"duration": 4.0, "fps": 12}},
        "bat → infinity → bat (--to-infinity 30), 4 s",
    ),
    "story-ripple.gif": (
        {"version": 2, "source": "bat", "target": "butterfly", "ripple": "distance", "ripple_wavelength": 3.0,
         "size": "256x256", "timeline": {"duration": 4.0, "fps": 10}},
        "bat → butterfly → bat travelling outward (--ripple distance --ripple-wavelength 3), 4 s",
    ),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out-dir", default=str(ROOT / "docs"), help="where to write (default: docs/)")
    parser.add_argument("--size", default="480x480", help="size of the stills (default: 480x480)")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="write only these files (e.g. story-ripple.gif)")
    args = parser.parse_args(argv)
    keep = (lambda name: name in args.only) if args.only else (lambda name: True)

    import tiler

    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for name, (data, caption) in STILLS.items():
        if not keep(name):
            continue
        start = time.perf_counter()
        tiler.render_still(tiler.Scene.from_dict({**data, "size": args.size}), out / name)
        print(f"wrote {out / name}  ({caption}; {time.perf_counter() - start:.1f} s)")
    for name, (data, caption) in GIFS.items():
        if not keep(name):
            continue
        report = tiler.render_video(tiler.Scene.from_dict(data), out / name, progress=False)
        print(f"wrote {out / name}  ({caption}; {report.frames} frames, {report.seconds:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

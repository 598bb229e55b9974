"""``tiler demo``: the whole tool on its built-in defaults — a looping video and a still."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

EXAMPLES = """\
examples:
  tiler demo
  tiler demo --out-dir /tmp/demo

It renders a bat blending into a butterfly (Algorithm 1, by lengths and exterior angles) as the
motif of the {7,3} tiling: DIR/bat-butterfly.mp4 (a 4 s loop, 0 -> 1 -> 0, 1280x720) and
DIR/bat-butterfly.png (the in-between curve at t = 0.5, 1024x1024).
"""

#: The demo's scene: the defaults of every option, written out so the demo never drifts.
DEMO = {
    "source": "bat",
    "target": "butterfly",
    "method": "angle",
    "p": 7,
    "q": 3,
    "t": 0.5,
    "timeline": {"duration": 4.0, "fps": 30, "mode": "pingpong", "easing": "smoothstep", "hold": 0.5},
}


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "demo",
        help="render the demo: a looping bat -> butterfly video and a still on {7,3}",
        description="Render a short looping MP4 and a PNG still of two built-in motifs blending on {7,3}.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--out-dir", default="tiler-demo", metavar="DIR", help="folder to write into, created if missing (default: ./tiler-demo/)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import sys

    from tiler.animate.export import render_still, render_video
    from tiler.animate.scene import Scene

    out = Path(args.out_dir)
    if out.exists() and not out.is_dir():
        raise NotADirectoryError(f"--out-dir {str(out)!r} is a file, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(f"cannot create --out-dir {str(out)!r}: {exc.strerror or exc}") from None
    scene = Scene.from_dict(DEMO)
    video = out / "bat-butterfly.mp4"
    still = out / "bat-butterfly.png"
    report = render_video(scene.with_overrides(size=(1280, 720)), video)
    if report.summary:
        print(f"tiler: warning: {report.summary}", file=sys.stderr)
    render_still(scene.with_overrides(size=(1024, 1024)), still)
    print(f"wrote {_shown(video)}  ({report.frames} frames, 1280x720, loops seamlessly; {report.seconds:.1f} s)")
    print(f"wrote {_shown(still)}  (t = {scene.t}, 1024x1024)")
    return 0


def _shown(path: Path) -> str:
    try:
        return os.path.relpath(path)
    except ValueError:
        return str(path)

"""tiler.render.context: the software rasterizer's allocator setting, measured in page faults."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

_FRAMES = textwrap.dedent("""
    import resource, sys
    import tiler.render.renderer as R
    if sys.argv[1] == "off":
        R.keep_freed_memory = lambda: False
    from core import shapes
    from tiler.group.tiles import tiles as make_tiles
    motif = [0.3 * shapes.get("star", 256)]
    with R.Renderer((1024, 1024)) as r:
        if not R.is_software(r.ctx):
            print("hardware"); sys.exit(0)
        tiles = make_tiles(7, 3, min_size=1.0 / r.geometry()[0])
        for _ in range(3):
            r.frame(motif, tiles)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        for _ in range(8):
            r.frame(motif, tiles)
        print((resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before) / 8)
""")


def _faults_per_frame(mode: str) -> float | None:
    out = subprocess.run([sys.executable, "-c", _FRAMES, mode], capture_output=True, text=True, cwd=ROOT,
                         timeout=300, check=True).stdout.split()[-1]
    return None if out == "hardware" else float(out)


def test_keep_freed_memory_is_set_once_where_glibc_has_mallopt(ctx):
    from tiler.render import context

    if not sys.platform.startswith("linux"):
        pytest.skip("glibc's mallopt is Linux's")
    assert context.keep_freed_memory() is True
    assert context.keep_freed_memory() is True  # cached: called by every renderer
    assert context.is_software(ctx) == ("llvmpipe" in ctx.info["GL_RENDERER"].lower())


def test_frames_on_llvmpipe_fault_far_fewer_pages_in_again(gl_context):
    """The same frame drawn again and again: llvmpipe frees its per-draw buffers after each
    frame, and with glibc's default thresholds the next frame maps and faults them in afresh."""
    if not sys.platform.startswith("linux"):
        pytest.skip("glibc's mallopt is Linux's")
    on, off = _faults_per_frame("on"), _faults_per_frame("off")
    if on is None:
        pytest.skip("not a software rasterizer")
    # measured at 1024² on {7,3}: 190-300 faults a frame without, 90-125 with
    assert on < 0.75 * off

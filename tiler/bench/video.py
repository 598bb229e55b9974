"""``tiler bench video``: the default video render against its parts, per format, and the window's frame time.

Rows (medians over ``--repeat`` runs, all in this process except the window):

- ``encode mp4 pipe``: synthetic frames through the ffmpeg program's pipe (imageio-ffmpeg), the
  route used before PyAV, kept as the baseline;
- ``encode .EXT``: the same frames through PyAV for each format (``--formats``);
- ``solve + draw``: the motif per frame (core's Blender) and the offscreen render with read-back,
  no encoding;
- ``render mp4 pipe`` and ``tiler render``: the whole default render (4 s, 30 fps, 1280×720,
  bat → butterfly on {7,3}) through the pipe and through PyAV; target <= 10 s, i.e. >= 12
  encoded frames per second, and PyAV within 10 % of the pipe;
- ``render sequence``: the same render of a 3-motif sequence (``tiler render --sequence
  bat,butterfly,fish``: bat → butterfly → fish → butterfly → bat, each segment its own
  warm-started Blender), alternating with ``tiler render`` run by run; target <= 1.2× its time;
- ``window``: the median frame time of ``tiler window --frames`` at 1024×1024 (vsync off), under
  Xvfb when DISPLAY is unset and ``xvfb-run`` exists; otherwise "not measured".
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from tiler.bench.timing import printed, time_calls

TARGET_SECONDS = 10.0
#: the 3-motif sequence's render over the default render's, at most
SEQUENCE_RATIO = 1.2
#: the sequence of the ``render sequence`` row
SEQUENCE = ("bat", "butterfly", "fish")


def _cpu_seconds() -> float:
    """CPU seconds of this process and its waited-for children (the ffmpeg of the pipe)."""
    import resource

    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _timed(fn, repeat: int) -> tuple[float, float]:
    """Median wall and CPU seconds of ``repeat`` calls. On a shared, oversubscribed machine the
    wall time mostly measures the others' load; the CPU time is the work done."""
    walls, cpus = [], []
    for _ in range(repeat):
        cpu0 = _cpu_seconds()
        walls.append(time_calls(fn, 1).median)
        cpus.append(_cpu_seconds() - cpu0)
    return statistics.median(walls), statistics.median(cpus)


def _median_time(fn, repeat: int) -> tuple[float, float]:
    return _timed(fn, repeat)


def measure(
    repeat: int = 3,
    window_frames: int = 60,
    size: tuple[int, int] | None = None,
    formats: tuple[str, ...] | None = None,
    window: bool = True,
) -> dict:
    """Time the rows above; ``formats`` are extensions of :data:`tiler.animate.video.FORMATS`."""
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat}")
    import numpy as np

    from tiler.render.renderer import Renderer
    from tiler.animate.animation import Animation
    from tiler.animate.export import render_video
    from tiler.defaults import VIDEO_SIZE
    from tiler.animate.scene import Scene
    from tiler.animate.video import FORMATS, VideoWriter

    size = tuple(size or VIDEO_SIZE)
    formats = tuple(FORMATS) if formats is None else tuple(f if f.startswith(".") else "." + f for f in formats)
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise ValueError(f"unknown video format {unknown[0]!r}: choose from {', '.join(FORMATS)}")
    scene = Scene(size=size)
    tl = scene.timeline
    n = tl.n_frames
    w, h = size
    results: dict = {"frames": n, "size": f"{w}x{h}", "fps": tl.fps, "duration_s": tl.duration, "repeat": repeat}
    tmp = Path(tempfile.mkdtemp(prefix="tiler-bench-video-"))
    try:
        frames = [np.full((h, w, 4), 255, np.uint8) for _ in range(4)]
        for k, f in enumerate(frames):
            f[:, :, k % 3] = np.linspace(0, 255, w, dtype=np.uint8)[None, :]

        def encode_only(suffix: str, backend: str = "av"):
            def run() -> None:
                with VideoWriter(tmp / f"encode{suffix}", (w, h), tl.fps, backend=backend) as video:
                    for k in range(n):
                        video.write(frames[k % 4])

            return run

        def solve_draw() -> None:
            anim = Animation(scene, size)
            with Renderer(size, style=anim.style) as renderer:
                view = anim.view(0.0)
                tiles = anim.tiles(view)
                for t in tl.frame_t():
                    renderer.frame(anim.motif(t), tiles, view=view.matrix)

        def full(backend: str, which: Scene = scene):
            return lambda: render_video(which, tmp / "render.mp4", progress=False, backend=backend)

        sequence = scene.with_overrides(sequence=",".join(SEQUENCE))
        full("av")()  # warm-up: JIT compilation, shader compilation, caches
        full("av", sequence)()
        rows = [("encode mp4 pipe", _median_time(encode_only(".mp4", "pipe"), repeat))]
        rows += [(f"encode {suffix}", _median_time(encode_only(suffix), repeat)) for suffix in formats]
        rows.append(("solve + draw", _median_time(solve_draw, repeat)))
        # Alternate the two full renders so that load drifting over the run hits both alike.
        runs = {"pipe": full("pipe"), "av": full("av"), "sequence": full("av", sequence)}
        timed: dict[str, list[tuple[float, float]]] = {name: [] for name in runs}
        for k in range(repeat):
            for name in ("pipe", "av", "sequence") if k % 2 == 0 else ("sequence", "av", "pipe"):
                timed[name].append(_timed(runs[name], 1))
        for label, name in (("render mp4 pipe", "pipe"), ("tiler render", "av"), ("render sequence", "sequence")):
            rows.append((label, (statistics.median(t[0] for t in timed[name]), statistics.median(t[1] for t in timed[name]))))
        results["rows"] = [
            {"name": name, "seconds": s, "cpu_seconds": c, "frames_per_s": n / s} for name, (s, c) in rows
        ]
        seq, av, pipe = rows[-1][1], rows[-2][1], rows[-3][1]
        results["render_seconds"] = av[0]
        results["pipe_render_seconds"] = pipe[0]
        results["av_over_pipe"] = av[0] / pipe[0]
        results["av_over_pipe_cpu"] = av[1] / pipe[1]
        results["target_seconds"] = TARGET_SECONDS
        results["meets_target"] = av[0] <= TARGET_SECONDS
        results["sequence"] = list(SEQUENCE)
        results["sequence_seconds"] = seq[0]
        # the ratio of the medians of runs taken in alternation (the same phases of the machine's load)
        results["sequence_over_render"] = seq[0] / av[0]
        results["sequence_over_render_cpu"] = seq[1] / av[1]
        results["sequence_target_ratio"] = SEQUENCE_RATIO
        results["meets_sequence_target"] = results["sequence_over_render"] <= SEQUENCE_RATIO
        results["window"] = _window_frame_time(window_frames, tmp) if window else {"measured": False, "reason": "--no-window"}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return results


def _window_frame_time(frames: int, tmp: Path) -> dict:
    cmd = [sys.executable, "-m", "tiler", "window", "--frames", str(frames), "--size", "1024x1024", "--stats-json", str(tmp / "window.json")]
    if not os.environ.get("DISPLAY"):
        xvfb = shutil.which("xvfb-run")
        if xvfb is None:
            return {"measured": False, "reason": "DISPLAY is unset and xvfb-run is not installed"}
        cmd = [xvfb, "-a", "-s", "-screen 0 1280x1024x24"] + cmd
        where = "Xvfb"
    else:
        where = f"DISPLAY={os.environ['DISPLAY']}"
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        return {"measured": False, "reason": "the window did not finish within 600 s"}
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return {"measured": False, "reason": f"tiler window failed: {last}"}
    data = json.loads((tmp / "window.json").read_text())
    times = data["frame_times_s"][2:] or data["frame_times_s"]
    return {
        "measured": True,
        "where": where,
        "frames": data["frames"],
        "framebuffer_size": data["framebuffer_size"],
        "median_ms": 1000 * statistics.median(times),
        "p90_ms": 1000 * sorted(times)[int(0.9 * (len(times) - 1))],
    }


def report(results: dict) -> str:
    """The table of a :func:`measure` result, as text."""
    return printed(_print_table, results)


def _print_table(results: dict) -> None:
    print(
        f"tiler bench video: {results['frames']} frames, {results['size']}, {results['fps']:g} fps "
        f"(median of {results['repeat']})"
    )
    print(f"{'step':<18}{'seconds':>10}{'cpu s':>10}{'frames/s':>12}")
    for row in results["rows"]:
        print(f"{row['name']:<18}{row['seconds']:>10.2f}{row.get('cpu_seconds', float('nan')):>10.2f}{row['frames_per_s']:>12.1f}")
    verdict = "meets" if results["meets_target"] else "MISSES"
    print(f"target: tiler render <= {TARGET_SECONDS:g} s (>= {results['frames'] / TARGET_SECONDS:g} frames/s): {verdict}")
    if "av_over_pipe" in results:
        ratio = results["av_over_pipe"]
        print(f"PyAV render / ffmpeg pipe render: {ratio:.2f} wall ({'within' if ratio <= 1.1 else 'OUTSIDE'} 10 %), "
              f"{results['av_over_pipe_cpu']:.2f} CPU")
    if "sequence_over_render" in results:
        ratio = results["sequence_over_render"]
        print(f"sequence {' -> '.join(results['sequence'])} / tiler render: {ratio:.2f} wall, "
              f"{results['sequence_over_render_cpu']:.2f} CPU (target <= {results['sequence_target_ratio']:g}: "
              f"{'meets' if results['meets_sequence_target'] else 'MISSES'})")
    win = results["window"]
    if win["measured"]:
        fw, fh = win["framebuffer_size"]
        print(f"window {fw}x{fh} ({win['where']}): median {win['median_ms']:.1f} ms/frame, p90 {win['p90_ms']:.1f} ms ({win['frames']} frames)")
    else:
        print(f"window 1024x1024: not measured ({win['reason']})")

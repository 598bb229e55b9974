"""``tiler bench render``: frames per second of the GPU renderer, with hypertiling's matplotlib plots as the baseline.

For {7,3} and {6,4} at 1024×1024: the bat→butterfly motif at t = 1/2 (512 vertices per curve), one
copy per tile, tiles culled to the pixel (``tiler.tiles(min_size=1 px)``), shader anti-aliasing,
each figure the median over ``--frames`` frames including the read-back into a numpy array:
the default filled style, outlines only, tiling edges only, the default style with 4× MSAA
(clamped to the context's max_samples), and the default style with a new motif uploaded every
frame (as in an animation, where t changes), also with 4,096 and 65,536 vertices per curve
(each over a fifth of the frames: the cost of triangulating a large motif every frame). In the same run the same tiling is drawn by
hypertiling's matplotlib plotting to a 1024² PNG: ``plot_geodesic`` (true geodesic edges, the
like-for-like picture of the edges-only style) and ``plot_tiling`` (straight edges), each once,
for the hypertiling layer count whose polygon count is nearest ours.
Targets (2-core llvmpipe, MSAA off, 1024²): outlines >= 30 fps, default >= 20 fps, >= 100× faster
than plot_geodesic and faster than plot_tiling. ``--size 1920x1080`` gives the figure asked of a
GPU machine (target >= 300 fps there, read-back included). ``models`` adds the default style in
each projection model beside the disc, in the same run (target: every model >= half the disc's fps).
``--ripple``: only a ripple over {7,3} at 1024² (``tiler.animate.ripple``): a loop of 32 in-between
motifs (512 vertices per curve) uploaded once, each tile at its own frame on a one-armed spiral
(angle and hyperbolic distance from the centre), so that all 32 phases are on screen, the step advancing every
frame; alternating frame by frame with the plain default-style frame (one motif, unchanged) and
the plain animated frame (a new motif every frame), so the ratios hold on a loaded machine
(target: ripple >= 30 fps).
``tilings`` (default rr{7,3} with the motif on its heptagons; ``--tiling 'NAME[:KIND]'`` instead)
adds uniform tilings with the motif on one face kind (or ``all``), default style, timed frame by
frame alternately with {7,3} (each on its own renderer, so neither re-uploads its instances):
target >= 0.6x the {7,3} fps.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import time

from tiler.bench.timing import printed, time_calls

TILINGS = ((7, 3), (6, 4))
SIZE = (1024, 1024)
N_VERTICES = 512
#: Vertex counts per curve of the extra "new motif/frame" rows (a motif's size scaling).
LARGE = (4096, 65536)
#: Uniform tilings timed beside {7,3} (``NAME:KIND``).
UNIFORM = ("rr{7,3}:heptagon",)


def _median_fps(fn, frames: int) -> tuple[float, float]:
    """(median, best) frames per second over ``frames`` timed calls after one warm-up call."""
    timing = time_calls(fn, frames, warmup=1)  # warm-up: shader compilation, first uploads
    return 1.0 / timing.median, 1.0 / timing.best


def _motif(p: int, q: int, n: int = N_VERTICES) -> list:
    import core
    from tiler.animate.motifs import motif_pair

    src, tgt = motif_pair("bat", "butterfly", n=n, p=p, q=q, symmetry="tile")
    return [core.blend(s, t, 0.5).vertices for s, t in zip(src, tgt)]


def _hypertiling_times(p: int, q: int, n_tiles: int, size: tuple[int, int]) -> dict:
    os.environ.setdefault("MPLBACKEND", "Agg")
    try:
        from hypertiling import HyperbolicTiling
        from hypertiling.graphics.plot import plot_geodesic, plot_tiling
    except ImportError:
        return {"note": "hypertiling (and matplotlib) not installed: pip install 'hyperblend-tiler[bench]'"}
    import matplotlib.pyplot as plt

    counts = {}
    with contextlib.redirect_stdout(io.StringIO()):
        for layers in range(2, 12):
            counts[layers] = len(HyperbolicTiling(p, q, layers))
            if counts[layers] > 4 * n_tiles:
                break
        layers = min(counts, key=lambda k: abs(math.log(counts[k] / n_tiles)))
        tiling = HyperbolicTiling(p, q, layers)
    out = {"ht_layers": layers, "ht_polygons": counts[layers]}
    for name, plot in (("plot_geodesic", lambda: plot_geodesic(tiling, color="k", unitcircle=True)),
                       ("plot_tiling", lambda: plot_tiling(tiling, colors="tab:orange", unitcircle=True))):
        start = time.perf_counter()
        ax = plot()
        fig = ax.figure
        fig.set_size_inches(size[0] / 256, size[1] / 256)
        fig.savefig(io.BytesIO(), format="png", dpi=256)
        out[f"{name}_s"] = time.perf_counter() - start
        plt.close(fig)
    return out


def _new_motif_fps(renderer, motif: list, tiles, frames: int) -> tuple[float, float]:
    """Frames per second when every frame brings a new motif (as in an animation, where t
    changes): two variants a hair apart alternate, so each frame uploads and triangulates."""
    import numpy as np

    wobble = [[np.asarray(c) * (1 - 1e-9 * k) for c in motif] for k in range(2)]
    counter = iter(range(10**9))
    return _median_fps(lambda: renderer.frame(wobble[next(counter) % 2], tiles), frames)


def _uniform_rows(renderer, tilings: tuple[str, ...], frames: int, size: tuple[int, int]) -> list[dict]:
    """Default-style fps of uniform tilings (``NAME`` or ``NAME:KIND``) against {7,3}, alternating frame by frame."""
    import time as _time

    import numpy as np

    from tiler.group.tiles import tiles as make_tiles
    from tiler.group.wythoff import tiling
    from tiler.render.renderer import Renderer
    from tiler.render.uniform import face_instances, fit_motif, select_kind

    radius, _ = renderer.geometry()
    base_motif = _motif(7, 3)
    base = make_tiles(7, 3, min_size=1.0 / radius)
    rows = []
    with Renderer(size) as other:  # its own (standalone) context: each renderer keeps its instances
        for spec in tilings:
            name, _, kind = spec.partition(":")
            t = tiling(name, min_size=1.0 / radius)
            fi = face_instances(t, kind or 0)
            p, q = t.p, t.q
            motif = _motif(p, q)
            curves = fi.fit(motif) if hasattr(fi, "fit") else fit_motif(motif, p, q, t.kinds[select_kind(t, kind or 0)])
            renderer.frame(base_motif, base)
            other.frame(curves, fi)
            a, b = [], []
            for _ in range(frames):
                start = _time.perf_counter()
                renderer.frame(base_motif, base)
                a.append(_time.perf_counter() - start)
                start = _time.perf_counter()
                other.frame(curves, fi)
                b.append(_time.perf_counter() - start)
            base_fps, fps = 1 / float(np.median(a)), 1 / float(np.median(b))
            rows.append({"tiling": t.name, "kind": kind or t.kinds[0].name, "faces": len(fi), "drawn": other.stats.drawn,
                         "edges": other.stats.edges, "fps": fps, "base_fps": base_fps, "ratio": fps / base_fps})
    return rows


def measure(frames: int = 30, baseline: bool = True, size: tuple[int, int] = SIZE,
            large: tuple[int, ...] = LARGE, large_frames: int | None = None, models: tuple[str, ...] = (),
            tilings: tuple[str, ...] = UNIFORM) -> dict:
    """Run the benchmark (module docstring) and return its figures as a dict.

    ``large``: vertex counts per curve of the extra "new motif/frame" rows, each timed over
    ``large_frames`` frames (default: a fifth of ``frames``, at least 1). ``models``: projection
    models whose default-style frames are timed beside the disc's in the same run.
    """
    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.renderer import Renderer
    from tiler.render.style import Style

    rows = []
    with Renderer(size) as renderer:
        ctx = renderer.ctx
        info = {"renderer": ctx.info.get("GL_RENDERER", "?"), "max_samples": int(ctx.max_samples)}
        for p, q in TILINGS:
            motif = _motif(p, q)
            radius, _ = renderer.geometry()
            tiles = make_tiles(p, q, min_size=1.0 / radius)
            styles = {
                "default": Style(),
                "outlines": Style(fill=False),
                "edges": Style(fill=False, outlines=False, edges=True),
                "msaa4": Style(msaa=4),
            }
            row = {"p": p, "q": q, "tiles": len(tiles), "vertices": sum(len(c) for c in motif)}
            for name, style in styles.items():
                row[f"{name}_fps"], row[f"{name}_best_fps"] = _median_fps(lambda: renderer.frame(motif, tiles, style=style), frames)
                if name == "default":
                    row["drawn"] = renderer.stats.drawn
                    row["segments"] = renderer.stats.segments
                    row["triangles"] = renderer.stats.triangles
            # an animation changes the motif every frame: upload + triangulate each time
            row["new_motif_fps"], row["new_motif_best_fps"] = _new_motif_fps(renderer, motif, tiles, frames)
            for n in large:
                row[f"new_motif_{n}_fps"], row[f"new_motif_{n}_best_fps"] = _new_motif_fps(
                    renderer, _motif(p, q, n), tiles, large_frames or max(1, frames // 5))
            row["samples"] = renderer.samples(styles["msaa4"])
            if models:
                row["models"] = {}
                for name in dict.fromkeys(("disc", *models)):
                    fps, best = _median_fps(lambda: renderer.frame(motif, tiles, style=styles["default"], model=name), frames)
                    row["models"][name] = {"fps": fps, "best_fps": best, "drawn": renderer.stats.drawn,
                                           "segments": renderer.stats.segments}
            if baseline:
                row.update(_hypertiling_times(p, q, len(tiles), size))
                if "plot_geodesic_s" in row:
                    row["vs_geodesic"] = row["plot_geodesic_s"] * row["default_fps"]
                    row["vs_geodesic_edges"] = row["plot_geodesic_s"] * row["edges_fps"]
                    row["vs_tiling"] = row["plot_tiling_s"] * row["default_fps"]
            rows.append(row)
        uniform = _uniform_rows(renderer, tuple(tilings), frames, size) if tilings else []
    return {
        "size": list(size),
        "frames": frames,
        "info": info,
        "rows": rows,
        "uniform": uniform,
        "targets": {"outlines_fps": 30, "default_fps": 20, "vs_geodesic": 100, "vs_tiling": 1},
    }


#: The ripple row: {p,q}, loop steps (distinct phases), and the fps target.
RIPPLE_TILING = (7, 3)
RIPPLE_STEPS = 32


def measure_ripple(frames: int = 30, size: tuple[int, int] = SIZE, steps: int = RIPPLE_STEPS, n: int = N_VERTICES) -> dict:
    """The ripple row (module docstring): frames per second of the ripple and, interleaved, of the plain paths."""
    import numpy as np

    import core
    from tiler.animate.motifs import motif_pair
    from tiler.animate.ripple import Ripple, phases, tile_lags
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.loop_layer import MotifLoop
    from tiler.render.renderer import Renderer

    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    p, q = RIPPLE_TILING
    src, tgt = motif_pair("bat", "butterfly", n=n, p=p, q=q, symmetry="tile")
    ts = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(steps) / steps)  # a seamless loop of t
    loop = MotifLoop([[core.blend(s, t, x).vertices for s, t in zip(src, tgt)] for x in ts])
    plain = loop.frames[steps // 2]
    wobble = [[c * (1 - 1e-9 * k) for c in plain] for k in range(2)]
    with Renderer(size) as renderer:
        info = {"renderer": renderer.ctx.info.get("GL_RENDERER", "?")}  # (current only until the first frame)
        radius, _ = renderer.geometry()
        tiles = make_tiles(p, q, min_size=1.0 / radius)
        # a spiral (one arm) whose wavelength is the drawn tiles' largest distance: the angle
        # spreads every ring's tiles over the whole loop, so every phase is on screen
        renderer.frame(plain, tiles)
        drawn = renderer._motif.plan.visible
        dist = phases(Ripple("distance", wavelength=1.0), tiles)
        wavelength = float(dist[drawn].max())
        lag = tile_lags(phases(Ripple("spiral", wavelength=wavelength), tiles), steps)
        counter = iter(range(10**9))
        calls = {
            "ripple": lambda: renderer.frame(loop.at(next(counter), lag), tiles),
            "plain": lambda: renderer.frame(plain, tiles),
            "new_motif": lambda: renderer.frame(wobble[next(counter) % 2], tiles),
        }
        for fn in calls.values():
            fn()  # warm-up: compile, upload, triangulate the loop's levels
        for _ in range(steps):
            calls["ripple"]()
        seen = len(np.unique(lag[renderer._loop.plan.visible]))
        times: dict[str, list[float]] = {name: [] for name in calls}
        cpu: dict[str, list[float]] = {name: [] for name in calls}
        for _ in range(frames):
            for name, fn in calls.items():
                start, start_cpu = time.perf_counter(), time.process_time()
                fn()
                times[name].append(time.perf_counter() - start)
                cpu[name].append(time.process_time() - start_cpu)  # all threads: llvmpipe's too
        stats = renderer.stats
    med = {name: float(np.median(v)) for name, v in times.items()}
    return {
        "size": list(size), "frames": frames, "info": info, "p": p, "q": q, "tiles": len(tiles),
        "drawn": stats.drawn, "steps": steps, "phases_on_screen": seen, "wavelength": wavelength,
        **{f"{name}_fps": 1.0 / v for name, v in med.items()},
        **{f"{name}_best_fps": 1.0 / min(times[name]) for name in times},
        **{f"{name}_cpu_ms": 1e3 * float(np.median(v)) for name, v in cpu.items()},
        "vs_plain": med["plain"] / med["ripple"], "vs_new_motif": med["new_motif"] / med["ripple"],
        "targets": {"ripple_fps": 30},
    }


def report_ripple(res: dict) -> str:
    """The ripple row as text."""
    lines = [
        f"ripple: {{{res['p']},{res['q']}}} at {res['size'][0]}x{res['size'][1]} on {res['info']['renderer']}, "
        f"{res['tiles']} tiles ({res['drawn']} drawn), a loop of {res['steps']} motifs, {res['phases_on_screen']} "
        f"distinct phases on screen (spiral, wavelength {res['wavelength']:.2f}); fps incl. read-back, "
        f"median (best) of {res['frames']} frames, the three interleaved frame by frame; CPU per frame "
        f"(median, the process's threads, llvmpipe's included: steadier than fps on a shared machine):",
        f"  ripple           {res['ripple_fps']:8.1f} ({res['ripple_best_fps']:.0f})   {res['ripple_cpu_ms']:6.1f} ms CPU",
        f"  plain, one motif {res['plain_fps']:8.1f} ({res['plain_best_fps']:.0f})   {res['plain_cpu_ms']:6.1f} ms CPU"
        f"   ripple / plain: {res['vs_plain']:.2f}x",
        f"  plain, new motif {res['new_motif_fps']:8.1f} ({res['new_motif_best_fps']:.0f})   {res['new_motif_cpu_ms']:6.1f} ms CPU"
        f"   ripple / new motif: {res['vs_new_motif']:.2f}x",
        f"target: ripple >= {res['targets']['ripple_fps']} fps: {'met' if res['ripple_fps'] >= res['targets']['ripple_fps'] else 'NOT met'}",
    ]
    return "\n".join(lines) + "\n"


def _cell(row: dict, name: str) -> str:
    return f"{row[name + '_fps']:.1f} ({row[name + '_best_fps']:.0f})"


def report(res: dict) -> str:
    """The table of a :func:`measure` (or :func:`measure_ripple`) result, as text."""
    if "phases_on_screen" in res:
        return report_ripple(res)
    return printed(_print_table, res)


def _print_table(res: dict) -> None:
    info = res["info"]
    print(f"renderer: {res['size'][0]}x{res['size'][1]}, frames per second incl. read-back, median (best) of {res['frames']} frames, "
          f"on {info['renderer']} (max_samples {info['max_samples']}); MSAA: default style at 4x")
    large = sorted({int(k.split("_")[2]) for r in res["rows"] for k in r if k.startswith("new_motif_") and k.split("_")[2].isdigit() and k.endswith("_best_fps")})
    cols = ("default", "outlines", "edges", "msaa4", "new_motif") + tuple(f"new_motif_{n}" for n in large)
    heads = ("default", "outlines", "edges only", "MSAA 4x", "new motif/frame") + tuple(f"new motif {n}" for n in large)
    print(f"{'{p,q}':>6} {'tiles':>6} {'drawn':>6} {'segments':>9}" + "".join(f"{c:>17}" for c in heads))
    for r in res["rows"]:
        cells = "".join(f"{_cell(r, c):>17}" for c in cols)
        print(f"{'{%d,%d}' % (r['p'], r['q']):>6} {r['tiles']:>6} {r['drawn']:>6} {r['segments']:>9}{cells}")
    base = [r for r in res["rows"] if "plot_geodesic_s" in r]
    notes = {r["note"] for r in res["rows"] if "note" in r}
    for note in notes:
        print("note:", note)
    if base:
        print(f"hypertiling, same tiling to a {res['size'][0]}x{res['size'][1]} PNG (matplotlib), once each:")
        print(f"{'{p,q}':>6} {'layers':>6} {'polygons':>8} {'plot_geodesic':>14} {'plot_tiling':>12} {'x geodesic':>11} {'x geod/edges':>13} {'x tiling':>9}")
        for r in base:
            print(f"{'{%d,%d}' % (r['p'], r['q']):>6} {r['ht_layers']:>6} {r['ht_polygons']:>8} {r['plot_geodesic_s']:>12.2f} s {r['plot_tiling_s']:>10.3f} s "
                  f"{r['vs_geodesic']:>10.0f}x {r['vs_geodesic_edges']:>12.0f}x {r['vs_tiling']:>8.1f}x")
        print("  (x = how many of our default-style frames fit in one hypertiling plot; geod/edges: our edges-only style)")
    with_models = [r for r in res["rows"] if "models" in r]
    if with_models:
        print("projection models, default style, fps median (best), tiles drawn, and the fraction of the disc's fps:")
        for r in with_models:
            disc = r["models"]["disc"]["fps"]
            for name, m in r["models"].items():
                print(f"{'{%d,%d}' % (r['p'], r['q']):>6} {name:>12} {m['fps']:>8.1f} ({m['best_fps']:.0f}) {m['drawn']:>6} tiles "
                      f"{m['segments']:>8} segments {m['fps'] / disc:>6.2f}x")
        worst = min(m["fps"] / r["models"]["disc"]["fps"] for r in with_models for m in r["models"].values())
        print(f"target: every model >= 0.5x the disc: {'met' if worst >= 0.5 else 'NOT met'} (worst {worst:.2f}x)")
    if res.get("uniform"):
        print("uniform tilings, default style, the motif on one face kind (or all), alternating frame by frame with {7,3}:")
        print(f"{'tiling':>10} {'kind':>10} {'faces':>6} {'drawn':>6} {'fps':>8} {'{7,3} fps':>10} {'ratio':>6}")
        for u in res["uniform"]:
            print(f"{u['tiling']:>10} {u['kind']:>10} {u['faces']:>6} {u['drawn']:>6} {u['fps']:>8.1f} {u['base_fps']:>10.1f} {u['ratio']:>5.2f}x")
        worst = min(u["ratio"] for u in res["uniform"])
        print(f"target: >= 0.6x the {{7,3}} fps: {'met' if worst >= 0.6 else 'NOT met'} (worst {worst:.2f}x)")
    t = res["targets"]
    rows = res["rows"]
    ok = lambda cond: "met" if cond else "NOT met"  # noqa: E731
    line = (f"targets: outlines >= {t['outlines_fps']} fps: {ok(all(r['outlines_fps'] >= t['outlines_fps'] for r in rows))}; "
            f"default >= {t['default_fps']} fps: {ok(all(r['default_fps'] >= t['default_fps'] for r in rows))}")
    if base:
        line += (f"; >= {t['vs_geodesic']}x plot_geodesic: {ok(all(r['vs_geodesic'] >= t['vs_geodesic'] for r in base))}"
                 f"; faster than plot_tiling: {ok(all(r['vs_tiling'] > 1 for r in base))}")
    print(line)

"""``tiler bench tiles``: {p,q} tile generation against hypertiling, the same tile counts in the same run.

For {7,3}, {6,4}, {5,4} and {3,7}: hypertiling's fastest kernels, GRC and GR (numba, compiled
before timing), at the layer counts whose tile totals are nearest (in log) to 10^3, 10^4, 10^5
and 10^6, against ``tiler.tiles(p, q, max_tiles=N)`` for the same N (GR/GRC layers are
reflection layers; where N falls inside one of tiler's vertex rings, that ring is cut to its
tiles nearest the centre, sorting included).  Each time is the median of ``--repeat`` runs (3 at
10^6).  The ``tiler`` column is a warm call: the ring program (integers per tile, independent
of the view) is cached per {p,q}, as hypertiling's compiled kernels are; ``cold`` is the first
call in a fresh Python process (timed after the imports; median over a few processes), so it
pays for the generators, the ring program and numpy's own first-use costs; ``+colors`` is then the
first access to the colours (computed on demand: they need the colouring quotient, which
hypertiling does not compute); ``new {p,q}`` is the first call for the {p,q} in a process that
has already made another tiling (tiler's caches emptied: everything about this {p,q} is built).  hypertiling's GR/GRC keep one of the p
sectors and derive the rest on demand; ``tiler.tiles`` returns every tile's matrix, centre, ring
and colour (``MB``: their size).  A last row per tiling asks for exactly 10^5 tiles.
Targets: faster than hypertiling at every size, 10^5 tiles in under 100 ms.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import statistics
import subprocess
import sys

from tiler.bench.timing import printed, time_calls

TILINGS = ((7, 3), (6, 4), (5, 4), (3, 7))
SIZES = (10**3, 10**4, 10**5, 10**6)
HT_KERNELS = ("GRC", "GR")


def _median_time(fn, repeat: int) -> tuple[float, object]:
    timing = time_calls(fn, repeat)
    return timing.median, timing.result


#: run in a fresh interpreter: the first tiles() call of the process and its first colours; then,
#: with tiler's caches emptied and another tiling made, the first call for this {p,q} again (numpy
#: and the interpreter warm, everything about this {p,q} to build)
_COLD_SCRIPT = """
import json, sys, time
from tiler.group import coloring
from tiler.group import rings
from tiler.group.tiles import tiles
p, q, n = map(int, sys.argv[1:4])
start = time.perf_counter()
t = tiles(p, q, max_tiles=n)
first = time.perf_counter() - start
start = time.perf_counter()
t.colors
colors = time.perf_counter() - start
rings._GEN_CACHE.clear()
rings._PROGRAMS.clear()
coloring.quotient.cache_clear()
tiles(4, 5, max_tiles=n).colors
start = time.perf_counter()
tiles(p, q, max_tiles=n)
print(json.dumps([first, colors, time.perf_counter() - start]))
"""


def _cold(p: int, q: int, n: int, repeat: int) -> tuple[float, float, float]:
    """Medians over ``repeat`` fresh processes of the first ``tiles(p, q, max_tiles=n)``, its colours,
    and the first call for {p,q} once the process has made another tiling."""
    runs = []
    for _ in range(repeat):
        proc = subprocess.run([sys.executable, "-c", _COLD_SCRIPT, str(p), str(q), str(n)], capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise RuntimeError(f"cold-start run failed: {proc.stderr.strip().splitlines()[-1:]}")
        runs.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    first, colors, new_pq = (statistics.median(col) for col in zip(*runs))
    return first, colors, new_pq


def _ring_totals(p: int, q: int) -> list[int]:
    import numpy as np

    from tiler.group.tiles import tiles

    t = tiles(p, q, max_tiles=3 * 10**6)
    return np.cumsum(np.bincount(t.depth)).tolist()


def _hypertiling():
    try:
        from hypertiling import HyperbolicTiling
    except ImportError:
        return None
    return HyperbolicTiling


def _ht_count(HT, p: int, q: int, n: int) -> int:
    with contextlib.redirect_stdout(io.StringIO()):
        return len(HT(p, q, n, kernel="GRC"))


def _sizes(HT, p: int, q: int, sizes=SIZES) -> list[tuple[int | None, int]]:
    """(hypertiling layers, tile count) nearest in log to each of SIZES."""
    if HT is None:
        totals = _ring_totals(p, q)
        return [(None, min(totals, key=lambda n: abs(math.log(n / size)))) for size in sizes]
    counts = {}
    n = 2
    while True:
        counts[n] = _ht_count(HT, p, q, n)
        if counts[n] > 3 * sizes[-1]:
            break
        n += 1
    return [min(counts.items(), key=lambda kv: abs(math.log(kv[1] / size))) for size in sizes]


def measure(repeat: int = 7, tilings=TILINGS, sizes=SIZES, tiling=None) -> dict:
    if tiling:  # uniform tilings by name: tiler.bench.wythoff
        from tiler.bench import wythoff

        return wythoff.measure(tuple(tiling), repeat=repeat)
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat}")
    from tiler.group.tiles import tiles

    HT = _hypertiling()
    rows = []
    note = None
    if HT is None:
        note = "hypertiling is not installed (pip install 'hyperblend-tiler[bench]'); only tiler's own times are shown"
    for p, q in tilings:
        if HT is not None:
            for k in HT_KERNELS:  # compile the numba kernels before timing
                with contextlib.redirect_stdout(io.StringIO()):
                    HT(p, q, 3, kernel=k)
        for size, (layers, n) in zip(sizes, _sizes(HT, p, q, sizes)):
            reps = max(1, min(repeat, 3)) if n > 3 * 10**5 else repeat
            t_first, t_colors, t_new_pq = _cold(p, q, n, max(1, min(repeat, 3)))
            res = tiles(p, q, max_tiles=n)
            nbytes = sum(getattr(res, f).nbytes for f in ("a", "b", "centers", "depth", "reflected", "colors", "copy", "tile"))
            del res
            t_ours, _ = _median_time(lambda: tiles(p, q, max_tiles=n), reps)
            row = {"p": p, "q": q, "size": size, "layers": layers, "tiles": n, "ours_s": t_ours,
                   "ours_first_s": t_first, "ours_first_colors_s": t_colors, "ours_new_pq_s": t_new_pq, "ours_tiles_per_s": n / t_ours, "ours_MB": nbytes / 2**20}
            if HT is not None:
                best = None
                for k in HT_KERNELS:
                    with contextlib.redirect_stdout(io.StringIO()):
                        t_ht, tl = _median_time(lambda: HT(p, q, layers, kernel=k), reps)
                        count = len(tl)
                    del tl
                    if count != n:
                        row.setdefault("count_mismatch", {})[k] = count
                        continue
                    if best is None or t_ht < best[1]:
                        best = (k, t_ht)
                if best is not None:
                    row.update(ht_kernel=best[0], ht_s=best[1], ht_tiles_per_s=n / best[1], speedup=best[1] / t_ours,
                               cold_speedup=best[1] / t_first)
            rows.append(row)
        t_exact, _ = _median_time(lambda: tiles(p, q, max_tiles=10**5), repeat)
        rows.append({"p": p, "q": q, "size": 10**5, "layers": None, "tiles": 10**5, "ours_s": t_exact, "ours_tiles_per_s": 10**5 / t_exact, "exact": True})
    return {"rows": rows, "repeat": repeat, "note": note, "targets": {"faster_than_hypertiling": True, "1e5_tiles_s": 0.1}}


def _fmt_s(t: float) -> str:
    return f"{t * 1e3:9.2f} ms"


def report(res: dict) -> str:
    """The table of a :func:`measure` result, as text."""
    if "baseline" in res:
        from tiler.bench import wythoff

        return wythoff.report(res)
    return printed(_print_table, res)


def _print_table(res: dict) -> None:
    print("tile generation: tiler.tiles(p, q, max_tiles=N) vs hypertiling GRC/GR at the same N (medians; numba compile and")
    print("tiler's ring program excluded from the main columns; 'cold' = first call in a fresh process, building the ring")
    print("program; '+colors' = then the first access to its colours; 'new {p,q}' = first call for the {p,q} in a process")
    print("that has already made another tiling)")
    if res["note"]:
        print("note:", res["note"])
    print(f"{'{p,q}':>6} {'layers':>6} {'tiles':>9} {'tiler':>12} {'tiles/s':>10} {'cold':>12} {'+colors':>12} {'new {p,q}':>12} {'MB':>6} {'hypertiling':>12} {'kernel':>6} {'tiles/s':>10} {'speedup':>8}")
    worst = cold_worst = math.inf
    for r in res["rows"]:
        pq = f"{{{r['p']},{r['q']}}}"
        lay = "exact" if r.get("exact") else str(r["layers"] or "")
        cold = _fmt_s(r["ours_first_s"]) if "ours_first_s" in r else ""
        colors = _fmt_s(r["ours_first_colors_s"]) if "ours_first_colors_s" in r else ""
        new_pq = _fmt_s(r["ours_new_pq_s"]) if "ours_new_pq_s" in r else ""
        mb = f"{r['ours_MB']:.1f}" if "ours_MB" in r else ""
        line = f"{pq:>6} {lay:>6} {r['tiles']:>9} {_fmt_s(r['ours_s']):>12} {r['ours_tiles_per_s']:>10.3g} {cold:>12} {colors:>12} {new_pq:>12} {mb:>6}"
        if "ht_s" in r:
            line += f" {_fmt_s(r['ht_s']):>12} {r['ht_kernel']:>6} {r['ht_tiles_per_s']:>10.3g} {r['speedup']:>7.2f}x"
            worst = min(worst, r["speedup"])
            cold_worst = min(cold_worst, r["cold_speedup"])
        elif "count_mismatch" in r:
            line += f"  hypertiling counts differ: {r['count_mismatch']}"
        print(line)
    hundred_k = [r for r in res["rows"] if r.get("exact")]
    print(f"targets: 10^5 tiles under 100 ms: {'met' if all(r['ours_s'] < 0.1 for r in hundred_k) else 'NOT met'} "
          f"(slowest {max(r['ours_s'] for r in hundred_k) * 1e3:.1f} ms)", end="")
    if math.isfinite(worst):
        print(f"; faster than hypertiling at every size: {'met' if worst > 1 else 'NOT met'} (smallest speedup {worst:.2f}x;"
              f" cold {'also' if cold_worst > 1 else 'NOT'} faster, smallest {cold_worst:.2f}x)")
    else:
        print()

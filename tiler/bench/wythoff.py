"""``tiler bench tiles --tiling NAME``: faces of uniform tilings (Wythoff's construction) per second.

For each tiling, ``tiler.tiling(name, max_tiles=N)`` with N chosen so that about 10^5 faces come
out, against ``tiler.tiles(7, 3, max_tiles=10**5)`` (the regular {7,3}'s 10^5 tiles) in the same
run; each time is the median of ``--repeat`` warm calls (the form's prototypes, solved once per
form, are built before timing).  Target: 10^5 faces of t{7,3} and rr{7,3} in at most 10 ms.
"""

from __future__ import annotations

import math

from tiler.bench.timing import time_calls

TILINGS = ("t{7,3}", "rr{7,3}")
FACES = 10**5


def measure(tilings=TILINGS, repeat: int = 7, faces: int = FACES) -> dict:
    """Median seconds for about ``faces`` faces of each tiling, and the {7,3} baseline."""
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat}")
    from tiler.group.tiles import tiles
    from tiler.group.wythoff import tiling

    rows = []
    base = time_calls(lambda: tiles(7, 3, max_tiles=faces), repeat, warmup=1)
    for name in tilings:
        per = len(tiling(name, max_tiles=2000)) / len(tiles(*_pq(name), max_tiles=2000))  # faces per {p,q} tile
        n = max(1, math.ceil(faces / per))
        timing = time_calls(lambda name=name, n=n: tiling(name, max_tiles=n), repeat, warmup=1)
        t = timing.result
        rows.append({"tiling": t.name, "faces": len(t), "kinds": {k.name: int((t.kind == i).sum()) for i, k in enumerate(t.kinds)},
                     "s": timing.median, "faces_per_s": len(t) / timing.median,
                     "s_per_1e5": timing.median * 1e5 / len(t)})
    return {"rows": rows, "baseline": {"tiling": "{7,3} tiles()", "faces": faces, "s": base.median},
            "repeat": repeat, "targets": {"1e5_faces_s": 0.01}}


def _pq(name: str) -> tuple[int, int]:
    from tiler.group.wythoff import parse_tiling

    _, p, q, _ = parse_tiling(name)
    return p, q


def report(res: dict) -> str:
    """The table of a :func:`measure` result, as text."""
    lines = ["uniform tiling faces: tiler.tiling(name, max_tiles=N), N for ~10^5 faces (medians, warm)",
             f"{'tiling':>14} {'faces':>8} {'time':>12} {'per 10^5':>12} {'faces/s':>10}  kinds"]
    b = res["baseline"]
    lines.append(f"{b['tiling']:>14} {b['faces']:>8} {b['s'] * 1e3:>9.2f} ms {b['s'] * 1e3:>9.2f} ms {b['faces'] / b['s']:>10.3g}")
    for r in res["rows"]:
        kinds = ", ".join(f"{v} {k}" for k, v in r["kinds"].items())
        lines.append(f"{r['tiling']:>14} {r['faces']:>8} {r['s'] * 1e3:>9.2f} ms {r['s_per_1e5'] * 1e3:>9.2f} ms {r['faces_per_s']:>10.3g}  {kinds}")
    worst = max(r["s_per_1e5"] for r in res["rows"])
    lines.append(f"target: 10^5 faces in at most 10 ms: {'met' if worst <= 0.01 else 'NOT met'} (slowest {worst * 1e3:.2f} ms per 10^5)")
    return "\n".join(lines) + "\n"

"""``tiler bench core``: the closing solver's speed and convergence (issue 2).

Median time of one cold ``core.blend`` (validation, invariants, solve, rebuild) at n = 353,
529, 2000 and 10,000 for both methods on core's benchmark pairs (core.examples: a smooth
ellipse → blob and a sharp star → heart), SLSQP in the same run at n = 101 (and 353 with
``--full``) with the speed ratio, and the share of t = 0, 0.05, …, 1 at which each method
converged, cold and in a Blender sweep, and whether the slowest row meets the targets of
:data:`TARGETS_MS` (1 ms at n = 529, 20 ms at n = 10,000). JIT compilation is excluded by a
warm-up call. SLSQP runs once per pair and method; where it does not converge (iteration limit)
it says so, and its time is then a lower bound.
"""

from __future__ import annotations

import time

from core.validate import METHODS
from tiler.bench.timing import printed, time_calls

SIZES = (353, 529, 2000, 10000)
REFERENCE_SIZES = (101,)
FULL_REFERENCE_SIZES = (101, 353)
TIMED_T = (0.25, 0.5, 0.75)

#: issue 10's targets: the slowest row's median cold blend at each n, ms
TARGETS_MS = {529: 1.0, 10000: 20.0}


def _median_time(fn, repeat: int) -> float:
    return time_calls(fn, repeat).median


def measure(*, repeat: int = 7, full: bool = False) -> dict:
    """Time cold blends, SLSQP (n = 101, and 353 with ``full``) and convergence; see the module docstring."""
    import numpy as np

    import core
    from core import examples

    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat}")
    ts = [round(0.05 * i, 2) for i in range(21)]
    z0, z1 = examples.pair("star-heart", 64)
    for m in METHODS:  # warm-up: JIT compile (cached on disk after the first run)
        core.blend(z0, z1, 0.5, method=m)
        core.Blender(z0, z1, method=m).at(0.5)

    timing = []
    for n in SIZES:
        for name in examples.PAIRS:
            z0, z1 = examples.pair(name, n)
            for m in METHODS:
                per_t = [_median_time(lambda: core.blend(z0, z1, t, method=m), repeat) for t in TIMED_T]
                its = [core.blend(z0, z1, t, method=m).iterations for t in TIMED_T]
                timing.append({"n": n, "pair": name, "method": m, "median_ms": 1e3 * float(np.median(per_t)),
                               "max_ms": 1e3 * max(per_t), "iterations": its})

    convergence = []
    for n in SIZES:
        for name in examples.PAIRS:
            z0, z1 = examples.pair(name, n)
            for m in METHODS:
                cold_ok = 0
                cold = {}
                for t in ts:
                    try:
                        cold[t] = core.blend(z0, z1, t, method=m)
                        cold_ok += 1
                    except core.BlendError:
                        pass
                blender = core.Blender(z0, z1, method=m)
                sweep_ok = 0
                dev = 0.0
                t0 = time.perf_counter()
                for t in ts:
                    try:
                        b = blender.at(t)
                        sweep_ok += 1
                        if t in cold:
                            dev = max(dev, float(np.max(np.abs(b.vertices - cold[t].vertices))))
                    except core.BlendError:
                        pass
                sweep_ms = 1e3 * (time.perf_counter() - t0) / len(ts)
                convergence.append({"n": n, "pair": name, "method": m, "cold": cold_ok / len(ts),
                                    "sweep": sweep_ok / len(ts), "sweep_ms_per_frame": sweep_ms,
                                    "max_sweep_vs_cold": dev})

    reference = []
    for n in FULL_REFERENCE_SIZES if full else REFERENCE_SIZES:
        for name in examples.PAIRS:
            z0, z1 = examples.pair(name, n)
            for m in METHODS:
                t0 = time.perf_counter()
                try:
                    ref = core.blend(z0, z1, 0.5, method=m, solver="slsqp")
                except core.BlendError:
                    ref = None
                slow = time.perf_counter() - t0
                fast = _median_time(lambda: core.blend(z0, z1, 0.5, method=m), max(repeat, 21))
                mine = core.blend(z0, z1, 0.5, method=m)
                reference.append({
                    "n": n, "pair": name, "method": m, "t": 0.5, "slsqp_s": slow,
                    "slsqp_converged": ref is not None,
                    "slsqp_iterations": ref.iterations if ref is not None else None,
                    "sqp_ms": 1e3 * fast, "ratio": slow / fast,
                    "objective_rel_diff": abs(mine.objective / ref.objective - 1) if ref is not None else None,
                })

    return {"timing": timing, "reference": reference, "convergence": convergence, "targets": targets(timing)}


def targets(timing: list[dict]) -> list[dict]:
    """Each :data:`TARGETS_MS` size that was timed: the limit, the slowest row's median and whether it is met."""
    out = []
    for n, limit in TARGETS_MS.items():
        rows = [r["median_ms"] for r in timing if r["n"] == n]
        if rows:
            out.append({"n": n, "limit_ms": limit, "slowest_ms": max(rows), "rows": len(rows),
                        "rows_met": sum(v <= limit for v in rows), "met": max(rows) <= limit})
    return out


def report(result: dict) -> str:
    """The tables of a :func:`measure` result, as text."""
    return printed(_print_tables, result)


def _print_tables(result: dict) -> None:
    timing, reference, convergence = result["timing"], result["reference"], result["convergence"]
    print("cold blend (validate + invariants + solve + rebuild), median over t = 0.25, 0.5, 0.75")
    print(f"{'n':>6} {'pair':<13} {'method':<10} {'median ms':>10} {'max ms':>8}  iterations")
    for r in timing:
        print(f"{r['n']:>6} {r['pair']:<13} {r['method']:<10} {r['median_ms']:>10.3f} {r['max_ms']:>8.3f}  {r['iterations']}")
    for g in result.get("targets", []):
        print(f"target: cold blend <= {g['limit_ms']:g} ms at n = {g['n']}: {'met' if g['met'] else 'NOT met'} "
              f"({g['rows_met']} of {g['rows']} rows; slowest {g['slowest_ms']:.3f} ms)")
    print("\nSLSQP reference (scipy, finite-difference constraint Jacobian), same run, t = 0.5")
    print(f"{'n':>6} {'pair':<13} {'method':<10} {'SLSQP s':>8} {'its':>5} {'closed':>6} {'sqp ms':>7} {'ratio':>9}  objective rel. diff")
    for r in reference:
        its = "-" if r["slsqp_iterations"] is None else str(r["slsqp_iterations"])
        diff = "-" if r["objective_rel_diff"] is None else f"{r['objective_rel_diff']:.1e}"
        print(f"{r['n']:>6} {r['pair']:<13} {r['method']:<10} {r['slsqp_s']:>8.2f} {its:>5} "
              f"{'yes' if r['slsqp_converged'] else 'no':>6} {r['sqp_ms']:>7.3f} {r['ratio']:>8,.0f}x  {diff}")
    print("\nconvergence at t = 0, 0.05, ..., 1 (share of 21)")
    print(f"{'n':>6} {'pair':<13} {'method':<10} {'cold':>6} {'sweep':>6} {'sweep ms/frame':>15} {'max |sweep-cold|':>17}")
    for r in convergence:
        print(f"{r['n']:>6} {r['pair']:<13} {r['method']:<10} {100 * r['cold']:>5.0f}% {100 * r['sweep']:>5.0f}% "
              f"{r['sweep_ms_per_frame']:>15.3f} {r['max_sweep_vs_cold']:>17.1e}")

"""``tiler bench core`` end to end, shrunk to small sizes (the real run is the benchmark)."""

from __future__ import annotations

import json

from tiler import cli
from tiler.bench import core as bench_core


def test_bench_core_json_reports_times_ratio_and_full_convergence(monkeypatch, capsys):
    monkeypatch.setattr(bench_core, "SIZES", (48,))
    monkeypatch.setattr(bench_core, "REFERENCE_SIZES", (24,))
    assert cli.main(["bench", "core", "--json", "--repeat", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {(r["pair"], r["method"]) for r in out["timing"]} == {
        (p, m) for p in ("ellipse-blob", "star-heart") for m in ("angle", "curvature")
    }
    assert all(r["median_ms"] > 0 for r in out["timing"])
    assert len(out["reference"]) == 4
    for ref in out["reference"]:
        assert ref["n"] == 24 and ref["ratio"] > 1
        assert ref["slsqp_converged"] and ref["objective_rel_diff"] < 1e-8
    assert all(r["cold"] == 1.0 and r["sweep"] == 1.0 and r["max_sweep_vs_cold"] < 1e-9 for r in out["convergence"])


def test_bench_core_table(monkeypatch, capsys):
    monkeypatch.setattr(bench_core, "SIZES", (32,))
    monkeypatch.setattr(bench_core, "REFERENCE_SIZES", (16,))
    assert cli.main(["bench", "core", "--repeat", "1"]) == 0
    text = capsys.readouterr().out
    assert "median ms" in text and "SLSQP" in text and "ratio" in text and "100%" in text


def test_bench_core_robust_is_wired_to_the_robustness_benchmark(monkeypatch, capsys):
    # the CLI passes its options through and prints the robustness benchmark's own table
    from tiler.bench import robust

    seen = {}

    def fake_measure(**kwargs):
        seen.update(kwargs)
        return {"marker": 1}

    monkeypatch.setattr(robust, "measure", fake_measure)
    monkeypatch.setattr(robust, "report", lambda result: f"table of {sorted(result)}\n")
    assert cli.main(["bench", "core", "--robust", "--quick", "--pairs", "3", "--seed", "5"]) == 0
    assert seen == {"pairs": 3, "seed": 5, "quick": True, "large": False}
    assert capsys.readouterr().out == "table of ['marker']\n"
    assert cli.main(["bench", "core", "--robust", "--json", "--pairs", "2"]) == 0
    assert json.loads(capsys.readouterr().out) == {"marker": 1}


def test_bench_core_says_whether_each_target_is_met(monkeypatch, capsys):
    """The target lines compare the slowest row's median with the limit: a limit no blend can
    meet reads NOT met, a generous one met."""
    monkeypatch.setattr(bench_core, "SIZES", (24,))
    monkeypatch.setattr(bench_core, "REFERENCE_SIZES", (12,))
    monkeypatch.setattr(bench_core, "TARGETS_MS", {24: 1e9, 529: 1.0})
    assert cli.main(["bench", "core", "--json", "--repeat", "1"]) == 0
    (met,) = json.loads(capsys.readouterr().out)["targets"]
    assert met["n"] == 24 and met["met"] and met["rows_met"] == met["rows"] == 4
    monkeypatch.setattr(bench_core, "TARGETS_MS", {24: 0.0})
    assert cli.main(["bench", "core", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert "target: cold blend <= 0 ms at n = 24: NOT met (0 of 4 rows; slowest" in out

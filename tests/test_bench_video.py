"""``tiler bench video`` end to end at a small size (the real run is the benchmark)."""

from __future__ import annotations

import json

from tiler import cli
from tiler.bench import video as bench_video


def test_bench_video_times_the_sequence_against_the_default_render(monkeypatch, capsys):
    """The sequence row is a render of its own, timed in alternation with ``tiler render``; its
    verdict compares the ratio of their medians with the limit (a limit of 0 no render meets)."""
    args = ["bench", "video", "--repeat", "1", "--formats", "mp4", "--no-window", "--size", "128x72"]
    assert cli.main(args + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    rows = {r["name"]: r for r in out["rows"]}
    assert {"tiler render", "render sequence", "render mp4 pipe"} <= set(rows)
    assert out["sequence"] == ["bat", "butterfly", "fish"]
    assert out["sequence_seconds"] == rows["render sequence"]["seconds"] > 0
    assert out["sequence_over_render"] == rows["render sequence"]["seconds"] / rows["tiler render"]["seconds"]
    assert out["meets_sequence_target"] == (out["sequence_over_render"] <= bench_video.SEQUENCE_RATIO)
    monkeypatch.setattr(bench_video, "SEQUENCE_RATIO", 0.0)
    assert cli.main(args) == 0
    text = capsys.readouterr().out
    assert "sequence bat -> butterfly -> fish / tiler render:" in text and "(target <= 0: MISSES)" in text

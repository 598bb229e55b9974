"""What every benchmark shares: repeated wall-clock timing (medians, not single runs: the machine is
noisy) and turning a table printer into text."""

from __future__ import annotations

import contextlib
import io
import statistics
import time
from dataclasses import dataclass
from typing import Any, Callable


@dataclass(frozen=True)
class Timing:
    """Seconds of each timed call, and what the last call returned."""

    seconds: list[float]
    result: Any

    @property
    def median(self) -> float:
        return statistics.median(self.seconds)

    @property
    def best(self) -> float:
        return min(self.seconds)


def time_calls(fn: Callable[[], Any], repeat: int, *, warmup: int = 0) -> Timing:
    """Call ``fn`` ``warmup`` times untimed, then ``repeat`` times timed with ``time.perf_counter``."""
    if repeat < 1:
        raise ValueError(f"repeat must be at least 1, got {repeat}")
    for _ in range(warmup):
        fn()
    seconds = []
    result = None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        seconds.append(time.perf_counter() - start)
    return Timing(seconds, result)


def printed(print_table: Callable[[Any], None], result: Any) -> str:
    """What ``print_table(result)`` prints, as text (the benchmarks' ``report`` functions)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        print_table(result)
    return out.getvalue()

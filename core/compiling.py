"""One-line notices on stderr for work that would otherwise look like a hang.

The numba kernels (the closing solver's in :mod:`core.closure`, the fill triangulation's in the
renderer) are compiled on their first call in a fresh install and cached on disk afterwards. A
compile takes seconds to tens of seconds, which without a word looks like a hang; each group of
kernels has one :class:`Notice` that says so once per process, and only when the cache is empty.

A blend of curves of large hyperbolic size can take up to a minute (the solver's last resorts,
docs/solver.md §4); :class:`SlowNotice` says so once per process when one blend has run for
:attr:`SlowNotice.after` seconds.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from contextlib import contextmanager
from typing import Any, Callable, Iterator

__all__ = ["Notice", "SlowNotice", "cache_is_empty"]


def cache_is_empty(kernel: Any) -> bool:
    """Whether numba has no on-disk cache of ``kernel`` (an ``@njit(cache=True)`` function);
    ``False`` where that cannot be told (numba's internals moved: stay quiet rather than fail)."""
    try:
        return not os.path.exists(kernel._cache._cache_file._index_path)
    except Exception:
        return False


class Notice:
    """The once-only compile notice of one group of kernels.

    Parameters
    ----------
    what : str
        What is being compiled, as the line says it ("the closing solver").
    usual : str
        How long it usually takes ("15-40 s").
    kernel : callable
        Returns the group's main kernel, whose cache stands for the group's (a callable, so that
        the kernel's module is imported only when the notice is due).
    """

    def __init__(self, what: str, usual: str, kernel: Callable[[], Any]) -> None:
        self.what = what
        self.usual = usual
        self.kernel = kernel
        self.announced = False
        #: whether the line was printed (the cache was empty when first asked)
        self.printed = False

    def cache_is_empty(self) -> bool:
        """Whether the group's main kernel has no on-disk cache (:func:`cache_is_empty`)."""
        return cache_is_empty(self.kernel())

    @property
    def line(self) -> str:
        return f"hyperblend: compiling {self.what} (first run only, usually {self.usual}; cached afterwards)"

    def __call__(self) -> None:
        """Print :attr:`line` on stderr if the cache is empty; at most once per process."""
        if self.announced:
            return
        self.announced = True
        if self.cache_is_empty():
            self.printed = True
            print(self.line, file=sys.stderr, flush=True)


class SlowNotice:
    """Says once per process, on stderr, that one piece of work has run for :attr:`after` seconds.

    Parameters
    ----------
    what : str
        The rest of the line after "hyperblend: ", with ``{t}`` and ``{after}`` filled in.
    after : float
        Seconds before the line is printed; work that ends sooner says nothing.
    unless : callable
        Returns True while the line would mislead (e.g. the work is slow because numba is
        compiling, which its own :class:`Notice` says): that piece of work is not watched.
    """

    def __init__(self, what: str, after: float, unless: Callable[[], bool] = lambda: False) -> None:
        self.what = what
        self.after = after
        self.unless = unless
        self.announced = False
        #: whether a watched body has ended in this process
        self.finished = False
        self._job: tuple[float, float] | None = None
        self._busy = threading.Event()
        self._thread: threading.Thread | None = None

    def line(self, t: float) -> str:
        return "hyperblend: " + self.what.format(t=f"{t:g}", after=f"{self.after:g}")

    def _run(self) -> None:
        # one sleeping thread per process, not a timer per piece of work: starting a thread costs
        # tens of microseconds, a tenth of a blend, and the slow parts are deep in core.closure
        while True:
            self._busy.wait()
            job = self._job
            if job is None:
                self._busy.clear()
                if self._job is None:  # not one set between the read and the clear
                    continue
                self._busy.set()
                continue
            wait = job[0] + self.after - time.monotonic()
            if wait > 0:
                time.sleep(wait)  # then look again: this work may have ended, another begun
                continue
            if self._job is job:
                self.announced = True
                print(self.line(job[1]), file=sys.stderr, flush=True)
                return

    @contextmanager
    def watch(self, t: float) -> Iterator[None]:
        """Print :meth:`line` if the body is still running after :attr:`after` seconds (once per process)."""
        if self.announced or self.unless():
            try:
                yield
            finally:
                self.finished = True
            return
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name="hyperblend-slow-notice", daemon=True)
            self._thread.start()
        self._job = (time.monotonic(), t)
        if not self._busy.is_set():
            self._busy.set()
        try:
            yield
        finally:
            self._job = None
            self.finished = True

"""First-run notices: one line on stderr while numba compiles kernels whose on-disk cache is empty.

The numba kernels (the closing solver's in :mod:`core.closure`, the fill triangulation's in the
renderer) are compiled on their first call in a fresh install and cached on disk afterwards. A
compile takes seconds to tens of seconds, which without a word looks like a hang; each group of
kernels has one :class:`Notice` that says so once per process, and only when the cache is empty.
"""

from __future__ import annotations

import os
import sys
from typing import Any, Callable

__all__ = ["Notice", "cache_is_empty"]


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
            print(self.line, file=sys.stderr, flush=True)

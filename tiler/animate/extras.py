"""Optional features and the extras that install them: one line naming the extra when missing.

The base install draws stills and videos offscreen (``tiler demo``); the window, the diagnostic
plots and the notebook widget need packages not every user wants, installed as extras:
``pip install 'hyperblend-tiler[window]'`` (glfw), ``[plot]`` (matplotlib), ``[notebook]``
(jupyter_rfb, ipywidgets).
"""

from __future__ import annotations

from importlib import import_module
from types import ModuleType

__all__ = ["MissingExtra", "require"]


class MissingExtra(ImportError, RuntimeError):
    """A feature's package is not installed; the message names the extra to install.

    An ImportError for Python callers, and a RuntimeError so that the command line reports it
    in one line like its other errors.
    """


def require(module: str, feature: str, extra: str) -> ModuleType:
    """Import ``module`` for ``feature``, or raise :class:`MissingExtra` naming ``[extra]``."""
    try:
        return import_module(module)
    except ImportError as exc:
        raise MissingExtra(
            f"{feature} needs the Python package {module.split('.')[0]}: pip install 'hyperblend-tiler[{extra}]' ({exc})",
            name=module,
        ) from None

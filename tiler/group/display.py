"""Rich display hooks for objects of the lower layers that only a higher layer can draw.

:class:`tiler.group.tiles.Tiles` has a ``_repr_png_`` for Jupyter, but the renderer lives two
layers up and this layer may not import it. So the drawing function is *provided*: the
``tiler`` facade (which runs before any ``tiler`` submodule and may reach every layer) names it
here as ``"module:function"``, and it is imported on the first display only.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module
from typing import Any

__all__ = ["png", "provide"]

_providers: dict[str, str] = {}


def provide(kind: str, target: str) -> None:
    """Name the function (``"package.module:function"``) that draws ``kind`` (e.g. ``"png"``)."""
    if ":" not in target:
        raise ValueError(f"a display provider is 'module:function', got {target!r}")
    _providers[kind] = target


def _resolve(kind: str) -> Callable[..., Any]:
    try:
        target = _providers[kind]
    except KeyError:
        raise RuntimeError(f"no {kind} display is provided (import tiler to register the renderer)") from None
    module, name = target.split(":", 1)
    return getattr(import_module(module), name)


def png(obj: Any, **options: Any) -> bytes:
    """PNG bytes of ``obj`` drawn by the provided ``png`` function."""
    return _resolve("png")(obj, **options)

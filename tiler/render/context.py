"""A standalone (windowless) moderngl context, chosen for the platform.

EGL on Linux (Mesa llvmpipe on a CPU-only machine, the vendor driver where a GPU is present),
the platform's own standalone context elsewhere (CGL on macOS, WGL on Windows). Nothing here
touches GL until :func:`create_context` is called.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["create_context", "INSTALL_HINT"]

#: What to install when no OpenGL driver answers; part of every "no context" error.
INSTALL_HINT = (
    "install an OpenGL 3.3 driver with EGL: on Debian/Ubuntu 'apt-get install libegl1 libgl1-mesa-dri' "
    "(Mesa, software llvmpipe works without a GPU); on Fedora 'dnf install mesa-libEGL mesa-dri-drivers'"
)


def _backend() -> str | None:
    """The standalone backend moderngl should use here (``None`` = the platform default)."""
    return "egl" if sys.platform.startswith("linux") else None


def create_context(require: int = 330) -> Any:
    """Create a standalone moderngl context of at least OpenGL ``require`` (e.g. 330 = 3.3).

    Returns
    -------
    moderngl.Context
        A context with no default window; render into framebuffers made from it.

    Raises
    ------
    RuntimeError
        If moderngl is missing or no driver can make such a context; the message says what
        to install.
    """
    try:
        import moderngl
    except ImportError as exc:  # pragma: no cover - moderngl is a hard dependency
        raise RuntimeError(f"the Python package moderngl is missing ('pip install moderngl'): {exc}") from exc
    backend = _backend()
    kwargs = {"standalone": True, "require": require}
    if backend is not None:
        kwargs["backend"] = backend
    try:
        return moderngl.create_context(**kwargs)
    except Exception as exc:
        where = f"{backend.upper()} " if backend else ""
        raise RuntimeError(
            f"could not create a standalone {where}OpenGL {require // 100}.{require % 100 // 10} context ({exc}); "
            f"{INSTALL_HINT}"
        ) from exc

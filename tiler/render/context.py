"""A standalone (windowless) moderngl context, chosen for the platform.

EGL on Linux (Mesa llvmpipe on a CPU-only machine, the vendor driver where a GPU is present),
the platform's own standalone context elsewhere (CGL on macOS, WGL on Windows). Nothing here
touches GL until :func:`create_context` is called.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import sys
from typing import Any, Callable

__all__ = ["create_context", "flush", "INSTALL_HINT"]

#: What to install when no OpenGL driver answers; part of every "no context" error.
INSTALL_HINT = (
    "install an OpenGL 3.3 driver with EGL: on Debian/Ubuntu 'apt-get install libegl1 libgl1-mesa-dri' "
    "(Mesa, software llvmpipe works without a GPU); on Fedora 'dnf install mesa-libEGL mesa-dri-drivers'"
)


#: Where ``glFlush`` is looked up: the library moderngl's backends load their GL entry points from.
_GL_LIBRARIES = {
    "linux": ("libGL.so.1", "libOpenGL.so.0"),
    "darwin": ("/System/Library/Frameworks/OpenGL.framework/OpenGL",),
    "win32": ("opengl32",),
}


@functools.lru_cache(maxsize=1)
def _gl_flush() -> Callable[[], Any] | None:
    """``glFlush`` of the platform's GL library, or ``None`` where none can be loaded."""
    platform = next((k for k in _GL_LIBRARIES if sys.platform.startswith(k)), None)
    names = list(_GL_LIBRARIES.get(platform, ()))
    found = ctypes.util.find_library("GL")
    if found:
        names.append(found)
    for name in names:
        try:
            function = getattr(ctypes.CDLL(name), "glFlush")
        except (OSError, AttributeError):
            continue
        function.restype = None
        function.argtypes = []
        return function
    return None


def flush() -> bool:
    """Hand the commands issued so far to the driver without waiting for them (``glFlush``).

    moderngl has no call for it. On Mesa's llvmpipe a frame's triangles are first binned on the
    calling thread and rasterized by the worker threads only when the frame is flushed (at the
    read-back at the latest), so the two do not overlap; a flush between a frame's layers lets
    the workers rasterize one layer while the next is binned. Elsewhere it is harmless. Affects
    the context current on this thread; returns ``False`` (and does nothing) where the GL
    library could not be loaded.
    """
    function = _gl_flush()
    if function is None:
        return False
    function()
    return True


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

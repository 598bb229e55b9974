"""Checks of output paths, made before any work: one place for every writer (stills, videos, blends).

Each check raises an ``OSError`` or ``ValueError`` whose message names the user's path, so the
command line can print it as one line, and nothing has been rendered or written when it fails.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

__all__ = ["check_folder", "check_output_file"]


def check_folder(path: str | os.PathLike, folder: Path) -> None:
    """Check that ``folder`` (where ``path`` will be written) exists, is a folder and can be written.

    Creating a temporary file is the only writability test that holds for every file system and
    user (``os.access`` is wrong for root and on some network mounts).
    """
    shown = os.fspath(path)
    if not folder.exists():
        raise FileNotFoundError(f"cannot write {shown!r}: folder {str(folder)!r} does not exist")
    if not folder.is_dir():
        raise NotADirectoryError(f"cannot write {shown!r}: {str(folder)!r} is not a folder")
    name = Path(shown.rstrip("/" + os.sep) or ".").name or "out"
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{name[:64]}.", suffix=".probe", dir=folder)
    except OSError as exc:
        raise PermissionError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    try:
        os.close(fd)
    finally:
        os.unlink(probe)


def check_output_file(path: str | os.PathLike, suffixes: Sequence[str], *, what: str = "output") -> Path:
    """Check that the file ``path`` can be written and has one of ``suffixes`` (e.g. ``(".png", ".svg")``).

    Returns the path. Raises ValueError for another suffix, IsADirectoryError for a folder, and the
    errors of :func:`check_folder`.
    """
    target = Path(path)
    if target.suffix.lower() not in tuple(s.lower() for s in suffixes):
        choices = " or ".join(suffixes)
        raise ValueError(f"{what} must end in {choices}, got {os.fspath(path)!r}")
    if target.is_dir():
        raise IsADirectoryError(f"cannot write {os.fspath(path)!r}: it is a folder")
    check_folder(path, target.parent if str(target.parent) else Path("."))
    return target

"""Outputs that would destroy inputs or each other, found before any work.

``tiler blend --source my.svg --out my.svg`` must not replace the drawing it reads, and
``--out same.png --plot same.png`` must not keep one of two files while reporting both. Paths are
compared as the files they name: through symbolic links (:func:`os.path.realpath`) and, where both
exist, by device and inode (hard links, case-insensitive file systems). An output folder (frames
``DIR/``) collides with every input inside it, since the whole folder is replaced.

:func:`check_replaceable` finds the targets that a rename cannot replace (an immutable or
append-only file, ``chattr +i`` / ``+a``), so that no command writes one output and then fails on
the next.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

__all__ = ["same_file", "inside", "check_distinct", "check_replaceable"]

#: ``FS_IOC_GETFLAGS`` and the inode flags that make a file impossible to replace by a rename.
_FS_IOC_GETFLAGS = 0x80086601
_FS_IMMUTABLE_FL = 0x00000010
_FS_APPEND_FL = 0x00000020


def _real(path: str | os.PathLike) -> str:
    return os.path.normcase(os.path.realpath(os.fspath(path)))


def same_file(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """Whether the paths ``a`` and ``b`` name the same file (links followed; need not exist)."""
    if _real(a) == _real(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return False


def inside(path: str | os.PathLike, folder: str | os.PathLike) -> bool:
    """Whether ``path`` lies in ``folder`` or below it (links followed)."""
    p, f = _real(path), _real(folder)
    return p != f and os.path.commonpath([p, f]) == f


def check_distinct(
    outputs: Iterable[tuple[str, str | os.PathLike | None]],
    inputs: Iterable[tuple[str, str | os.PathLike | None]] = (),
) -> None:
    """Refuse outputs that are an input, or the same file as another output.

    Parameters
    ----------
    outputs : iterable of (what, path)
        The files (or frame folders, written ``DIR/``) a command will write, with the option that
        named them (``"--out"``); ``None`` paths are skipped.
    inputs : iterable of (what, path)
        The files it reads (``"--source"``, ``"--scene"``); names that are not files (built-in
        shapes) and ``None`` are skipped.

    Raises
    ------
    ValueError
        One line naming both options and the user's paths.
    """
    outs = [(what, os.fspath(p)) for what, p in outputs if p is not None and os.fspath(p) != ""]
    ins = [(what, os.fspath(p)) for what, p in inputs if p is not None and os.path.isfile(os.fspath(p))]
    for i, (what, out) in enumerate(outs):
        folder = out.endswith(("/", os.sep)) or os.path.isdir(out)
        for other, inp in ins:
            if same_file(out, inp) or (folder and inside(inp, out)):
                how = "is" if same_file(out, inp) else "contains"
                raise ValueError(
                    f"{what} {out!r} {how} the input {other} {inp!r}; writing it would destroy the input: "
                    "choose another output name"
                )
        for other, out2 in outs[i + 1:]:
            if same_file(out, out2):
                raise ValueError(f"{what} {out!r} and {other} {out2!r} are the same file; give them different names")


def check_replaceable(path: str | os.PathLike, *, what: str = "output") -> None:
    """Refuse an existing ``path`` that a rename onto it cannot replace (immutable or append-only).

    Linux only (elsewhere, and on file systems without inode flags, nothing is refused); the
    folder's writability is :func:`tiler.paths.check_folder`'s.
    """
    name = os.fspath(path)
    if not os.path.lexists(name) or os.path.isdir(name):
        return
    try:
        import array
        import fcntl

        fd = os.open(name, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except (ImportError, OSError):
        return
    try:
        buf = array.array("i", [0])
        fcntl.ioctl(fd, _FS_IOC_GETFLAGS, buf, True)
        flags = buf[0]
    except OSError:
        return
    finally:
        os.close(fd)
    if flags & (_FS_IMMUTABLE_FL | _FS_APPEND_FL):
        kind = "immutable" if flags & _FS_IMMUTABLE_FL else "append-only"
        raise PermissionError(f"cannot replace {what} {name!r}: the existing file is {kind} (see chattr)")

"""Writing outputs atomically: a temporary file beside the target, renamed onto it only on success.

A crash, an error or Ctrl-C while writing never leaves a half-written file under the user's name.
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

__all__ = ["atomic_path", "write_text", "usual_permissions"]


def usual_permissions(path: str | os.PathLike) -> None:
    """Give a temporary file or folder the permissions a newly created one would have (umask applied).

    ``tempfile`` makes them private (0600 / 0700); the finished output should not be.
    """
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(path, (0o777 if os.path.isdir(path) else 0o666) & ~mask)


@contextmanager
def atomic_path(path: str | os.PathLike, suffix: str = ".part") -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on a clean exit rename it onto ``path``.

    The temporary file keeps the target's extension at the end of its name (``.NAME.XXXX.part``
    plus nothing else), so pass ``extension=`` to writers that guess the format from the name.
    On any exception (KeyboardInterrupt included) the temporary file is removed and the exception
    propagates; ``path`` is left as it was.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=folder)
    except OSError as exc:  # name the user's file, not our temporary one
        raise OSError(f"cannot write '{target}': {exc.strerror or exc}") from None
    os.close(fd)
    try:
        yield Path(tmp)
        usual_permissions(tmp)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)

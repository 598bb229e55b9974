"""Outputs are written atomically: all or nothing under the user's file name."""

from __future__ import annotations

import os
import stat

import pytest

from tiler.atomic import atomic_path, write_text


def test_success_replaces_and_has_usual_permissions(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")
    write_text(target, "new")
    assert target.read_text() == "new"
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]


@pytest.mark.parametrize("exc", [RuntimeError("boom"), KeyboardInterrupt()])
def test_failure_leaves_old_file_and_no_temporary(tmp_path, exc):
    target = tmp_path / "out.png"
    target.write_bytes(b"previous")
    with pytest.raises(type(exc)):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"half")
            raise exc
    assert target.read_bytes() == b"previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.png"]


def test_unwritable_folder_names_the_target(tmp_path):
    target = tmp_path / "missing" / "out.svg"
    with pytest.raises(OSError, match=r"cannot write '.*missing/out\.svg'"):
        write_text(target, "x")

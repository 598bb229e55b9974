"""How tiler's entry point reports errors and interrupts."""

from __future__ import annotations

import argparse

import pytest

from tiler import cli


def _run_with(func, capsys, *argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("--debug", action="store_true")
    parser.set_defaults(func=func)
    original = cli.build_parser
    cli.build_parser = lambda: parser
    try:
        rc = cli.main(list(argv))
    finally:
        cli.build_parser = original
    return rc, capsys.readouterr().err


def test_user_errors_are_one_line_exit_2(capsys):
    def fail(args):
        raise ValueError("bad {p,q}")

    rc, err = _run_with(fail, capsys)
    assert rc == 2 and err == "tiler: error: bad {p,q}\n"


def test_debug_shows_the_traceback(capsys):
    def fail(args):
        raise ValueError("bad")

    with pytest.raises(ValueError):
        _run_with(fail, capsys, "--debug")


def test_interrupt_wrapped_by_compiled_code_is_still_an_interrupt(capsys):
    # numba turns a Ctrl-C that lands while it loads a cached function into SystemError
    def fail(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError("CPUDispatcher(...) returned a result with an exception set") from exc

    rc, err = _run_with(fail, capsys)
    assert rc == 130 and err == "tiler: interrupted\n"


def test_unrelated_system_error_propagates(capsys):
    def fail(args):
        raise SystemError("genuine bug")

    with pytest.raises(SystemError):
        _run_with(fail, capsys)


def test_warnings_are_one_line_naming_the_problem(capsys, tmp_path):
    # a 3-colour palette for the 8 colours of {7,3}'s proper colouring: the renderer warns
    args = ["still", "--size", "64x64", "--n", "48", "--palette", "#ff0000,#00ff00,#0000ff",
            "--out", str(tmp_path / "a.png")]
    assert cli.main(args) == 0
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    warned = [line for line in err if "palette" in line]
    assert warned == ["tiler: warning: the tiling uses 8 colours but the palette has 3: "
                      "some neighbouring tiles will share a fill colour"]
    assert not any("UserWarning" in line or ".py:" in line for line in err)
    # --debug leaves warnings to Python (here: to pytest's recorder)
    with pytest.warns(UserWarning, match="8 colours but the palette has 3"):
        assert cli.main(["--debug", *args]) == 0

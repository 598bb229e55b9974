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

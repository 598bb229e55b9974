"""The ``tiler`` command line: one parser, one subcommand module each.

Every subcommand lives in ``tiler/cli/commands/<name>.py`` (``tiler bench <name>`` in
``tiler/cli/commands/bench.py``, over the measuring functions of :mod:`tiler.bench`) and exposes
``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed arguments. Command modules import their heavy
dependencies inside that callable, so ``tiler --help`` stays fast and GL-free.

Errors meant for the user are raised as :class:`tiler.cli.errors.CliError` (or ``ValueError`` /
``OSError`` from the library) and printed as one line on stderr with exit code 2; ``--debug``
shows the traceback instead. Warnings are one line too (``tiler: warning: ...``), without
Python's file, line and source; ``--debug`` keeps Python's form.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from typing import Any, NoReturn, Sequence

from tiler import __version__
from tiler.cli.errors import CliError

#: Subcommands in the order ``tiler --help`` lists them.
COMMANDS = ("demo", "still", "render", "window", "blend", "shapes", "tilings", "bench")


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (``tiler still: error: ...``), exit code 2.

    argparse prints its usage block before the message; the README promises one line per error,
    and ``tiler COMMAND --help`` still shows the usage.
    """

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the full ``tiler`` argument parser."""
    parser = OneLineParser(
        prog="tiler",
        description=(
            "Blend hyperbolic closed curves (Ikemakhen & Ahanchaou, SGP 2021) and animate "
            "{p,q} tilings of the Poincaré disc whose motif is the in-between curve."
        ),
        epilog="Run 'tiler COMMAND --help' for a command's options and examples.",
    )
    parser.add_argument("--version", action="version", version=f"tiler {__version__}")
    parser.add_argument("--debug", action="store_true", help="show full tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name in COMMANDS:
        importlib.import_module(f"tiler.cli.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``tiler`` console script; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        with warnings.catch_warnings():
            if not args.debug:
                warnings.showwarning = _warning_line
            result = args.func(args)
    except KeyboardInterrupt:
        print("tiler: interrupted", file=sys.stderr)
        return 130
    except (CliError, ValueError, OSError, RuntimeError) as exc:
        if _interrupted(exc):
            print("tiler: interrupted", file=sys.stderr)
            return 130
        if args.debug:
            raise
        print(f"tiler: error: {exc}", file=sys.stderr)
        return 2
    except MemoryError:
        if args.debug:
            raise
        print("tiler: error: out of memory: ask for less work (a smaller --size, --n, --frames or "
              "--duration, or smaller p and q)", file=sys.stderr)
        return 2
    except SystemError as exc:
        if not _interrupted(exc):
            raise
        print("tiler: interrupted", file=sys.stderr)
        return 130
    return int(result or 0)


def _warning_line(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """``warnings.showwarning`` for the command line: the message alone, as one line on stderr."""
    text = " ".join(str(message).split())
    print(f"tiler: warning: {text}", file=sys.stderr if file is None else file)


def _interrupted(exc: BaseException) -> bool:
    """Whether ``exc`` was caused by Ctrl-C.

    Compiled code can wrap a KeyboardInterrupt that lands inside it (numba re-raises one caught
    while loading a cached function as ``SystemError``); follow the chain of causes to find it.
    """
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

"""GLSL programs, one file per program (``#version`` first, then
``#if defined VERTEX_SHADER … #elif defined FRAGMENT_SHADER``), shipped as package data.

Load them with :func:`source`, which reads through :mod:`importlib.resources` (so both a
regular and an editable install find them) and caches the text. Code shared by several
programs lives in ``shaders/lib/`` and is pulled in by a line ``#include "NAME.glsl"``, which
:func:`stage_sources` expands between ``#line`` directives, so a driver's error messages keep
pointing at the right line of the right file (source string 0 is the program, k its k-th include).
"""

from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources

__all__ = ["source", "stage_sources", "available", "library"]

_INCLUDE = re.compile(r'^\s*#include\s+"([A-Za-z0-9_.-]+)"\s*$')
_MACRO = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def available() -> list[str]:
    """Names (without ``.glsl``) of the shader programs shipped in this package."""
    return sorted(
        entry.name[: -len(".glsl")]
        for entry in resources.files(__name__).iterdir()
        if entry.name.endswith(".glsl")
    )


@lru_cache(maxsize=None)
def source(name: str) -> str:
    """Text of the program ``name`` (``shaders/<name>.glsl``).

    Raises
    ------
    FileNotFoundError
        If no such program ships with the package.
    """
    entry = resources.files(__name__).joinpath(f"{name}.glsl")
    if not entry.is_file():
        raise FileNotFoundError(f"no shader program {name!r} in the shaders package (have: {', '.join(available())})")
    return entry.read_text(encoding="utf-8")


@lru_cache(maxsize=None)
def library(name: str) -> str:
    """Text of the shared file ``shaders/lib/<name>`` (``name`` with its ``.glsl``)."""
    entry = resources.files(__name__).joinpath("lib", name)
    if not entry.is_file():
        raise FileNotFoundError(f"no shader include {name!r} in shaders/lib")
    return entry.read_text(encoding="utf-8")


def _expand(text: str) -> str:
    """Replace each ``#include "NAME"`` line of ``text`` (a program after its first line) by
    ``shaders/lib/NAME``, with ``#line`` directives that keep the line numbers right."""
    out = []
    string = 0  # the k-th include is source string k (the program is 0)
    for number, line in enumerate(text.split("\n"), start=2):  # text starts at line 2, after #version
        match = _INCLUDE.match(line)
        if match is None:
            out.append(line)
            continue
        string += 1
        out += [f"#line 1 {string}", library(match.group(1)).rstrip("\n"), f"#line {number + 1} 0"]
    return "\n".join(out)


@lru_cache(maxsize=None)
def stage_sources(
    name: str,
    stages: tuple[str, ...] = ("VERTEX_SHADER", "FRAGMENT_SHADER"),
    defines: tuple[str, ...] = (),
) -> dict[str, str]:
    """Split a one-file program into per-stage sources by inserting ``#define <STAGE>`` after ``#version``.

    Parameters
    ----------
    name : str
        The program (``shaders/<name>.glsl``).
    stages : tuple of str
        The stages to make, each a macro the file tests with ``#if defined``.
    defines : tuple of str
        Further macros defined (to 1) in every stage, for a program's variants (``("MODELS",)``:
        the projection-model code, which the plain disc's variant does not carry).

    Returns
    -------
    dict
        Stage name (e.g. ``"VERTEX_SHADER"``) to its complete source, with includes expanded
        and a ``#line 2 0`` after the defines, so line numbers are the file's.
    """
    for macro in (*stages, *defines):
        if not _MACRO.match(macro):
            raise ValueError(f"not a GLSL macro name: {macro!r}")
    text = source(name)
    head, sep, rest = text.partition("\n")
    if not head.lstrip().startswith("#version"):
        raise ValueError(f"shader {name!r} must start with a #version line")
    rest = _expand(rest)
    extra = "".join(f"#define {macro} 1\n" for macro in defines)
    return {stage: f"{head}\n#define {stage} 1\n{extra}#line 2 0\n{rest}" for stage in stages}

"""GLSL programs, one file per program (``#version`` first, then
``#if defined VERTEX_SHADER … #elif defined FRAGMENT_SHADER``), shipped as package data.

Load them with :func:`source`, which reads through :mod:`importlib.resources` (so both a
regular and an editable install find them) and caches the text.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

__all__ = ["source", "stage_sources", "available"]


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
def stage_sources(name: str, stages: tuple[str, ...] = ("VERTEX_SHADER", "FRAGMENT_SHADER")) -> dict[str, str]:
    """Split a one-file program into per-stage sources by inserting ``#define <STAGE>`` after ``#version``.

    Returns a mapping from stage name (e.g. ``"VERTEX_SHADER"``) to its complete source.
    """
    text = source(name)
    head, sep, rest = text.partition("\n")
    if not head.lstrip().startswith("#version"):
        raise ValueError(f"shader {name!r} must start with a #version line")
    return {stage: f"{head}\n#define {stage} 1\n{rest}" for stage in stages}

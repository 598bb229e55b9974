"""Shared fixtures: one OpenGL context factory for every GL test (after moderngl's own tests)."""

from __future__ import annotations

import os

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--regenerate-golden",
        action="store_true",
        default=False,
        help="rewrite the golden PNGs under tests/golden/ from the current renderer instead of comparing",
    )


@pytest.fixture(scope="session")
def regenerate_golden(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--regenerate-golden")) or os.environ.get("TILER_REGENERATE_GOLDEN") == "1"


@pytest.fixture(scope="session")
def gl_context():
    """One standalone EGL context for the whole session; GL tests skip only if none can be made."""
    moderngl = pytest.importorskip("moderngl")
    try:
        ctx = moderngl.create_context(standalone=True, backend="egl", require=330)
    except Exception as exc:  # no EGL driver on this machine
        pytest.skip(f"no EGL OpenGL context: {exc}")
    yield ctx
    ctx.release()


@pytest.fixture()
def ctx(gl_context):
    """The session context, made current for the test (a renderer made and released by an earlier
    test leaves no context current), with ``ctx.error`` checked clean before and after it."""
    with gl_context:
        assert gl_context.error == "GL_NO_ERROR"
        yield gl_context
        assert gl_context.error == "GL_NO_ERROR"

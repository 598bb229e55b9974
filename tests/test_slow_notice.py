"""The slow-blend notice (core.compiling.SlowNotice): one line on stderr, once per process, when one
blend has run for a while (curves of large hyperbolic size can take up to a minute a blend).

The notice is checked on its own with short delays against bodies that sleep longer or shorter,
and wired into core.blend and core.Blender.at with the solver slowed down by a sleep (a real slow
blend takes tens of seconds). Nothing is printed where the blend ends sooner, nor during the
process's first blend when the compile notice has said the solver is being compiled.
"""

from __future__ import annotations

import sys
import time

import pytest

import core
from core import closure, compiling, examples

LINE = "has run for"


def _notice(after: float = 0.2, unless=lambda: False) -> compiling.SlowNotice:
    return compiling.SlowNotice("the blend at t = {t} has run for {after} s", after, unless=unless)


def test_a_slow_body_is_named_once_with_its_t(capfd) -> None:
    notice = _notice()
    with notice.watch(0.25):
        time.sleep(0.6)
    err = capfd.readouterr().err
    assert err.count(LINE) == 1
    assert "hyperblend: the blend at t = 0.25 has run for 0.2 s" in err
    with notice.watch(0.5):  # once per process: the second slow body says nothing
        time.sleep(0.5)
    assert LINE not in capfd.readouterr().err


def test_a_body_that_ends_sooner_says_nothing(capfd) -> None:
    notice = _notice(after=0.4)
    for _ in range(20):  # many short ones in a row, as an animation's blends are
        with notice.watch(0.5):
            time.sleep(0.01)
    time.sleep(0.8)  # past every deadline: the ended bodies are not reported late
    assert LINE not in capfd.readouterr().err
    assert not notice.announced and notice.finished
    with notice.watch(0.75):  # and a slow one after them still is
        time.sleep(0.7)
    assert capfd.readouterr().err.count(LINE) == 1


def test_nothing_while_the_unless_condition_holds(capfd) -> None:
    notice = _notice(unless=lambda: True)
    with notice.watch(0.5):
        time.sleep(0.5)
    assert LINE not in capfd.readouterr().err
    assert notice.finished and not notice.announced


def test_a_body_that_raises_ends_its_watch(capfd) -> None:
    notice = _notice(after=0.3)
    with pytest.raises(RuntimeError):
        with notice.watch(0.5):
            raise RuntimeError("boom")
    time.sleep(0.6)
    assert LINE not in capfd.readouterr().err


def _blend_module():
    return sys.modules["core.blend"]


def test_blend_and_blender_are_watched(monkeypatch, capfd) -> None:
    z0, z1 = examples.pair("ellipse-blob", 20)
    core.blend(z0, z1, 0.5)  # compiled in this process: the compile exception no longer applies
    real_solve, real_path_solve = closure.solve, closure.Path.solve

    def slow_solve(*args, **kwargs):
        time.sleep(0.6)
        return real_solve(*args, **kwargs)

    def slow_path_solve(self, t):
        time.sleep(0.6)
        return real_path_solve(self, t)

    module = _blend_module()
    # other tests may have made the compile notice print (their cache test patched to "empty")
    monkeypatch.setattr(module.SOLVER_NOTICE, "printed", False)
    monkeypatch.setattr(module, "SLOW_NOTICE", _notice(unless=module.SLOW_NOTICE.unless))
    monkeypatch.setattr(closure, "solve", slow_solve)
    fast = core.blend(z0, z1, 0.3)
    assert capfd.readouterr().err.count("hyperblend: the blend at t = 0.3 has run for") == 1
    assert fast.closure_error < 1e-9  # the watch leaves the result alone
    monkeypatch.setattr(module, "SLOW_NOTICE", _notice(unless=module.SLOW_NOTICE.unless))
    monkeypatch.setattr(closure.Path, "solve", slow_path_solve)
    core.Blender(z0, z1).at(0.7)
    assert capfd.readouterr().err.count("hyperblend: the blend at t = 0.7 has run for") == 1


def test_not_during_the_first_blend_that_compiles(monkeypatch) -> None:
    # the library's own condition: while the compile notice has been printed and no blend has
    # ended, a slow blend is the compile, which its own line already names
    module = _blend_module()
    notice = compiling.SlowNotice("x", 0.2, unless=module.SLOW_NOTICE.unless)
    monkeypatch.setattr(module, "SLOW_NOTICE", notice)
    monkeypatch.setattr(module.SOLVER_NOTICE, "printed", True)
    assert notice.unless()
    with notice.watch(0.5):
        pass
    assert not notice.unless()  # a blend has ended: the kernels are compiled now
    monkeypatch.setattr(module.SOLVER_NOTICE, "printed", False)
    assert not _notice(unless=module.SLOW_NOTICE.unless).unless()

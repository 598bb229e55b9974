"""First run (issue 10): the compile notice on stderr, and one compiled signature per solver kernel.

A fresh numba cache is told from a warm one by a child process that only imports the package
(no compile); the notice's once-only rule and its absence on a warm cache are checked in this
process with the cache test monkeypatched, on the library and on `tiler still`. The solver paths
(both ends' branches, folds, the SQP from ε = 0, a seeded branch) must all call each kernel with
the same argument types: every further signature is another full compile on first run.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import core
from core import closure, examples
from core.blend import _Pair

NOTICE = "compiling the closing solver"
FILL_NOTICE = "compiling the fill triangulation"


def _blend_module():
    return sys.modules["core.blend"]


def test_a_fresh_numba_cache_is_seen_as_empty(tmp_path):
    code = "import sys, core; print(sys.modules['core.blend'].SOLVER_NOTICE.cache_is_empty())"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True"
    assert NOTICE not in out.stderr  # importing compiles nothing and says nothing
    # this process has blended (or does so now), so its own cache holds the Newton kernel
    z0, z1 = examples.pair("ellipse-blob", 20)
    core.blend(z0, z1, 0.5)
    assert _blend_module().SOLVER_NOTICE.cache_is_empty() is False


def test_still_says_once_on_stderr_that_it_compiles_and_nothing_when_warm(monkeypatch, capsys, tmp_path: Path):
    from tiler.cli import main
    from tiler.render import fill

    notices = (_blend_module().SOLVER_NOTICE, fill.NOTICE)
    args = ["still", "--size", "64x64", "--n", "48", "--out", str(tmp_path / "a.png")]
    for notice in notices:
        monkeypatch.setattr(notice, "announced", False)
        monkeypatch.setattr(notice, "cache_is_empty", lambda: True)
    assert main(args) == 0
    assert main(args) == 0
    out = capsys.readouterr()
    lines = [s for s in out.err.splitlines() if "compiling" in s]
    # the solver's notice, then the fill triangulation's (the renderer's kernels), each once
    assert len(lines) == 2 and NOTICE in lines[0] and FILL_NOTICE in lines[1] and "compiling" not in out.out
    for line in lines:
        assert "first run only" in line and " s" in line  # says how long it usually takes
    for notice in notices:
        monkeypatch.setattr(notice, "announced", False)
        monkeypatch.setattr(notice, "cache_is_empty", lambda: False)
    assert main(args) == 0
    assert "compiling" not in capsys.readouterr().err


def test_the_fill_notice_reads_the_fill_kernels_cache(tmp_path):
    from tiler.render import fill

    code = "from tiler.render import fill; print(fill.NOTICE.cache_is_empty())"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True" and "compiling" not in out.stderr
    fill.triangulate([0.5 * np.exp(2j * np.pi * np.arange(12) / 12)])  # compiled (or loaded) here
    assert fill.NOTICE.cache_is_empty() is False


def test_every_solver_path_calls_the_kernels_with_one_signature():
    # star -> heart folds under Alg. 2 (both ends' branches, a switch); the pairs moved to the rim too
    for name, n in (("star-heart", 64), ("ellipse-blob", 40)):
        z0, z1 = examples.pair(name, n)
        for method in ("angle", "curvature"):
            core.blend(z0, z1, 0.3, method=method)
            rim = [core.to_infinity(z, 0.4, reach=0.999) for z in (z0, z1)]
            core.blend(*rim, 0.7, method=method)
            bl = core.Blender(z0, z1, method)
            bl.folds
            bl.at(0.55)
    p = _Pair(*examples.pair("star-heart", 64), "curvature")
    ok, *_ = closure._from_zero(p.d0, p.d1, p.x0, p.x1, p.code, 0.5)  # the fallback SQP and its Newton polish
    assert ok  # so that the seeded branch below reaches its own Newton call
    closure.Path(p.d0, p.d1, p.x0, p.x1, p.code)._seeded(0.4, 0.6, 0, [])  # a branch seeded in a gap
    # the kernels only the solver calls (tests call others directly, with arrays of their own)
    names = ("_newton", "_leg", "_tangent", "_end_tangent", "_kkt_solve", "_hessian_solve_into")
    seen = {name: [str(s) for s in getattr(closure, name).signatures] for name in names}
    assert len(seen["_newton"]) == 1 and len(seen["_leg"]) == 1
    assert {name: sigs for name, sigs in seen.items() if len(sigs) > 1} == {}

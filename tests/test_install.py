"""A wheel installs and runs outside the tree, with the GLSL programs and shape data as package data."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
import venv
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]

PROBE = textwrap.dedent(
    """
    import importlib.util, json, pathlib
    import shaders
    core_dir = pathlib.Path(importlib.util.find_spec("core").submodule_search_locations[0])
    print(json.dumps({
        "shaders_file": shaders.__file__,
        "programs": {name: shaders.source(name) for name in shaders.available()},
        "core_dir": str(core_dir),
        "svg_data": sorted(p.name for p in (core_dir / "data").glob("*.svg")),
        "version": __import__("tiler").__version__,
    }))
    """
)


@pytest.mark.slow
def test_wheel_installs_and_runs_from_outside_the_tree(tmp_path: Path) -> None:
    # As a user installing a release would: build a wheel from a copy of the sources (so the build
    # leaves nothing in the checkout), install it with its dependencies into a fresh venv, and run
    # the command line from a folder that is not the source tree.
    src = tmp_path / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(".git", ".ci", "build", "dist", "*.egg-info", "__pycache__", "docs", "tests", ".venv", "venv"))
    dist = tmp_path / "dist"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--disable-pip-version-check", "-w", str(dist), str(src)],
        check=True, cwd=tmp_path, timeout=300,
    )
    (wheel,) = dist.glob("hyperblend_tiler-*.whl")
    shutil.rmtree(src)  # nothing may come from the sources any more
    env_dir = tmp_path / "venv"
    # The venv gets no pip of its own (ensurepip took 9-10 s): this pip installs into it
    # (``--python``, pip >= 22.3), resolving the wheel's dependencies the same way. Byte-compiling
    # numpy's and scipy's thousands of files took another ~30 s and tests nothing of ours.
    venv.EnvBuilder(with_pip=False).create(env_dir)
    bindir = env_dir / ("Scripts" if os.name == "nt" else "bin")
    python = bindir / "python"
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-compile",
                    "--disable-pip-version-check", str(wheel)], check=True, cwd=tmp_path, timeout=600)
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    # a crash of the CLI (one segfault of `tiler demo` in 35 runs, not reproduced) then leaves its
    # Python traceback in the assertion message instead of an empty stderr
    env["PYTHONFAULTHANDLER"] = "1"

    def tiler(*args: str) -> str:
        proc = subprocess.run([str(bindir / "tiler"), *args], cwd=work, env=env, capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, (args, proc.stderr)
        return proc.stdout

    assert "demo" in tiler("--help") and "bench" in tiler("--help")
    assert "bat" in tiler("shapes") and "butterfly" in tiler("shapes")
    assert "render" in tiler("bench", "--help")
    tiler("still", "--size", "256x256", "--out", "s.png")
    import imageio.v3 as iio

    image = iio.imread(work / "s.png")
    assert image.shape[:2] == (256, 256)
    assert len(np.unique(image.reshape(-1, image.shape[-1]), axis=0)) > 3  # a picture, not a blank
    tiler("demo", "--out-dir", "d")  # the README's main job, from the wheel
    assert sorted(p.name for p in (work / "d").iterdir()) == ["bat-butterfly.mp4", "bat-butterfly.png"]
    assert (work / "d" / "bat-butterfly.mp4").stat().st_size > 10_000
    out = subprocess.run([str(python), "-c", PROBE], check=True, cwd=work, env=env, capture_output=True, text=True, timeout=60)
    info = json.loads(out.stdout)
    # imported from the venv, not from a checkout
    assert Path(info["shaders_file"]).resolve().is_relative_to(env_dir.resolve())
    assert Path(info["core_dir"]).resolve().is_relative_to(env_dir.resolve())
    repo_programs = sorted(p.stem for p in (REPO / "shaders").glob("*.glsl"))
    assert sorted(info["programs"]) == repo_programs
    for name, text in info["programs"].items():
        assert text == (REPO / "shaders" / f"{name}.glsl").read_text(encoding="utf-8")
        assert text.lstrip().startswith("#version"), name
    assert info["svg_data"] == sorted(p.name for p in (REPO / "core" / "data").glob("*.svg"))
    assert info["version"] == _project_version()


def _project_version() -> str:
    import tomllib

    return tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]["version"]


def test_shader_loader_reads_package_files() -> None:
    import shaders

    names = shaders.available()
    assert names == sorted(p.stem for p in (REPO / "shaders").glob("*.glsl"))
    for name in names:
        stages = shaders.stage_sources(name)
        for stage, text in stages.items():
            first, second = text.split("\n")[:2]
            assert first.startswith("#version")
            assert second == f"#define {stage} 1"
        assert shaders.source(name) is shaders.source(name)  # cached
    with pytest.raises(FileNotFoundError, match="no shader program"):
        shaders.source("does-not-exist")


def test_includes_keep_driver_line_numbers() -> None:
    # Follow GLSL's #line rule (the line after '#line N S' is line N of source string S) through
    # each expanded stage: every line must be the line of the file it is attributed to.
    import shaders

    for name in shaders.available():
        files = {0: (REPO / "shaders" / f"{name}.glsl").read_text(encoding="utf-8").split("\n")}
        text = files[0]
        included = [line.split('"')[1] for line in text if line.strip().startswith("#include")]
        for k, inc in enumerate(included, start=1):  # the k-th include is source string k
            files[k] = (REPO / "shaders" / "lib" / inc).read_text(encoding="utf-8").split("\n")
        for defines in ((), ("MODELS",)):  # the plain program and its projection-model variant
            for stage, src in shaders.stage_sources(name, defines=defines).items():
                string, number = 0, 1
                assert "#include" not in src
                head = src.split("\n")[: 2 + len(defines)]
                assert head[1:] == [f"#define {m} 1" for m in (stage, *defines)]
                for line in src.split("\n")[2 + len(defines):]:
                    if line.startswith("#line"):
                        _, n, s = line.split()
                        string, number = int(s), int(n)
                        continue
                    assert files[string][number - 1] == line, (name, stage, defines, string, number)
                    number += 1
    assert "cmul" in shaders.library("complex.glsl")
    with pytest.raises(ValueError, match="not a GLSL macro name"):
        shaders.stage_sources("line", defines=("MODELS 1\n#define X",))
    with pytest.raises(FileNotFoundError, match="no shader include"):
        shaders.library("missing.glsl")

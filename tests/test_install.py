"""A regular (non-editable) install finds the GLSL programs and the shape data as package data."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import textwrap
import venv
from pathlib import Path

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
    }))
    """
)


@pytest.mark.slow
def test_non_editable_install_ships_shaders(tmp_path: Path) -> None:
    # install from a copy of the sources, so the build leaves no build/ or egg-info in the checkout
    src = tmp_path / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(".git", ".ci", "build", "*.egg-info", "__pycache__", "docs", "tests"))
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    python = env_dir / ("Scripts" if os.name == "nt" else "bin") / "python"
    # --no-deps: only the project's own files matter here; the build backend comes from PyPI
    subprocess.run(
        [str(python), "-m", "pip", "install", "-q", "--no-deps", "--disable-pip-version-check", str(src)],
        check=True,
        cwd=tmp_path,
        timeout=300,
    )
    out = subprocess.run([str(python), "-c", PROBE], check=True, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    info = json.loads(out.stdout)
    # imported from the venv, not from the checkout
    assert Path(info["shaders_file"]).resolve().is_relative_to(env_dir.resolve())
    assert Path(info["core_dir"]).resolve().is_relative_to(env_dir.resolve())
    repo_programs = sorted(p.stem for p in (REPO / "shaders").glob("*.glsl"))
    assert sorted(info["programs"]) == repo_programs
    for name, text in info["programs"].items():
        assert text == (REPO / "shaders" / f"{name}.glsl").read_text(encoding="utf-8")
        assert text.lstrip().startswith("#version"), name
    assert info["svg_data"] == sorted(p.name for p in (REPO / "core" / "data").glob("*.svg"))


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

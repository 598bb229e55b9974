"""The design card's boundaries: core stays free of GL, window, video and plotting imports."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import core

FORBIDDEN = ("moderngl", "glfw", "glcontext", "imageio", "imageio_ffmpeg", "av", "matplotlib", "tiler")

PROBE = """
import importlib, json, pkgutil, sys
import core
for info in pkgutil.walk_packages(core.__path__, "core."):
    importlib.import_module(info.name)
print(json.dumps(sorted(sys.modules)))
"""


def test_core_imports_no_gl_window_video_or_plotting() -> None:
    out = subprocess.run([sys.executable, "-c", PROBE], check=True, capture_output=True, text=True, timeout=120)
    loaded = set(json.loads(out.stdout))
    bad = sorted(m for m in loaded if m.split(".")[0] in FORBIDDEN)
    assert not bad, f"core pulls in {bad}"


def test_core_sources_do_not_mention_gl_modules() -> None:
    root = Path(core.__file__).parent
    for path in root.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        for name in ("moderngl", "glfw", "imageio", "matplotlib"):
            assert f"import {name}" not in text, f"{path.name} imports {name}"


def test_import_tiler_and_cli_load_no_gl() -> None:
    # building the whole CLI parser must not even import a GL binding: no GL call at import time
    probe = "import sys, json, tiler, tiler.cli; tiler.cli.build_parser(); print(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], check=True, capture_output=True, text=True, timeout=60)
    loaded = set(json.loads(out.stdout))
    assert not loaded & {"moderngl", "glcontext", "glfw"}


def test_cli_version() -> None:
    import tiler

    out = subprocess.run([sys.executable, "-m", "tiler", "--version"], check=True, capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == f"tiler {tiler.__version__}"

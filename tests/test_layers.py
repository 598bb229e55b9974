"""The layers of the code, as rules that fail when broken.

core < tiler's shared helpers (atomic, defaults, paths) < tiler.group < tiler.render <
tiler.animate < tiler.bench < tiler.cli: a module imports only from its own layer and the ones
below it, at module level or inside a function alike (read from the source, so a lazy import
cannot hide). Only the command line parses arguments. Modules inside the layers import the
layer they need, never the ``tiler`` facade (which reaches every layer).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

#: Layers from the bottom up; each may import the ones before it.
LAYERS = ("core", "tiler.shared", "tiler.group", "tiler.render", "tiler.animate", "tiler.bench", "tiler.cli")
#: tiler's top-level modules below every layer (the facade and the entry point are not layers).
SHARED = {"tiler.atomic", "tiler.defaults", "tiler.paths", "tiler.collisions", "tiler.limits"}
FACADE = {"tiler", "tiler.__main__"}
#: Third-party modules core must never import: no GL, window, video or plotting in the maths.
CORE_FORBIDDEN = ("moderngl", "glcontext", "glfw", "imageio", "imageio_ffmpeg", "av", "matplotlib")


def module_name(path: Path) -> str:
    rel = path.relative_to(REPO).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def layer_of(module: str) -> str | None:
    if module in FACADE:
        return None
    if module in SHARED:
        return "tiler.shared"
    for layer in LAYERS:
        if module == layer or module.startswith(layer + "."):
            return layer
    return "tiler.shared" if module.startswith("tiler.") else None


def imports(path: Path, me: str | None = None) -> list[tuple[int, str]]:
    """Every module ``path`` imports (absolute names), with line numbers, wherever the import is."""
    me = me or module_name(path)
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the module's package
                base = me.split(".")
                base = base[: len(base) - node.level + (1 if path.name == "__init__.py" else 0)]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            if name == "tiler" and all(a.name.startswith("__") for a in node.names):
                continue  # `from tiler import __version__` reads metadata, not a layer
            out.append((node.lineno, name))
            # `from tiler.render import lod` imports tiler.render.lod
            out += [(node.lineno, f"{name}.{alias.name}") for alias in node.names if alias.name != "*"]
    return out


def sources() -> list[Path]:
    return sorted(p for pkg in ("core", "tiler") for p in (REPO / pkg).rglob("*.py"))


def violations(files: list[tuple[Path, str]] | None = None) -> list[str]:
    """One line per forbidden import in ``files`` (path, module name), default every source file."""
    bad: list[str] = []
    for path, me in files or [(p, module_name(p)) for p in sources()]:
        mine = layer_of(me)
        rank = LAYERS.index(mine) if mine else len(LAYERS)
        seen: set[tuple[int, str | None]] = set()
        for line, name in imports(path, me):
            where = f"{me}:{line}"
            top = name.split(".")[0]
            if top == "argparse" and mine != "tiler.cli":
                bad.append(f"{where}: imports argparse outside the command line")
            if mine == "core" and top in CORE_FORBIDDEN:
                bad.append(f"{where}: core imports {name}")
            if top not in ("core", "tiler"):
                continue
            if name == "tiler" and mine is not None:
                bad.append(f"{where}: imports the tiler facade from inside a layer")
                continue
            other = layer_of(name)
            if other is not None and mine is not None and LAYERS.index(other) > rank and (line, other) not in seen:
                seen.add((line, other))
                bad.append(f"{where}: {mine} imports {name} ({other} is above it)")
    return bad


def test_every_import_goes_down_the_layers() -> None:
    assert violations() == []


def test_the_rules_catch_an_upward_import(tmp_path: Path) -> None:
    # the checker itself must fail on the imports it forbids
    probe = tmp_path / "probe.py"
    probe.write_text("import argparse\n\ndef f():\n    from tiler.render.renderer import Renderer\n    import tiler\n")
    found = violations([(probe, "tiler.group.probe")])
    assert len(found) == 3, found
    assert any("argparse" in v for v in found)
    assert any("tiler.group imports tiler.render.renderer" in v for v in found)
    assert any("facade" in v for v in found)


def test_core_imports_nothing_of_tiler() -> None:
    for path in (REPO / "core").rglob("*.py"):
        for line, name in imports(path):
            assert name.split(".")[0] != "tiler", f"{path.name}:{line} imports {name}"


def test_tiler_top_level_holds_only_the_facade_entry_points_and_shared_helpers() -> None:
    top = sorted(p.stem for p in (REPO / "tiler").glob("*.py"))
    assert set(top) == {"__init__", "__main__"} | {m.split(".")[1] for m in SHARED}
    assert len(top) <= 8
    layers = sorted(p.name for p in (REPO / "tiler").iterdir() if (p / "__init__.py").is_file())
    assert layers == ["animate", "bench", "cli", "group", "render"]


@pytest.mark.parametrize("name", ["Scene", "Renderer", "tiles", "render_video", "RenderReport", "FrameStats"])
def test_facade_names_resolve_and_are_listed(name: str) -> None:
    import tiler

    assert name in tiler.__all__
    assert getattr(tiler, name) is not None


def test_core_modules_import_no_cycle() -> None:
    # every import counts, lazy ones too: a cycle hidden inside a function is still a cycle
    graph = {}
    for path in (REPO / "core").rglob("*.py"):
        me = module_name(path)
        graph[me] = {name for _, name in imports(path) if name.startswith("core.") and name != me}
    graph = {m: {n for n in deps if n in graph} for m, deps in graph.items()}

    def reach(start: str) -> set[str]:
        seen, todo = set(), [start]
        while todo:
            for n in graph[todo.pop()]:
                if n not in seen:
                    seen.add(n)
                    todo.append(n)
        return seen

    # core/__init__ imports everything, and modules may import core.X through it: leave it out
    graph.pop("core", None)
    for deps in graph.values():
        deps.discard("core")
    cycles = sorted(m for m in graph if m in reach(m))
    assert cycles == [], f"import cycle through {cycles}"

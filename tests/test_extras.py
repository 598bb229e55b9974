"""Optional features: a missing package is one line naming the extra that installs it."""

from __future__ import annotations

import sys

import pytest

from tiler.animate.extras import MissingExtra, require
from tiler.cli import main


def test_require_names_the_extra_and_is_both_import_and_runtime_error() -> None:
    assert require("json", "x", "plot").dumps([1]) == "[1]"
    with pytest.raises(MissingExtra, match=r"the thing needs the Python package nosuch: pip install 'hyperblend-tiler\[plot\]'") as err:
        require("nosuch.sub", "the thing", "plot")
    assert isinstance(err.value, ImportError) and isinstance(err.value, RuntimeError)


@pytest.mark.parametrize(
    "module,argv,extra",
    [
        ("glfw", ["window", "--frames", "1"], "window"),
        ("matplotlib.backends.backend_agg", ["blend", "--source", "heart", "--target", "star", "--n", "32", "--frames", "3"], "plot"),
    ],
)
def test_cli_reports_a_missing_extra_in_one_line(module, argv, extra, monkeypatch, capsys, tmp_path) -> None:
    monkeypatch.setitem(sys.modules, module, None)  # its import raises ImportError
    if argv[0] == "blend":
        argv = [*argv, "--out", str(tmp_path / "m.png")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("tiler: error:") and "\n" not in err
    assert f"pip install 'hyperblend-tiler[{extra}]'" in err
    assert list(tmp_path.iterdir()) == []


def test_widget_without_jupyter_rfb_names_the_notebook_extra(monkeypatch) -> None:
    import tiler

    monkeypatch.setitem(sys.modules, "jupyter_rfb", None)
    with pytest.raises(ImportError, match=r"hyperblend-tiler\[notebook\]"):
        tiler.widget()


@pytest.mark.gl
def test_stills_and_videos_need_no_extra(tmp_path) -> None:
    # as a base install: glfw, matplotlib and the notebook packages cannot be imported
    import subprocess

    code = (
        "import sys\n"
        "for m in ('glfw', 'matplotlib', 'jupyter_rfb', 'ipywidgets', 'cairosvg'): sys.modules[m] = None\n"
        "from tiler.cli import main\n"
        f"assert main(['still', '--size', '96x96', '--n', '48', '--out', r'{tmp_path / 's.png'}']) == 0\n"
        f"assert main(['still', '--size', '96x96', '--n', '48', '--out', r'{tmp_path / 's.svg'}']) == 0\n"
        f"assert main(['render', '--size', '96x64', '--n', '48', '--duration', '0.2', '--fps', '10', '--out', r'{tmp_path / 'v.mp4'}']) == 0\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=300, capture_output=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.png", "s.svg", "v.mp4"]

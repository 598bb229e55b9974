"""examples/tour.ipynb runs top to bottom (nbclient, on the offscreen renderer), its display
outputs are PNGs of the sizes it asks for, and the blend is SVG."""

from __future__ import annotations

import base64
import io
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "tour.ipynb"

pytestmark = pytest.mark.gl


def png_shape(data: str) -> tuple[int, ...]:
    import imageio.v3 as iio

    raw = base64.b64decode(data)
    assert raw[:8] == b"\x89PNG\r\n\x1a\n"
    return iio.imread(io.BytesIO(raw), extension=".png").shape


def test_tour_runs_top_to_bottom_with_pictures_of_the_right_size(tmp_path) -> None:
    shutil.copy(NOTEBOOK, tmp_path / "tour.ipynb")
    nb = nbformat.read(tmp_path / "tour.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = {}
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for out in cell.outputs:
            assert out.output_type != "error", out
            if out.output_type == "execute_result":
                outputs[cell.source.splitlines()[-1]] = out.data
    assert png_shape(outputs["scene"]["image/png"]) == (320, 480, 4)
    assert png_shape(outputs["tiler.show(scene, t=0.9, size=(320, 320))"]["image/png"]) == (320, 320, 4)
    assert png_shape(outputs["tiler.tiles(5, 4, min_size=1 / 256)"]["image/png"]) == (512, 512, 4)
    root = ET.fromstring(outputs["b"]["image/svg+xml"])
    assert len(root.findall("{http://www.w3.org/2000/svg}path")) == 1
    assert "application/vnd.jupyter.widget-view+json" in outputs["w"]
    assert (tmp_path / "tour.svg").is_file()  # written where the notebook runs, not in the repository

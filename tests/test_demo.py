"""`tiler demo`: the Quick start's command renders a looping video and a still, and says where."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest


@pytest.mark.slow
def test_demo_writes_a_looping_video_and_a_still(tmp_path):
    import imageio.v3 as iio

    out = tmp_path / "demo"
    proc = subprocess.run(["tiler", "demo", "--out-dir", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    video, still = out / "bat-butterfly.mp4", out / "bat-butterfly.png"
    assert f"wrote {video}" in proc.stdout or "bat-butterfly.mp4" in proc.stdout
    assert "bat-butterfly.png" in proc.stdout
    assert sorted(p.name for p in out.iterdir()) == ["bat-butterfly.mp4", "bat-butterfly.png"]

    frames = iio.imread(video, plugin="pyav").astype(np.int16)
    assert frames.shape == (120, 720, 1280, 3)
    meta = iio.immeta(video, plugin="pyav")
    assert meta["codec"] == "h264" and abs(meta["fps"] - 30) < 1e-6
    # Loops seamlessly: the last frame is as close to the first as any two neighbouring frames
    # are, while the middle of the loop (the butterfly) is far from both.
    def diff(a, b):
        return float(np.abs(frames[a] - frames[b]).mean())

    neighbour = max(diff(k, k + 1) for k in range(0, 119, 7))
    assert diff(119, 0) <= neighbour + 0.5
    assert diff(0, 60) > 2 * max(neighbour, 1.0)

    # The still is the {7,3} tiling of the in-between curve at t = 1/2, distinct from both ends.
    from tiler import Renderer
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    image = iio.imread(still)
    assert image.shape == (1024, 1024, 4) and image.dtype == np.uint8
    scene = Scene(size=(1024, 1024))
    anim = Animation(scene, scene.size)
    view = anim.view(0.0)
    with Renderer(scene.size) as renderer:
        at = {t: renderer.frame(anim.motif(t), anim.tiles(view), view=view.matrix) for t in (0.0, 0.5, 1.0)}
    np.testing.assert_array_equal(image, at[0.5])
    for end in (0.0, 1.0):
        assert np.abs(at[end].astype(int) - image).mean() > 3


def test_demo_out_dir_that_is_a_file(tmp_path):
    (tmp_path / "f").write_text("x")
    proc = subprocess.run(["tiler", "demo", "--out-dir", str(tmp_path / "f")], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.startswith("tiler: error: --out-dir") and proc.stderr.count("\n") == 1

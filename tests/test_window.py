"""The realtime window, under Xvfb (GLX through Mesa): its frames are the offscreen renderer's frames.

Window-vs-offscreen comparisons are exact: both go through Mesa's llvmpipe (GLX in the window, EGL
offscreen) and both draw in GL's bottom-up orientation (the offscreen read-back turns the rows over
afterwards), so the same frame rasterizes to the same bytes. Neighbouring frames of the default loop
(t 0.004 apart) differ in ~7 % of pixels, so the comparison tells frames apart.
"""

from __future__ import annotations

import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np
import pytest

from core import disc
from tiler.animate.window import pan_transform, screen_to_disc

XVFB_SERVER = shutil.which("Xvfb")
needs_xvfb = pytest.mark.skipif(XVFB_SERVER is None, reason="Xvfb is not installed (.ci/run installs it)")
SIZE = 256


def xvfb(args: list[str], cwd: Path, timeout: float = 120, screen: str = "1280x1024x24") -> subprocess.CompletedProcess:
    """Run ``args`` on a fresh Xvfb display (GLX through Mesa), with no display of our own.

    Xvfb picks a free display number itself (``-displayfd``) and is waited for after the command.
    ``xvfb-run -a`` does neither: two runs at once (pytest-xdist workers) can both take :99, and a
    run right after another can find the last server still shutting down; either way the command
    started with no server ("Failed to open display"). Even so, one CI run saw a client fail to
    open the display its server had just announced (:0), so a command that fails so is run once
    more on another fresh server; a second such failure stands.
    """
    proc = _on_fresh_xvfb(args, cwd, timeout, screen)
    if proc.returncode != 0 and "Failed to open display" in proc.stderr:
        proc = _on_fresh_xvfb(args, cwd, timeout, screen)
    return proc


def _on_fresh_xvfb(args: list[str], cwd: Path, timeout: float, screen: str) -> subprocess.CompletedProcess:
    read_end, write_end = os.pipe()
    log = tempfile.TemporaryFile()  # the server's messages (a pipe nobody reads could fill and stall it)
    server = subprocess.Popen([XVFB_SERVER or "Xvfb", "-displayfd", str(write_end), "-screen", "0", screen, "-nolisten", "tcp"],
                              pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=log)
    os.close(write_end)
    try:
        with os.fdopen(read_end) as ready:
            # the number is written once the server accepts connections; nothing if it fails
            number = ready.readline().strip() if select.select([ready], [], [], 60)[0] else ""
        if not number.isdigit():
            server.kill()
            server.wait(timeout=10)
            log.seek(0)
            pytest.fail(f"Xvfb did not start: {log.read().decode(errors='replace')[-2000:]}")
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "XAUTHORITY")}
        env["DISPLAY"] = f":{number}"
        return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    finally:
        if server.poll() is None:
            server.terminate()
            server.wait(timeout=30)
        log.close()


def assert_same_image(a: np.ndarray, b: np.ndarray) -> None:
    assert a.shape == b.shape
    d = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
    assert not d.any(), f"{(d > 0).mean():.3%} of pixels differ, by up to {d.max()} levels"


def offscreen(scene, t: float, view) -> np.ndarray:
    from tiler import Renderer
    from tiler.animate.animation import Animation

    anim = Animation(scene, scene.size)
    with Renderer(scene.size, style=anim.style) as renderer:
        return renderer.frame(anim.motif(t), anim.tiles(view), view=view.matrix, style=anim.style)


# -- pure geometry of the controls ----------------------------------------------------------------


def test_pan_is_the_translation_along_the_geodesic_through_both_points():
    rng = np.random.default_rng(7)
    for _ in range(20):
        a, b = (complex(*rng.uniform(-0.6, 0.6, 2)) for _ in range(2))
        m = pan_transform(a, b)
        assert abs(disc.mobius(m, a) - b) < 1e-12
        d = disc.dist(a, b)
        mid = disc.geodesic(a, b, 0.5)
        moved = disc.mobius(m, mid)
        # The midpoint moves on along the same geodesic, by the same distance d.
        np.testing.assert_allclose(disc.dist(a, moved), 1.5 * d, rtol=1e-9)
        np.testing.assert_allclose(disc.dist(b, moved), 0.5 * d, rtol=1e-9)
        # A translation, not a rotation: |trace| > 2, and it is in SU(1,1).
        assert abs(np.trace(m).real) >= 2 - 1e-12
        np.testing.assert_allclose(abs(m[0, 0]) ** 2 - abs(m[0, 1]) ** 2, 1.0, rtol=1e-12)


def test_screen_to_disc_orientation():
    center, radius = (128.0, 128.0), 100.0
    assert screen_to_disc(128, 128, center, radius) == 0
    assert screen_to_disc(228, 128, center, radius) == 1  # right is +x
    assert screen_to_disc(128, 28, center, radius) == 1j  # up (smaller y) is +y


# -- the window under Xvfb ------------------------------------------------------------------------


@needs_xvfb
def test_window_screenshot_matches_offscreen_render(tmp_path):
    """`tiler window --frames 60 --screenshot` shows frame 59 of the same scene: same t, same camera."""
    import imageio.v3 as iio

    from tiler.animate.scene import load_scene

    scene_file = tmp_path / "s.toml"
    # A moving camera, so that the view path is checked as well as t.
    scene_file.write_text(
        textwrap.dedent(
            """
            [timeline]
            duration = 3.0
            fps = 30
            [[view]]
            at = 0.0
            center = [0.0, 0.0]
            [[view]]
            at = 1.0
            center = [0.3, -0.2]
            angle = 0.6
            """
        )
    )
    shot = tmp_path / "x.png"
    proc = xvfb(
        ["tiler", "window", "--scene", str(scene_file), "--size", f"{SIZE}x{SIZE}", "--frames", "60", "--screenshot", str(shot)],
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "drew 60 frames" in proc.stdout
    window = iio.imread(shot)
    scene = load_scene(scene_file).with_overrides(size=(SIZE, SIZE))
    from tiler.animate.animation import Animation

    tl = scene.timeline
    seconds = float(tl.frame_seconds(59))
    view = Animation(scene, scene.size).view(seconds)
    expected = offscreen(scene, float(tl.t_at(seconds)), view)
    assert_same_image(window, expected)
    # The comparison tells frames apart: the neighbouring frame 58 does not pass.
    seconds = float(tl.frame_seconds(58))
    neighbour = offscreen(scene, float(tl.t_at(seconds)), Animation(scene, scene.size).view(seconds))
    with pytest.raises(AssertionError):
        assert_same_image(window, neighbour)


DRIVER = r"""
import json, sys
from pathlib import Path
import glfw
import numpy as np
from tiler.animate.scene import Scene
from tiler.animate.window import _App

messages = []
app = _App(Scene(size=(SIZE, SIZE)), strict=False, fixed_step=True, out=messages.append)
app.open((SIZE, SIZE), vsync=False)
w = app.window
key = lambda k: app._on_key(w, k, 0, glfw.PRESS, 0)
out = {}

# p and q: ] and = go up, [ and - go down; a change that is not hyperbolic is refused.
key(glfw.KEY_RIGHT_BRACKET); out["p_up"] = app.scene.p
key(glfw.KEY_LEFT_BRACKET); key(glfw.KEY_LEFT_BRACKET); out["p_refused"] = app.scene.p
key(glfw.KEY_EQUAL); out["q_up"] = app.scene.q
key(glfw.KEY_MINUS); out["q_down"] = app.scene.q
key(glfw.KEY_2); out["method2"] = app.scene.method
key(glfw.KEY_1); out["method1"] = app.scene.method

# Stepping and pausing.
key(glfw.KEY_RIGHT); key(glfw.KEY_RIGHT); out["paused"] = app.paused; out["clock"] = app.clock
key(glfw.KEY_SPACE); out["resumed"] = not app.paused

# Drag: press at one point, move the real pointer, release.
radius, center = app._geometry()
from tiler.animate.window import screen_to_disc
glfw.set_cursor_pos(w, center[0], center[1])
glfw.poll_events()
z0 = screen_to_disc(*glfw.get_cursor_pos(w), center, radius)
app._on_button(w, glfw.MOUSE_BUTTON_LEFT, glfw.PRESS, 0)
glfw.set_cursor_pos(w, center[0] + 0.3 * radius, center[1] - 0.1 * radius)
glfw.poll_events()
app._on_cursor(w, *glfw.get_cursor_pos(w))
app._on_button(w, glfw.MOUSE_BUTTON_LEFT, glfw.RELEASE, 0)
z1 = screen_to_disc(*glfw.get_cursor_pos(w), center, radius)  # the X server rounds to whole pixels
out["drag"] = [[z0.real, z0.imag], [z1.real, z1.imag]]
out["view_after_drag"] = [[v.real, v.imag] for v in app.view().matrix.ravel()]
out["view_offset"] = list(app.view().offset)

# Draw the current state; keep the screen for the comparison; write scene, screenshot, recording.
app.draw()
np.save("drawn.npy", app.read_screen())
out["t"] = app.t
key(glfw.KEY_W); key(glfw.KEY_S)
key(glfw.KEY_R)
for _ in range(5):
    app.draw(); glfw.swap_buffers(w); app.advance(0.0)
key(glfw.KEY_R)
app.close()
out["messages"] = messages
print(json.dumps(out))
"""


@needs_xvfb
def test_window_controls(tmp_path):
    import imageio.v3 as iio

    from tiler.animate.scene import Scene, load_scene

    proc = xvfb([sys.executable, "-c", DRIVER.replace("SIZE", str(SIZE))], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["p_up"] == 8
    assert out["p_refused"] == 7  # {7,3} -> {6,3} would be Euclidean: refused, with a message
    assert any("{6,3} is not a hyperbolic tiling" in m for m in out["messages"])
    assert (out["q_up"], out["q_down"]) == (4, 3)
    assert (out["method2"], out["method1"]) == ("curvature", "angle")
    assert out["paused"] and out["resumed"]
    assert out["clock"] == pytest.approx(2 / 30)

    # The drag: the disc point under the pointer at the press is under it at the release.
    view = np.array([complex(*v) for v in out["view_after_drag"]]).reshape(2, 2)
    a, b = (complex(*z) for z in out["drag"])
    # Moved 0.3 R right and 0.1 R up (window y grows downwards), to the nearest pixel.
    assert abs(a) < 0.01 and abs(b - complex(0.3, 0.1)) < 0.01
    expected = pan_transform(a, b)
    # Equal up to a symmetry of the tiling absorbed by recentring: same picture, so compare the images.
    from tiler.group.view import View

    scene = Scene(size=(SIZE, SIZE))
    drawn = np.load(tmp_path / "drawn.npy")
    assert_same_image(drawn, offscreen(scene, out["t"], View(7, 3, expected)))

    # w wrote the scene as shown: loading it and rendering offscreen gives the same picture.
    (scene_file,) = tmp_path.glob("tiler-scene-*.toml")
    written = load_scene(scene_file)
    assert (written.p, written.q, written.method) == (7, 3, "angle")
    assert written.t == pytest.approx(out["t"], abs=1e-6)
    center, _ = written.view.pose(0.0)
    np.testing.assert_allclose(abs(disc.mobius(view, center)), 0.0, atol=1e-9)
    # s saved a screenshot, r recorded 5 frames.
    (shot,) = tmp_path.glob("tiler-screenshot-*.png")
    assert iio.imread(shot).shape == (SIZE, SIZE, 4)
    (video,) = tmp_path.glob("tiler-recording-*.mp4")
    assert iio.imread(video, plugin="pyav").shape == (5, SIZE, SIZE, 3)
    assert any("recording to" in m for m in out["messages"])


def test_no_display_is_one_line_and_exit_2(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run(
        ["tiler", "window", "--frames", "1"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tiler: error: no display"), proc.stderr


def test_screenshot_needs_frames_and_png(tmp_path):
    for args, match in (
        (["--screenshot", "x.png"], "--screenshot needs --frames"),
        (["--frames", "2", "--screenshot", "x.jpg"], "must be a .png"),
        (["--frames", "2", "--screenshot", "missing/x.png"], "does not exist"),
    ):
        proc = subprocess.run(["tiler", "window", *args], cwd=tmp_path, capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2, proc.stderr
        assert match in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr


TILING_DRIVER = r"""
import json
import glfw
import numpy as np
from tiler.animate.scene import Scene
from tiler.animate.window import _App

messages = []
app = _App(Scene(size=(SIZE, SIZE), symmetry="rotation"), strict=False, fixed_step=True, out=messages.append)
app.open((SIZE, SIZE), vsync=False)
w = app.window
key = lambda k, mods=0: app._on_key(w, k, 0, glfw.PRESS, mods)
out = {"cycle": [], "symmetry": []}
for _ in range(8):
    key(glfw.KEY_T)
    out["cycle"].append(app.scene.tiling)
    out["symmetry"].append(app.scene.symmetry)
key(glfw.KEY_T, glfw.MOD_SHIFT); out["back"] = app.scene.tiling
key(glfw.KEY_T); key(glfw.KEY_T)  # {7,3} -> t{7,3}
app.draw()
np.save("drawn.npy", app.read_screen())
out["t"] = app.t
key(glfw.KEY_RIGHT_BRACKET); out["p_up"] = [app.scene.p, app.scene.tiling]
app.close()
# a window opened on t{7,3} itself
fresh = _App(Scene(size=(SIZE, SIZE), tiling="t{7,3}"), strict=False, fixed_step=True, out=messages.append)
fresh.open((SIZE, SIZE), vsync=False)
fresh.draw()
np.save("fresh.npy", fresh.read_screen())
fresh.close()
print(json.dumps(out))
"""


@needs_xvfb
def test_window_t_cycles_the_wythoff_forms_of_the_same_pq(tmp_path):
    from tiler.animate.animation import Animation
    from tiler.animate.scene import Scene

    proc = xvfb([sys.executable, "-c", TILING_DRIVER.replace("SIZE", str(SIZE))], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    # regular -> truncated -> rectified -> bitruncated (t{q,p}) -> dual regular -> rr -> tr -> snub -> regular
    assert out["cycle"] == ["t{7,3}", "r{7,3}", "t{3,7}", "{3,7}", "rr{7,3}", "tr{7,3}", "sr{7,3}", ""]
    # a uniform tiling draws one motif per face; back at the regular tiling the symmetry mode returns
    assert out["symmetry"] == ["tile"] * 7 + ["rotation"]
    assert out["back"] == "sr{7,3}"
    assert out["p_up"] == [8, "t{8,3}"]
    # the window shows t{7,3} exactly as a window opened on it, and as the offscreen renderer draws
    # it (up to a pixel's rounding: GLX and EGL differ there in one anti-aliased pixel of this tiling)
    drawn = np.load(tmp_path / "drawn.npy")
    assert_same_image(drawn, np.load(tmp_path / "fresh.npy"))
    scene = Scene(size=(SIZE, SIZE), tiling="t{7,3}")
    view = Animation(scene, scene.size).view(0.0)
    d = np.abs(drawn.astype(int) - offscreen(scene, out["t"], view).astype(int)).max(axis=2)
    assert (d > 0).mean() < 1e-4 and d.max() <= 1

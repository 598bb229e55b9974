"""The realtime window: the tiling animating, panned with the mouse, driven from the keyboard.

A glfw window with an OpenGL 3.3 core context (vsync on, resizable; the renderer draws at the
framebuffer's size, which is larger than the window's on HiDPI screens). Dragging pans the
plane by the hyperbolic translation that keeps the point under the pointer under the pointer
(as HyperRogue does): for a drag from a to b that is the translation along the geodesic
through a and b taking a to b, ``T_a ∘ T_w ∘ T_a⁻¹`` with ``w = T_a⁻¹(b)``.

With ``frames=N`` the window advances the clock by the timeline's fixed step (1/fps) per frame
instead of by wall-clock time, draws N frames, saves a screenshot and closes: the last frame
is then frame N − 1 of ``tiler render`` of the same scene (same t, same view), which is what the
tests compare. Vsync is off in that mode so that frame times measure the work.
"""

from __future__ import annotations

import statistics
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from core import disc
from tiler.animate.scene import Scene, save_scene
from tiler.animate.camera import Keyframe, ViewPath, view_parameters
from tiler.defaults import STILL_SIZE

__all__ = ["CONTROLS", "WindowStats", "run_window", "pan_transform", "screen_to_disc"]

#: The window's controls, printed on start and by ``h``.
CONTROLS = """\
tiler window controls:
  drag            pan the plane (the point under the pointer follows it)
  scroll          scrub t (pauses)
  ctrl + scroll   zoom (half-plane, band, gans, azimuthal)
  m / M           next / previous projection model (a smooth transition)
  space           pause / resume
  left / right    step one frame back / forward (pauses)
  1 / 2           blend by angles (Algorithm 1) / by curvature (Algorithm 2)
  [ / ]           p - 1 / p + 1
  - / =           q - 1 / q + 1
  c               next colouring (proper, kind, ring, copy, mirror: those the symmetry mode has)
  t / T           next / previous uniform tiling of the {p,q}: {p,q}, t, r, 2t, {q,p}, rr, tr, sr
  s               save a screenshot (PNG)
  r               start / stop recording an MP4 (one frame per 1/fps of the timeline)
  w               write the current scene to a .toml file
  h               show these controls
  esc             quit"""


#: Seconds a change of model (m / M) takes.
MODEL_TRANSITION = 0.6


def screen_to_disc(x: float, y: float, center: tuple[float, float], radius: float) -> complex:
    """A point of the window (pixels, y down) as a point of the disc (y up)."""
    return complex((x - center[0]) / radius, -(y - center[1]) / radius)


def pan_transform(a: complex, b: complex) -> np.ndarray:
    """The hyperbolic translation along the geodesic through a and b that takes a to b."""
    ta = disc.translation(a)
    w = complex(disc.mobius(disc.inverse(ta), b))
    return disc.compose(ta, disc.compose(disc.translation(w), disc.inverse(ta)))


@dataclass
class WindowStats:
    """What a window run drew: frame count, frame times (seconds) and where files went."""

    frames: int = 0
    frame_times: list[float] = field(default_factory=list)
    size: tuple[int, int] = (0, 0)
    framebuffer_size: tuple[int, int] = (0, 0)
    screenshot: Path | None = None
    failures: int = 0

    @property
    def median_ms(self) -> float:
        times = self.frame_times[2:] or self.frame_times  # the first frames compile shaders
        return 1000.0 * statistics.median(times) if times else float("nan")


def _stamp() -> str:
    return time.strftime("%Y%m%d-%H%M%S")


class _App:
    def __init__(self, scene: Scene, *, strict: bool, fixed_step: bool, out: Callable[[str], None]) -> None:
        from tiler.animate.extras import require

        glfw = require("glfw", "the window", "window")

        self.glfw = glfw
        self.scene = scene
        self.strict = strict
        self.fixed_step = fixed_step
        self.say = out
        self.paused = False
        self.clock = 0.0  # seconds on the timeline
        self.frame_index = 0
        self.pan = np.eye(2, dtype=np.complex128)  # drags, when the scene's camera path moves
        self.camera = None  # the View, when the scene's camera is still
        self.drag_from: complex | None = None
        self.recorder = None
        self.record_path: Path | None = None
        self.pending_screenshot: Path | None = None  # taken by the next draw()
        self.anim = None
        self.failures = 0
        self._title_at = 0.0
        self._last_ms = 0.0
        self.model_name: str | None = None  # chosen with m / M (else the scene's model path)
        self.zoom = 1.0  # ctrl + scroll, times the scene's zoom
        self.model_from: Any = None  # the picture a model change started from
        self.model_progress = 1.0  # of that transition, 0 -> 1 over MODEL_TRANSITION seconds
        self._regular_symmetry: str | None = None  # the regular {p,q}'s symmetry mode, while t shows another form

    # -- set-up ---------------------------------------------------------------------------------

    def open(self, size: tuple[int, int], vsync: bool) -> None:
        glfw = self.glfw
        glfw.ERROR_REPORTING = "ignore"  # failures are reported below as one line each
        if not glfw.init():
            raise RuntimeError(_no_display_message(_glfw_error(glfw)))
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.RESIZABLE, True)
        glfw.window_hint(glfw.SCALE_TO_MONITOR, True)
        glfw.window_hint(glfw.DOUBLEBUFFER, True)
        self.window = glfw.create_window(size[0], size[1], "tiler", None, None)
        if not self.window:
            reason = _glfw_error(glfw)
            glfw.terminate()
            raise RuntimeError(f"cannot open an OpenGL 3.3 core window ({reason or 'glfw.create_window failed'})")
        glfw.make_context_current(self.window)
        glfw.swap_interval(1 if vsync else 0)
        import moderngl

        self.ctx = moderngl.create_context(require=330)
        from tiler.render.renderer import Renderer

        self.fb_size = tuple(glfw.get_framebuffer_size(self.window))
        self.renderer = Renderer(self.fb_size, ctx=self.ctx, framebuffer=self.ctx.screen)
        glfw.set_framebuffer_size_callback(self.window, self._on_resize)
        glfw.set_key_callback(self.window, self._on_key)
        glfw.set_mouse_button_callback(self.window, self._on_button)
        glfw.set_cursor_pos_callback(self.window, self._on_cursor)
        glfw.set_scroll_callback(self.window, self._on_scroll)
        self._rebuild()

    def close(self) -> None:
        if self.recorder is not None:
            self._stop_recording()
        try:
            self.renderer.release()
        except Exception:
            pass
        self.glfw.destroy_window(self.window)
        self.glfw.terminate()

    def _rebuild(self) -> None:
        """New motif pair, blend track and tiles after a change of p, q or method."""
        from tiler.animate.animation import Animation

        def warn(msg: str) -> None:
            self.failures += 1
            if self.failures <= 5:
                self.say(f"tiler: warning: {msg}")

        self.anim = Animation(self.scene, self.fb_size, strict=self.strict, warn=warn)
        self.renderer.style = self.anim.style or self.renderer.style
        if self.scene.view.is_static:
            # A still camera: one View that drags compose onto, recentred so it never drifts.
            from tiler.group.view import View

            start = self.scene.view.at(0.0) if self.camera is None else self.camera.matrix
            self.camera = View(self.scene.p, self.scene.q, start)

    # -- state ----------------------------------------------------------------------------------

    @property
    def t(self) -> float:
        return float(self.scene.timeline.t_at(self.clock))

    def view(self) -> Any:
        """The camera now, a recentred :class:`tiler.group.view.View` (draw with its ``matrix``)."""
        if self.camera is not None:
            return self.camera
        return self.anim.view(self.clock, pan=self.pan)

    def model(self) -> Any:
        """The projection model now: the scene's (or the one chosen with m / M), mid-transition
        after a change, with the window's zoom."""
        from tiler.animate.projection import transition

        base = self.anim.model(self.clock)
        if self.model_name is not None:
            base = replace(base, name=self.model_name, to=None, mix=0.0, tilt=None)
        m = base.with_window(zoom=base.zoom * (self.zoom if base.unbounded else 1.0))
        if m.to is not None:
            m = replace(m, to=m.to.with_window(zoom=m.to.zoom * (self.zoom if m.to.unbounded else 1.0)))
        if self.model_from is not None and self.model_progress < 1.0:
            start = self.model_from if self.model_from.to is None else self.model_from.to
            return transition(start, m if m.to is None else m.to, self.model_progress)
        return m

    def cycle_model(self, step: int) -> None:
        """Switch to the next (1) or previous (-1) model, blending from the current picture."""
        from tiler.render.models import cycle

        current = self.model()
        self.model_from = current
        self.model_progress = 0.0
        self.model_name = cycle(current, step).name
        self.say(f"tiler: model {self.model_name}")

    def _geometry(self) -> tuple[float, tuple[float, float]]:
        """Disc radius and centre in window coordinates (the cursor's), not framebuffer pixels."""
        radius, center = self.renderer.geometry(self.anim.style)
        win = self.glfw.get_window_size(self.window)
        sx = win[0] / self.fb_size[0] if self.fb_size[0] else 1.0
        sy = win[1] / self.fb_size[1] if self.fb_size[1] else 1.0
        return radius * sx, (center[0] * sx, center[1] * sy)

    # -- one frame ------------------------------------------------------------------------------

    def draw(self) -> None:
        view = self.view()
        tiles = self.anim.tiles(view)
        motif = self.anim.motif(self.t) if self.anim.ripple is None else self.anim.picture(self.clock, tiles, view.matrix)
        self.renderer.draw(motif, tiles, view=view.matrix, style=self.anim.style, framebuffer=self.ctx.screen,
                           model=self.model())
        if self.recorder is not None:
            w, h = self.recorder.size
            self.recorder.write(self.read_screen()[:h, :w])
        if self.pending_screenshot is not None:
            # Read the back buffer now: after the swap its content is undefined.
            path, self.pending_screenshot = self.pending_screenshot, None
            self.say(f"tiler: wrote {self.screenshot(path)}")

    def read_screen(self) -> np.ndarray:
        """The back buffer (what was just drawn), top row first, RGBA."""
        w, h = self.fb_size
        data = self.ctx.screen.read(viewport=(0, 0, w, h), components=4, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(h, w, 4)[::-1].copy()

    def advance(self, dt: float) -> None:
        if self.model_progress < 1.0:
            step = 1.0 / self.scene.timeline.fps if (self.fixed_step or self.recorder is not None) else dt
            self.model_progress = min(1.0, self.model_progress + step / MODEL_TRANSITION)
        if self.paused:
            return
        tl = self.scene.timeline
        if self.fixed_step or self.recorder is not None:
            self.frame_index += 1
            self.clock = float(tl.frame_seconds(self.frame_index))
        else:
            self.clock += dt
            if tl.mode == "once" and self.clock > tl.duration + 1.0:
                self.clock = 0.0  # live, a 0 -> 1 timeline starts over after a second at the end

    def update_title(self, frame_ms: float, force: bool = False) -> None:
        now = time.perf_counter()
        self._last_ms = frame_ms
        if not force and now - self._title_at < 0.25:
            return
        self._title_at = now
        s = self.scene
        flags = (" paused" if self.paused else "") + (" REC" if self.recorder is not None else "")
        self.glfw.set_window_title(
            self.window,
            f"tiler {{{s.p},{s.q}}} {s.method} t={self.t:.3f}{flags} — {frame_ms:.1f} ms/frame (h: help)",
        )

    # -- input ----------------------------------------------------------------------------------

    def _on_resize(self, window: Any, width: int, height: int) -> None:
        if width > 0 and height > 0:
            if self.recorder is not None and (width, height) != self.fb_size:
                self.say("tiler: window resized, recording stopped (a video keeps one size)")
                self._stop_recording()
            self.fb_size = (width, height)
            self.renderer.resize(self.fb_size)
            if self.anim is not None:
                self.anim.size = self.fb_size

    def _on_button(self, window: Any, button: int, action: int, mods: int) -> None:
        glfw = self.glfw
        if button != glfw.MOUSE_BUTTON_LEFT:
            return
        if action == glfw.PRESS:
            self.drag_from = self._pointer()
        elif action == glfw.RELEASE:
            self.drag_from = None

    def _pointer(self) -> complex | None:
        x, y = self.glfw.get_cursor_pos(self.window)
        radius, center = self._geometry()
        z = screen_to_disc(x, y, center, radius)
        model = self.model()
        if not model.is_disc:
            from tiler.render.models import to_disc

            z = complex(to_disc(z, model))
            if not np.isfinite(z):
                return None
        return z if abs(z) < 0.995 else None

    def _on_cursor(self, window: Any, x: float, y: float) -> None:
        if self.drag_from is None:
            return
        z = self._pointer()
        if z is None:
            return
        self.pan_by(self.drag_from, z)
        self.drag_from = z

    def pan_by(self, a: complex, b: complex) -> None:
        """Pan so that the disc point shown at a is shown at b."""
        if self.camera is not None:
            self.camera.compose(pan_transform(a, b))
        else:
            self.pan = disc.renormalize(disc.compose(pan_transform(a, b), self.pan))

    def _on_scroll(self, window: Any, dx: float, dy: float) -> None:
        glfw = self.glfw
        ctrl = glfw.get_key(window, glfw.KEY_LEFT_CONTROL) == glfw.PRESS or glfw.get_key(window, glfw.KEY_RIGHT_CONTROL) == glfw.PRESS
        if ctrl:
            self.zoom_by(dy)
            return
        self.paused = True
        self.clock += dy * 2.0 / self.scene.timeline.fps
        self.update_title(self._last_ms, force=True)

    def zoom_by(self, clicks: float) -> None:
        """Zoom the screen window of an unbounded model (1.25× per scroll click); others ignore it."""
        if self.model().unbounded:
            self.zoom = float(np.clip(self.zoom * 1.25 ** clicks, 1e-3, 1e3))

    def _on_key(self, window: Any, key: int, scancode: int, action: int, mods: int) -> None:
        glfw = self.glfw
        if action not in (glfw.PRESS, glfw.REPEAT):
            return
        step = 1.0 / self.scene.timeline.fps
        if key == glfw.KEY_ESCAPE:
            glfw.set_window_should_close(window, True)
        elif key == glfw.KEY_H:
            self.say(CONTROLS)
        elif key == glfw.KEY_SPACE and action == glfw.PRESS:
            self.paused = not self.paused
        elif key == glfw.KEY_RIGHT:
            self.paused = True
            self.clock += step
        elif key == glfw.KEY_LEFT:
            self.paused = True
            self.clock -= step
        elif key in (glfw.KEY_1, glfw.KEY_2) and action == glfw.PRESS:
            self.change(method="angle" if key == glfw.KEY_1 else "curvature")
        elif key == glfw.KEY_LEFT_BRACKET:
            self.change(p=self.scene.p - 1)
        elif key == glfw.KEY_RIGHT_BRACKET:
            self.change(p=self.scene.p + 1)
        elif key == glfw.KEY_MINUS:
            self.change(q=self.scene.q - 1)
        elif key == glfw.KEY_EQUAL:
            self.change(q=self.scene.q + 1)
        elif key == glfw.KEY_S and action == glfw.PRESS:
            self.pending_screenshot = Path(f"tiler-screenshot-{_stamp()}.png")
        elif key == glfw.KEY_R and action == glfw.PRESS:
            if self.recorder is None:
                self._start_recording()
            else:
                self._stop_recording()
        elif key == glfw.KEY_M and action == glfw.PRESS:
            self.cycle_model(-1 if mods & glfw.MOD_SHIFT else 1)
        elif key == glfw.KEY_C and action == glfw.PRESS:
            self.cycle_coloring()
        elif key == glfw.KEY_T and action == glfw.PRESS:
            self.cycle_tiling(-1 if mods & glfw.MOD_SHIFT else 1)
        elif key == glfw.KEY_W and action == glfw.PRESS:
            self.say(f"tiler: wrote {self.write_scene(Path(f'tiler-scene-{_stamp()}.toml'))}")
        self.update_title(self._last_ms, force=True)

    def cycle_coloring(self) -> None:
        """Switch to the next colouring the scene's symmetry mode (or uniform tiling) has; the motif,
        its blend and the camera stay."""
        from tiler.group.colorings import colorings_for

        names = colorings_for(self.scene.symmetry, uniform=bool(self.scene.tiling))
        current = self.scene.coloring
        name = names[(names.index(current) + 1) % len(names)] if current in names else names[0]
        self.scene = replace(self.scene, coloring=name)
        self.anim.recolor(self.scene)
        from tiler.render.style import Style

        self.renderer.style = self.anim.style or Style()  # (ring's colormap must not outlive it)
        self.say(f"tiler: coloring {name}")

    def cycle_tiling(self, step: int) -> None:
        """Step the tiling's Wythoff form (:data:`tiler.group.wythoff.CYCLE`) with the same {p,q}.

        The motif stays on every kind if it was ('all'), else moves to the new tiling's first kind;
        [faces.KIND] pairs are kept for the kinds the new tiling has; the regular {p,q} gets its
        symmetry mode back (a uniform tiling draws one motif per face)."""
        from tiler.group.wythoff import parse_tiling, step_form, tiling

        s = self.scene
        name = step_form(s.tiling, s.p, s.q, step)
        regular = parse_tiling(name) == ("", s.p, s.q, False)
        options: dict[str, Any] = {"tiling": "" if regular else name}
        kinds = [] if regular else [k.name for k in tiling(name, radius=0).kinds]
        if s.motif_on != "all":
            options["motif_on"] = ""
        options["faces"] = {k: v for k, v in s.faces.items() if k in kinds}
        if regular:
            options["symmetry"] = self._regular_symmetry or s.symmetry
        elif not s.tiling:
            self._regular_symmetry = s.symmetry
            options["symmetry"] = "tile"
        self.change(**options)
        self.say(f"tiler: tiling {name}")

    def change(self, **options: Any) -> None:
        """Switch p, q or the method; a change that would not make a hyperbolic tiling is refused.

        With a uniform tiling shown, p and q change its {p,q} and keep its form."""
        if ("p" in options or "q" in options) and self.scene.tiling and "tiling" not in options:
            from tiler.group.wythoff import with_pq

            s = self.scene
            options["tiling"] = with_pq(s.tiling, s.p, s.q, options.get("p", s.p), options.get("q", s.q))
            if self.scene.motif_on != "all":
                options["motif_on"] = ""
            options["faces"] = {}
        try:
            scene = replace(self.scene, **options)
        except ValueError as exc:
            self.say(f"tiler: {exc}")
            return
        old = self.scene
        self.scene = scene
        try:
            self._rebuild()
        except (ValueError, RuntimeError) as exc:
            self.say(f"tiler: cannot switch: {exc}")
            self.scene = old
            self._rebuild()

    # -- files ----------------------------------------------------------------------------------

    def screenshot(self, path: Path) -> Path:
        from tiler.animate.export import save_png

        return save_png(self.read_screen(), path)

    def current_scene(self) -> Scene:
        """The scene as shown now: the current view becomes the only keyframe, t the still's t."""
        center, angle = view_parameters(self.view().matrix)
        view = ViewPath((Keyframe(0.0, center, angle),))
        scene = replace(self.scene, t=round(self.t, 6), view=view)
        if self.model_name is not None or self.zoom != 1.0:
            m = self.model()
            m = m.to if (m.to is not None and m.mix >= 0.5) else m
            scene = replace(scene, model=m.name, zoom=m.zoom, pan=(m.pan.real, m.pan.imag))
        return scene

    def write_scene(self, path: Path) -> Path:
        return save_scene(self.current_scene(), path)

    def _start_recording(self) -> None:
        from tiler.animate.video import VideoWriter

        w, h = self.fb_size
        size = (w - w % 2, h - h % 2)
        self.record_path = Path(f"tiler-recording-{_stamp()}.mp4")
        self.recorder = VideoWriter(self.record_path, size, self.scene.timeline.fps)
        self.frame_index = int(round(self.clock * self.scene.timeline.fps))
        self.say(f"tiler: recording to {self.record_path} (r stops)")

    def _stop_recording(self) -> None:
        recorder, self.recorder = self.recorder, None
        try:
            path = recorder.close()
            self.say(f"tiler: wrote {path} ({recorder.frames_written} frames)")
        except (OSError, ValueError, RuntimeError) as exc:
            self.say(f"tiler: recording failed: {exc}")


def _glfw_error(glfw: Any) -> str:
    code, text = glfw.get_error()
    if not code:
        return ""
    return text.decode(errors="replace") if isinstance(text, bytes) else str(text)


def _no_display_message(reason: str = "") -> str:
    import os

    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY") and sys.platform.startswith("linux"):
        return "no display (DISPLAY is unset): run it under 'xvfb-run -s \"-screen 0 1280x1024x24\" tiler window ...', or use 'tiler render'"
    return f"cannot open a window: {reason or 'glfw could not initialise'}"


def run_window(
    scene: Scene,
    *,
    frames: int | None = None,
    screenshot: str | Path | None = None,
    strict: bool = False,
    out: Callable[[str], None] | None = None,
) -> WindowStats:
    """Open the window and run the animation until esc (or for ``frames`` frames).

    Parameters
    ----------
    scene : Scene
        What to show; ``scene.size`` is the window size (default 1024×1024).
    frames : int, optional
        Draw exactly this many frames, advancing t by the timeline's fixed step, then close.
    screenshot : path, optional
        With ``frames``: save the last frame here (PNG).
    strict : bool
        Stop with an error naming t at a frame that cannot be closed.
    out : callable, optional
        Where messages go (default: print to stdout).
    """
    if screenshot is not None and frames is None:
        raise ValueError("--screenshot needs --frames N (the screenshot is of the last of N frames)")
    if frames is not None and frames < 1:
        raise ValueError(f"--frames must be at least 1, got {frames}")
    if screenshot is not None:
        from tiler.paths import check_output_file

        if Path(screenshot).suffix.lower() != ".png":
            raise ValueError(f"--screenshot must be a .png file, got {str(screenshot)!r}")
        check_output_file(screenshot, (".png",), what="--screenshot")
    say = out or (lambda msg: print(msg, flush=True))
    size = scene.size or STILL_SIZE
    app = _App(scene, strict=strict, fixed_step=frames is not None, out=say)
    stats = WindowStats(size=size)
    if frames is None:
        say(CONTROLS)
    app.open(size, vsync=frames is None)
    glfw = app.glfw
    try:
        stats.framebuffer_size = app.fb_size
        last = time.perf_counter()
        while not glfw.window_should_close(app.window):
            app.draw()
            if frames is not None and stats.frames == frames - 1 and screenshot is not None:
                stats.screenshot = app.screenshot(Path(screenshot))
            glfw.swap_buffers(app.window)
            glfw.poll_events()
            now = time.perf_counter()
            dt, last = now - last, now
            stats.frame_times.append(dt)
            stats.frames += 1
            app.update_title(1000.0 * dt)
            if frames is not None and stats.frames >= frames:
                break
            app.advance(dt)
        stats.failures = app.failures
    finally:
        app.close()
    return stats

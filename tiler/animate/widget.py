"""A live notebook widget: the scene's frame with a t slider, play/pause and drag to pan.

The frame is rendered on the kernel side by the offscreen renderer (EGL) and streamed to the
browser by jupyter_rfb's remote frame buffer (the widget vispy and pygfx use); pointer events
come back to :meth:`LiveView.handle_event`. :class:`LiveView` holds the state and draws frames
without any widget library, so it can be driven (and tested) directly; :func:`widget` wraps it
in the ipywidgets controls. The packages come with ``pip install 'hyperblend-tiler[notebook]'``.

Controls: the ``t`` slider sets the blend parameter; the play button runs the scene's timeline
(its loop mode, easing and frame rate) by setting that slider; dragging pans the plane so that
the point under the pointer follows it, as in the window (in every projection model);
dropdowns choose ``p``, ``q``, the uniform tiling of that {p,q} (Wythoff's forms and their
duals), the symmetry, the method (Algorithm 1 or 2) and the projection model.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core import disc
from tiler.animate.animation import Animation, as_scene
from tiler.animate.scene import Scene
from tiler.animate.window import pan_transform, screen_to_disc
from tiler.defaults import METHODS, SYMMETRIES
from tiler.render.models import MODEL_NAMES
from tiler.group.colorings import COLORINGS

__all__ = ["WIDGET_SIZE", "LiveView", "widget"]

#: Frame size of the widget when the scene sets none.
WIDGET_SIZE = (512, 512)


class LiveView:
    """The widget's state and frames: a scene at a blend parameter ``t``, panned by drags.

    Parameters
    ----------
    scene : Scene, .toml path, mapping or None (defaults)
    size : (int, int), optional
        Frame size in pixels (default: the scene's size, else 512×512).
    """

    def __init__(self, scene: Scene | str | os.PathLike | Mapping[str, Any] | None = None, *,
                 size: tuple[int, int] | None = None) -> None:
        from tiler.group.view import View

        self.scene = as_scene(scene)
        self.size = tuple(int(v) for v in (size or self.scene.size or WIDGET_SIZE))
        self.t = float(self.scene.t)
        self.anim = Animation(self.scene, self.size)
        self.camera = View(self.anim.p, self.anim.q, self.scene.view.at(0.0))
        self._drag_from: complex | None = None
        self.frames = 0

    def frame(self) -> NDArray[np.uint8]:
        """The current frame, (h, w, 4) uint8 (h, w = size reversed)."""
        from tiler.animate.notebook import draw

        self.frames += 1
        tiles = self.anim.tiles(self.camera)
        return draw(self.size, self.anim.still(self.t, tiles, self.camera.matrix), tiles, view=self.camera.matrix,
                    style=self.anim.style, model=self.anim.model(0.0))

    def _disc_point(self, x: float, y: float) -> complex | None:
        from tiler.render.lod import disc_geometry
        from tiler.render.style import Style

        radius, center = disc_geometry(self.size, (self.anim.style or Style()).margin_px)
        z = screen_to_disc(x, y, center, radius)
        model = self.anim.model(0.0)
        if not model.is_disc:
            from tiler.render.models import to_disc

            z = complex(to_disc(z, model))
            if not np.isfinite(z):
                return None
        return z if abs(z) < 0.995 else None

    def change(self, **options: Any) -> None:
        """Change scene keys (``p``, ``q``, ``tiling``, ``model``, ``symmetry``, ``method``,
        ``source``, ...): a new motif pair and blend track; a new {p,q} starts from the scene's
        own view. Under a uniform tiling a new ``p`` or ``q`` keeps its Wythoff form (``t{7,3}``
        with p = 5 is ``t{5,3}``). A value the scene refuses (e.g. a {p,q} that is not
        hyperbolic) raises ValueError and changes nothing."""
        from tiler.group.view import View

        if self.scene.tiling and ("p" in options or "q" in options) and "tiling" not in options:
            from tiler.group.wythoff import with_pq

            s = self.scene
            options["tiling"] = with_pq(s.tiling, s.p, s.q, options.get("p", s.p), options.get("q", s.q))
        scene = self.scene.with_overrides(**options)
        anim = Animation(scene, self.size)
        if (anim.p, anim.q) != (self.anim.p, self.anim.q):
            self.camera = View(anim.p, anim.q, scene.view.at(0.0))
        self.scene, self.anim = scene, anim

    def pan_by(self, a: complex, b: complex) -> None:
        """Pan so that the disc point shown at ``a`` is shown at ``b``."""
        self.camera.compose(disc.renormalize(pan_transform(a, b)))

    def handle_event(self, event: Mapping[str, Any]) -> bool:
        """Apply a jupyter_rfb event (``pointer_down`` / ``pointer_move`` / ``pointer_up`` /
        ``resize``, coordinates in frame pixels); True when the frame changed."""
        kind = event.get("type", event.get("event_type"))
        if kind == "resize":
            ratio = float(event.get("ratio", event.get("pixel_ratio", 1.0)) or 1.0)
            size = (max(16, round(event["width"] * ratio)), max(16, round(event["height"] * ratio)))
            if size != self.size:
                self.size = size
                self.anim.size = size
                return True
            return False
        if kind in ("pointer_down", "pointer_move", "pointer_up"):
            ratio = float(event.get("ratio", event.get("pixel_ratio", 1.0)) or 1.0)
            z = self._disc_point(event["x"] * ratio, event["y"] * ratio)
            if kind == "pointer_down":
                self._drag_from = z
            elif kind == "pointer_up":
                self._drag_from = None
            elif self._drag_from is not None and z is not None:
                self.pan_by(self._drag_from, z)
                self._drag_from = z
                return True
        return False


def widget(scene: Scene | str | os.PathLike | Mapping[str, Any] | None = None, *,
           size: tuple[int, int] | None = None) -> Any:
    """The live widget (an ipywidgets ``VBox``: the frame; play button and t slider; the tiling).

    ``.canvas`` is the frame (a jupyter_rfb ``RemoteFrameBuffer``) with ``.live`` its
    :class:`LiveView`; ``.t_slider`` and ``.play`` are the timeline's controls, ``.choices`` the
    dropdowns of ``p``, ``q``, ``symmetry`` and ``method`` (a refused choice is undone and
    reported in ``.message``).

    Raises
    ------
    tiler.animate.extras.MissingExtra
        (an ImportError) One line naming the ``[notebook]`` extra when jupyter_rfb or ipywidgets is missing.
    """
    from tiler.animate.extras import require

    rfb = require("jupyter_rfb", "the notebook widget", "notebook")
    ipw = require("ipywidgets", "the notebook widget", "notebook")
    live = LiveView(scene, size=size)

    class Canvas(rfb.RemoteFrameBuffer):
        def get_frame(self) -> NDArray[np.uint8]:
            return live.frame()[:, :, :3]

        def handle_event(self, event: dict) -> None:
            if live.handle_event(event):
                self.request_draw()

    w, h = live.size
    canvas = Canvas(css_width=f"{w}px", css_height=f"{h}px", resizable=False, cursor="grab")
    canvas.live = live
    timeline = live.scene.timeline
    ts = timeline.frame_t()
    t_slider = ipw.FloatSlider(value=live.t, min=0.0, max=1.0, step=0.001, description="t", readout_format=".3f",
                               continuous_update=True)
    play = ipw.Play(value=0, min=0, max=len(ts) - 1, step=1, interval=max(1, round(1000 / timeline.fps)),
                    description="play")

    def on_t(change: dict) -> None:
        live.t = float(change["new"])
        canvas.request_draw()

    def on_frame(change: dict) -> None:
        t_slider.value = float(ts[int(change["new"]) % len(ts)])

    t_slider.observe(on_t, names="value")
    play.observe(on_frame, names="value")
    message = ipw.Label("")
    # labels as wide as their text, boxes as wide as their values (a fixed width hid p's and q's value)
    fit = {"style": {"description_width": "initial"}, "layout": {"width": "max-content"}}
    choices = {
        "p": ipw.Dropdown(options=list(range(3, 13)), value=live.scene.p, description="p", **fit),
        "q": ipw.Dropdown(options=list(range(3, 13)), value=live.scene.q, description="q", **fit),
        "tiling": ipw.Dropdown(options=_tiling_options(live), value=live.scene.tiling, description="tiling", **fit),
        "symmetry": ipw.Dropdown(options=list(SYMMETRIES), value=live.scene.symmetry, description="symmetry", **fit),
        "method": ipw.Dropdown(options=list(METHODS), value=live.scene.method, description="method", **fit),
        "model": ipw.Dropdown(options=list(MODEL_NAMES), value=live.anim.model(0.0).name, description="model", **fit),
        "coloring": ipw.Dropdown(options=list(COLORINGS), value=live.scene.coloring, description="coloring", **fit),
    }

    def on_choice(change: dict) -> None:
        key = next(k for k, w in choices.items() if w is change["owner"])
        if getattr(live.scene, key) == change["new"]:
            return  # the undo of a refused choice
        try:
            live.change(**{key: change["new"]})
        except ValueError as exc:
            message.value = str(exc)
            change["owner"].value = change["old"]  # undo: the scene keeps its value
            return
        message.value = ""
        if key in ("p", "q", "tiling"):  # the tilings offered are those of the {p,q} now shown
            tiling = choices["tiling"]
            tiling.unobserve(on_choice, names="value")
            tiling.options, tiling.value = _tiling_options(live), live.scene.tiling
            tiling.observe(on_choice, names="value")
        canvas.request_draw()

    for w in choices.values():
        w.observe(on_choice, names="value")
    box = ipw.VBox([canvas, ipw.HBox([play, t_slider]), ipw.HBox(list(choices.values()), layout={"flex_flow": "row wrap"}), message])
    box.canvas, box.live, box.t_slider, box.play, box.choices, box.message = canvas, live, t_slider, play, choices, message
    return box


def _tiling_options(live: LiveView) -> list[tuple[str, str]]:
    """The tiling dropdown's (label, scene value) pairs: the regular {p,q} of the frame, then
    every uniform tiling of that {p,q} and their duals."""
    from tiler.group.wythoff import tiling_names

    p, q = live.anim.p, live.anim.q
    options = [(f"{{{p},{q}}} (regular)", "")]
    options += [(name, name) for name, _ in tiling_names(p, q) if name != f"{{{p},{q}}}"]
    if live.scene.tiling and live.scene.tiling not in [v for _, v in options]:
        options.append((live.scene.tiling, live.scene.tiling))  # as the scene spells it
    return options

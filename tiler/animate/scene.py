"""Scene files: every option of a still, a video or the window in one TOML file.

A scene names the two motifs and how they are blended (``source``, ``target``, ``n``,
``method``), the tiling (``p``, ``q``, ``symmetry``), the image ``size``, the still's ``t``, the
renderer's ``[style]``, the ``[timeline]`` and the camera's ``[[view]]`` keyframes::

    source = "bat"            # a built-in shape name or an SVG file (relative to this file)
    target = "butterfly"
    n = 256
    method = "angle"          # or "curvature"
    p = 7
    q = 3
    symmetry = "tile"         # or "rotation", "kaleidoscope"
    coloring = "proper"       # or "kind", "ring", "copy", "mirror" (tiler.group.colorings)
    size = "1280x720"
    t = 0.5                   # the still's blend parameter

    [timeline]
    duration = 4.0            # seconds per loop
    fps = 30
    mode = "pingpong"         # 0 -> 1 -> 0; or "once"
    easing = "smoothstep"     # or "linear"
    hold = 0.5                # seconds held at each end (default: 0.5, at most duration/8)

    [style]                   # passed to tiler.Style (palette = "viridis": a named palette or colormap)

    [[view]]                  # camera keyframes over the loop
    at = 0.0                  # fraction of the loop
    center = [0.0, 0.0]       # the disc point shown at the image centre
    angle = 0.0               # rotation, radians

    model = "disc"            # projection model, or [[model]] keyframes (tiler.animate.projection)
    zoom = 1.0                # the model's screen window: scale and the point at the centre
    pan = [0.0, 0.0]

Version 2 (``version = 2`` at the top; files without a version are version 1 and load as
before) adds sequences, blending to infinity and unequal networks
(:mod:`tiler.animate.sequence`)::

    version = 2
    pairing = "order"         # or "nearest": how the curves of two networks are paired
    align = "features"        # corners map to corners (core.align); or "shift": one cyclic shift.
                              # Unset: features for source -> target, shift for [[motif]] sequences,
                              # cycles and blending to infinity (tiler.animate.sequence)
    direction = 0.0           # degrees: where target = "infinity" (or a motif "infinity") travels

    [[motif]]                 # keyframes on the t axis; with [[motif]], source/target are unused
    at = 0.0                  # optional, evenly spaced by default
    shape = "bat"             # a shape name, an SVG file, or "infinity"
    method = "curvature"      # optional: method of the blend leaving this motif
    hold = 0.1                # optional: length of t the motif is held

    ripple = "distance"       # or "ring", "angle", "spiral", "none": t varies across the tiling
    ripple_wavelength = 4.0   # rings / hyperbolic distance per loop of phase (negative: inward)
    ripple_arms = 1           # waves around the view centre ("angle", "spiral")
    ripple_steps = 0          # distinct phases per loop (0: the timeline's frames per loop)

A key of a later version in an earlier file is an error naming the version that knows it.

Files are read with :mod:`tomllib` and written with ``tomli_w``. Command-line flags override
the file (:meth:`Scene.with_overrides`). Every problem is a ValueError naming the file and the key.
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

from tiler.defaults import ALIGNS, DEFAULTS, MAX_SIDE, METHODS, SYMMETRIES, split_size
from tiler.atomic import write_text
from tiler.animate.tables import keyframe_tables, suggest
from tiler.animate.camera import Keyframe, ViewPath
from tiler.animate.clock import Timeline
from tiler.animate.projection import ModelPath, model_path_from

__all__ = ["Scene", "load_scene", "save_scene", "TOP_LEVEL_KEYS", "TIMELINE_FLAGS"]

#: Keys allowed at the top level of a scene file (besides the [timeline], [style] and [[view]] tables).
TOP_LEVEL_KEYS = ("source", "target", "n", "method", "p", "q", "symmetry", "size", "t", "tiling", "motif_on",
                  "coloring")
#: The projection model's keys (a name or [[model]] keyframes, and the screen window).
MODEL_KEYS = ("model", "zoom", "pan")
_TIMELINE_KEYS = tuple(f.name for f in dataclasses.fields(Timeline))
_VIEW_KEYS = ("at", "center", "angle")
#: argparse destination -> timeline field, for the timeline flags.
TIMELINE_FLAGS = {"duration": "duration", "fps": "fps", "easing": "easing", "hold": "hold", "loop": "mode"}
#: Scene file versions this tiler reads, and the version each later key first appeared in.
VERSIONS = (1, 2)
KEY_VERSIONS = {"motif": 2, "direction": 2, "pairing": 2, "align": 2,
                "ripple": 2, "ripple_wavelength": 2, "ripple_arms": 2, "ripple_steps": 2}
#: The ripple's keys (tiler.animate.ripple), version 2.
RIPPLE_KEYS = ("ripple", "ripple_wavelength", "ripple_arms", "ripple_steps")


@dataclass(frozen=True)
class Scene:
    """Everything needed to draw a still, a video or the window.

    ``size`` None means "the command's own default" (1024×1024 for stills and the window,
    1280×720 for videos). ``style`` is a plain mapping of :class:`tiler.render.style.Style` fields.
    """

    source: str = DEFAULTS["source"]
    target: str = DEFAULTS["target"]
    n: int = DEFAULTS["n"]
    method: str = DEFAULTS["method"]
    p: int = DEFAULTS["p"]
    q: int = DEFAULTS["q"]
    symmetry: str = DEFAULTS["symmetry"]
    size: tuple[int, int] | None = None
    t: float = DEFAULTS["t"]
    style: Mapping[str, Any] = field(default_factory=dict)
    timeline: Timeline = field(default_factory=Timeline)
    view: ViewPath = field(default_factory=ViewPath)
    # version 2 (module docstring)
    version: int = 1
    motifs: tuple = ()
    direction: float = 0.0
    pairing: str = "order"
    #: None: the tiler's default (``DEFAULTS["align"]`` for source → target; "shift" in a sequence)
    align: str | None = None
    #: a phase per tile (tiler.animate.ripple): a name, or in Python a function f(z, ring)
    ripple: Any = "none"
    ripple_wavelength: float = 4.0
    ripple_arms: int = 1
    ripple_steps: int = 0
    #: a uniform tiling by name (``"rr{7,3}"``, see ``tiler tilings``; "" = the regular {p,q}) and
    #: the kind of face carrying the motif ("" = its first kind)
    tiling: str = ""
    motif_on: str = ""
    #: the tiles' colouring (tiler.group.colorings: proper, kind, ring, copy, mirror)
    coloring: str = "proper"
    #: a motif pair per face kind of the tiling ([faces.square] source = ..., target = ...):
    #: kind name -> {"source": ..., "target": ...}; kinds not named take source and target
    faces: Mapping[str, Mapping[str, str]] = field(default_factory=dict)
    model: Any = "disc"
    zoom: float = 1.0
    pan: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        _validate_top(self, where="")

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, where: str = "scene", base_dir: Path | None = None) -> "Scene":
        """Build a scene from the parsed TOML mapping, with errors naming ``where`` and the key."""
        if not isinstance(data, Mapping):
            raise ValueError(f"{where}: expected a table of options, got {type(data).__name__}")
        version = data.get("version", 1)
        if not _is_int(version) or version not in VERSIONS:
            raise ValueError(f"{where}: version must be one of {', '.join(map(str, VERSIONS))}, got {version!r}")
        known = set(TOP_LEVEL_KEYS) | {"timeline", "style", "view", "version", "faces"}
        known |= {k for k, v in KEY_VERSIONS.items() if v <= version}
        known |= set(MODEL_KEYS)
        for key in data:
            if key not in known:
                if KEY_VERSIONS.get(key, 0) > version:
                    raise ValueError(
                        f"{where}: key {key!r} needs version = {KEY_VERSIONS[key]} at the top of the file "
                        f"(this file is version {version})"
                    )
                raise ValueError(f"{where}: unknown key {key!r}{suggest(key, known)}")
        kwargs: dict[str, Any] = {}
        for key in TOP_LEVEL_KEYS + MODEL_KEYS:
            if key in data:
                kwargs[key] = data[key]
        if "size" in kwargs:
            kwargs["size"] = _parse_size(kwargs["size"], f"{where}: size")
        for key in ("source", "target"):
            if key in kwargs and isinstance(kwargs[key], str):
                kwargs[key] = _resolve_curve(kwargs[key], base_dir)
        if "faces" in data:
            kwargs["faces"] = _faces_from(data["faces"], where, base_dir)
        if "timeline" in data:
            kwargs["timeline"] = _timeline_from(data["timeline"], where)
        if "style" in data:
            kwargs["style"] = _style_from(data["style"], where)
        if "view" in data:
            kwargs["view"] = _view_from(data["view"], where)
        kwargs["version"] = version
        for key in ("direction", "pairing", "align", *RIPPLE_KEYS):
            if key in data:
                kwargs[key] = data[key]
        if "motif" in data:
            from tiler.animate.sequence import motifs_from

            kwargs["motifs"] = motifs_from(data["motif"], where, lambda v: _resolve_curve(v, base_dir))
        scene = cls.__new__(cls)
        defaults = cls()
        values = {f.name: kwargs.get(f.name, getattr(defaults, f.name)) for f in dataclasses.fields(cls)}
        for name, value in values.items():
            object.__setattr__(scene, name, value)
        _validate_top(scene, where=where)
        return scene

    def with_overrides(self, **options: Any) -> "Scene":
        """A copy with top-level keys and timeline flags (duration, fps, easing, hold, loop) replaced.

        Keys that are neither (e.g. argparse's ``func``) are ignored.
        """
        top = {k: v for k, v in options.items() if k in TOP_LEVEL_KEYS + MODEL_KEYS}
        if "size" in top:
            top["size"] = _parse_size(top["size"], "size")
        if options.get("sequence") is not None:
            from tiler.animate.sequence import MotifKey

            seq = options["sequence"]
            names = [s.strip() for s in seq.split(",")] if isinstance(seq, str) else list(seq)
            top["motifs"] = tuple(MotifKey(shape=name) for name in names)
            top["version"] = 2
        if options.get("to_infinity") is not None:
            top.update(target="infinity", direction=options["to_infinity"], version=2)
        if options.get("pairing") is not None:
            top.update(pairing=options["pairing"], version=2)
        if options.get("align") is not None:
            top.update(align=options["align"], version=2)
        if options.get("palette") is not None:
            top["style"] = {**self.style, "palette": options["palette"]}
        for key in RIPPLE_KEYS:
            if options.get(key) is not None:
                top.update({key: options[key], "version": 2})
        timeline = {TIMELINE_FLAGS[k]: v for k, v in options.items() if k in TIMELINE_FLAGS}
        if timeline:
            top["timeline"] = replace(self.timeline, **timeline)
        return replace(self, **top) if top else self

    # -- output -------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The scene as a TOML-ready mapping (complex numbers as ``[re, im]``, size as ``"WxH"``)."""
        out: dict[str, Any] = {k: getattr(self, k) for k in TOP_LEVEL_KEYS if k != "size"}
        for k in ("tiling", "motif_on"):  # written only when set
            if not out[k]:
                del out[k]
        if out["coloring"] == "proper":
            del out["coloring"]
        if self.faces:
            out["faces"] = {k: dict(v) for k, v in self.faces.items()}
        if self.size is not None:
            out["size"] = f"{self.size[0]}x{self.size[1]}"
        out["timeline"] = {k: v for k, v in dataclasses.asdict(self.timeline).items() if v is not None}
        out["style"] = _plain(dict(self.style))
        out["view"] = [
            {"at": k.at, "center": [k.center.real, k.center.imag], "angle": k.angle} for k in self.view.keyframes
        ]
        out.update(self.model_path.to_toml())
        if self.version >= 2:
            from tiler.animate.sequence import motifs_to_list

            out = {"version": self.version, **out, "direction": self.direction, "pairing": self.pairing}
            if self.align is not None:
                out["align"] = self.align
            if callable(self.ripple):
                raise ValueError("scene: a ripple function (Python) cannot be written to a scene file; "
                                 "use ripple = 'ring', 'distance', 'angle' or 'spiral'")
            out.update({key: getattr(self, key) for key in RIPPLE_KEYS})
            if self.motifs:
                out["motif"] = motifs_to_list(self.motifs)
        return out

    @property
    def model_path(self) -> ModelPath:
        """The projection model over the loop (:class:`tiler.animate.projection.ModelPath`)."""
        return model_path_from(self.model, self.zoom, self.pan)

    def to_toml(self) -> str:
        import tomli_w

        return "# tiler scene: tiler render --scene THIS.toml --out video.mp4\n" + tomli_w.dumps(self.to_dict())

    def make_style(self) -> Any:
        """The renderer's :class:`tiler.render.style.Style` for this scene (None if the scene sets no style).

        The ring colouring takes the colormap ``viridis`` unless the style names a palette.
        """
        style = dict(self.style)
        if self.coloring == "ring" and "palette" not in style:
            style["palette"] = "viridis"
        if not style:
            return None
        from tiler.render.style import Style

        try:
            return Style(**style)
        except TypeError as exc:
            raise ValueError(f"scene: [style]: {exc}") from None

    def _repr_png_(self) -> bytes:
        """The still at the scene's own ``t`` as PNG (Jupyter shows a Scene as a picture; EGL, no display)."""
        from tiler.animate.notebook import png

        return png(self)


def load_scene(path: str | os.PathLike) -> Scene:
    """Read a scene file; ValueError naming the file and key on any problem, OSError if unreadable."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise FileNotFoundError(f"scene file {str(path)!r} does not exist") from None
    except IsADirectoryError:
        raise IsADirectoryError(f"scene file {str(path)!r} is a directory") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: {_undecodable(path, exc)}") from None
    return Scene.from_dict(data, where=str(path), base_dir=path.parent)


def _undecodable(path: Path, exc: UnicodeDecodeError) -> str:
    """Where a scene file stops being UTF-8 (TOML's only encoding): line, and the key on that line."""
    raw = exc.object if isinstance(exc.object, (bytes, bytearray)) else b""
    line = raw.count(b"\n", 0, exc.start) + 1
    text = raw[raw.rfind(b"\n", 0, exc.start) + 1 : exc.start].decode("utf-8", "replace")
    key = text.split("=", 1)[0].strip() if "=" in text else ""
    where = f"line {line}" + (f", key {key!r}" if key else "")
    return f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at {where}); TOML files must be UTF-8" if raw else (
        f"not UTF-8 text ({exc.reason}); TOML files must be UTF-8"
    )


def save_scene(scene: Scene, path: str | os.PathLike) -> Path:
    """Write a scene file atomically (temporary file beside it, then rename)."""
    return write_text(path, scene.to_toml())


# -- validation helpers ---------------------------------------------------------------------------


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _validate_top(scene: Scene, *, where: str) -> None:
    prefix = f"{where}: " if where else ""

    def bad(key: str, want: str) -> ValueError:
        return ValueError(f"{prefix}{key} must be {want}, got {getattr(scene, key)!r}")

    for key in ("source", "target"):
        if not isinstance(getattr(scene, key), str) or not getattr(scene, key):
            raise bad(key, "a shape name or an SVG file path")
    from tiler.limits import MAX_N

    if not _is_int(scene.n) or not 8 <= scene.n <= MAX_N:
        raise bad("n", f"an integer in 8..{MAX_N} (tiler.limits.MAX_N)")
    if scene.method not in METHODS:
        raise bad("method", " or ".join(repr(m) for m in METHODS))
    if not _is_int(scene.p) or not _is_int(scene.q):
        raise ValueError(f"{prefix}p and q must be integers, got p={scene.p!r}, q={scene.q!r}")
    from core.regular import validate_pq

    try:
        validate_pq(scene.p, scene.q)
    except ValueError as exc:
        raise ValueError(f"{prefix}{exc}") from None
    if scene.symmetry not in SYMMETRIES:
        raise bad("symmetry", " or ".join(repr(s) for s in SYMMETRIES))
    if not isinstance(scene.tiling, str) or not isinstance(scene.motif_on, str):
        raise bad("tiling" if not isinstance(scene.tiling, str) else "motif_on", "a string")
    if scene.tiling:
        from tiler.group.wythoff import parse_tiling

        try:
            parse_tiling(scene.tiling)
        except ValueError as exc:
            raise ValueError(f"{prefix}{exc}") from None
        if scene.symmetry != "tile":
            raise ValueError(f"{prefix}symmetry {scene.symmetry!r} is for the regular {{p,q}}; a uniform tiling "
                             "takes symmetry 'tile'")
        from tiler.group.wythoff import tiling

        kinds = [k.name for k in tiling(scene.tiling, radius=0).kinds]
        if scene.motif_on and scene.motif_on != "all" and scene.motif_on not in kinds:
            raise ValueError(f"{prefix}motif_on: {scene.tiling} has no face kind {scene.motif_on!r}; "
                             f"its kinds: {', '.join(kinds)}, or 'all'")
        for name in scene.faces:
            if name not in kinds:
                raise ValueError(f"{prefix}[faces.{name}]: {scene.tiling} has no face kind {name!r}; "
                                 f"its kinds: {', '.join(kinds)}")
    elif scene.faces:
        raise ValueError(f"{prefix}[faces] needs a uniform tiling (key tiling)")
    from tiler.group.colorings import check_coloring

    try:
        check_coloring(scene.coloring, scene.symmetry, uniform=bool(scene.tiling))
    except ValueError as exc:
        raise ValueError(f"{prefix}{exc}") from None
    if scene.size is not None:
        ok = (
            isinstance(scene.size, tuple)
            and len(scene.size) == 2
            and all(_is_int(v) and 0 < v <= MAX_SIDE for v in scene.size)
        )
        if not ok:
            raise bad("size", f"'WxH' with sides in 1..{MAX_SIDE}")
    if not _is_number(scene.t) or not 0.0 <= scene.t <= 1.0:
        raise bad("t", "a number in [0, 1] (0 = source, 1 = target)")
    if not isinstance(scene.timeline, Timeline):
        raise bad("timeline", "a Timeline")
    if not isinstance(scene.view, ViewPath):
        raise bad("view", "a ViewPath")
    if not isinstance(scene.style, Mapping):
        raise bad("style", "a table")
    if scene.version not in VERSIONS:
        raise bad("version", " or ".join(map(str, VERSIONS)))
    if not _is_number(scene.direction):
        raise bad("direction", "a number (degrees)")
    from core.network import PAIRINGS

    if scene.pairing not in PAIRINGS:
        raise bad("pairing", " or ".join(repr(s) for s in PAIRINGS))
    if scene.align is not None and scene.align not in ALIGNS:
        raise bad("align", " or ".join(repr(s) for s in ALIGNS))
    from tiler.animate.ripple import check as check_ripple

    steps = scene.ripple_steps
    check_ripple(scene.ripple, scene.ripple_wavelength, scene.ripple_arms,
                 None if (steps == 0 and not isinstance(steps, bool)) else steps, prefix=prefix)
    if (callable(scene.ripple) or scene.ripple != "none") and scene.timeline.mode == "once":
        raise ValueError(f"{prefix}ripple needs a looping timeline (loop = 'pingpong' or 'cycle'): under 'once' "
                         "tiles that lag would not finish")
    if scene.motifs:
        from tiler.animate.sequence import validate_keys

        validate_keys(scene.motifs, scene.timeline.mode, where=f"{prefix}motif")
    model_path_from(scene.model, scene.zoom, scene.pan, where=where or "scene")


def _parse_size(value: Any, where: str) -> tuple[int, int]:
    if isinstance(value, tuple) and len(value) == 2:
        w, h = value
    elif isinstance(value, list) and len(value) == 2:
        w, h = value
    elif isinstance(value, str):
        try:
            w, h = split_size(value)
        except ValueError:
            raise ValueError(f"{where} must look like \"1280x720\", got {value!r}") from None
    else:
        raise ValueError(f"{where} must look like \"1280x720\" or [1280, 720], got {value!r}")
    if not (_is_int(w) and _is_int(h) and 0 < w <= MAX_SIDE and 0 < h <= MAX_SIDE):
        raise ValueError(f"{where}: width and height must be integers in 1..{MAX_SIDE}, got {value!r}")
    return (w, h)


def _faces_from(data: Any, where: str, base_dir: Path | None) -> dict[str, dict[str, str]]:
    """``[faces.KIND]`` tables: a motif pair (source, target; each defaulting to the scene's) per face kind."""
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: [faces] must be a table of [faces.KIND] tables, got {type(data).__name__}")  # noqa: TRY004 (the CLI reports ValueError)
    out = {}
    for name, pair in data.items():
        if not isinstance(pair, Mapping):
            raise ValueError(f"{where}: faces.{name} must be a table with source and/or target")  # noqa: TRY004
        for key, value in pair.items():
            if key not in ("source", "target"):
                raise ValueError(f"{where}: [faces.{name}]: unknown key {key!r} (source, target)")
            if not isinstance(value, str) or not value:
                raise ValueError(f"{where}: [faces.{name}]: {key} must be a shape name or an SVG file path, got {value!r}")
        out[str(name)] = {k: _resolve_curve(v, base_dir) for k, v in pair.items()}
    return out


def _resolve_curve(value: str, base_dir: Path | None) -> str:
    """SVG paths in a scene file are relative to the file; shape names stay as they are."""
    if base_dir is not None and value.lower().endswith(".svg") and not os.path.isabs(value):
        return str((base_dir / value).resolve())
    return value


def _timeline_from(data: Any, where: str) -> Timeline:
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: [timeline] must be a table, got {data!r}")
    for key in data:
        if key not in _TIMELINE_KEYS:
            raise ValueError(f"{where}: unknown key 'timeline.{key}'{suggest(key, _TIMELINE_KEYS)}")
    try:
        return Timeline(**data)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def _style_from(data: Any, where: str) -> dict[str, Any]:
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: [style] must be a table, got {data!r}")
    try:
        from tiler.render.style import Style
    except ImportError:  # the renderer's style module is not available: keep the table as given
        return dict(data)
    if dataclasses.is_dataclass(Style):
        names = {f.name for f in dataclasses.fields(Style)}
        for key in data:
            if key not in names:
                raise ValueError(f"{where}: unknown key 'style.{key}'{suggest(key, names)}")
        try:
            Style(**data)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{where}: [style]: {exc}") from None
    return dict(data)


def _view_from(data: Any, where: str) -> ViewPath:
    keys = []
    if isinstance(data, Mapping):
        data = [data]
    for i, name, item in keyframe_tables(data, where, "view", _VIEW_KEYS):
        at = item.get("at", 0.0 if len(data) == 1 else i / (len(data) - 1))
        center = item.get("center", [0.0, 0.0])
        angle = item.get("angle", 0.0)
        if not _is_number(at):
            raise ValueError(f"{where}: {name}.at must be a number in [0, 1], got {at!r}")
        if not (isinstance(center, list) and len(center) == 2 and all(_is_number(c) for c in center)):
            raise ValueError(f"{where}: {name}.center must be [x, y] inside the unit disc, got {center!r}")
        if not _is_number(angle):
            raise ValueError(f"{where}: {name}.angle must be a number (radians), got {angle!r}")
        keys.append(Keyframe(at=float(at), center=complex(center[0], center[1]), angle=float(angle)))
    try:
        return ViewPath(tuple(keys))
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def _plain(value: Any) -> Any:
    """Tuples to lists (tomli_w writes lists), recursively; None values dropped."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value

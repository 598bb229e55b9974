"""The projection model over an animation's loop: one model, or keyframes with transitions.

A scene names its model with ``model = "klein"`` or with keyframes::

    zoom = 1.0                # screen window of the model (about the image centre)
    pan = [0.0, 0.0]          # model-plane point shown at the image centre

    [[model]]
    at = 0.0                  # fraction of the loop
    name = "disc"

    [[model]]
    at = 0.5
    name = "band"
    span = 0.2                # the transition into this model takes this fraction of the loop

At a loop fraction ``u`` the model is that of the last keyframe with ``at <= u``; during the
``span`` after it (default 0.1, at most the gap since the previous keyframe) the picture is the
transition from the previous keyframe's model (:meth:`tiler.render.models.Model.blend`) with a
smoothstep weight, so no vertex jumps. In a repeating loop (ping-pong, cycle) the first keyframe
is reached in the same way from the last one across the wrap, so the loop is seamless; with
``--loop once`` the first keyframe's model is shown from the start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from tiler.render.models import MODEL_NAMES, Model, as_model

__all__ = ["DEFAULT_SPAN", "ModelKey", "ModelPath", "transition"]

#: Default duration of a transition, as a fraction of the loop.
DEFAULT_SPAN = 0.1


def _smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def transition(a: Model, b: Model, s: float) -> Model:
    """The picture a fraction ``s`` of the way from model ``a`` to ``b`` (smoothstep-eased)."""
    w = _smoothstep(s)
    if w <= 0.0:
        return a
    if w >= 1.0:
        return b
    return a.blend(b, w)


@dataclass(frozen=True)
class ModelKey:
    """One model keyframe: from loop fraction ``at`` on, model ``name`` (reached after ``span``)."""

    at: float = 0.0
    name: str = "disc"
    span: float = DEFAULT_SPAN

    def __post_init__(self) -> None:
        object.__setattr__(self, "name", as_model(self.name).name)
        for key in ("at", "span"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not 0.0 <= v <= 1.0:
                raise ValueError(f"model keyframe {key} must be a number in [0, 1], got {v!r}")
            object.__setattr__(self, key, float(v))


@dataclass(frozen=True)
class ModelPath:
    """Model keyframes over the loop, with the screen window (``zoom``, ``pan``) shared by all."""

    keys: tuple[ModelKey, ...] = field(default_factory=lambda: (ModelKey(),))
    zoom: float = 1.0
    pan: complex = 0j

    def __post_init__(self) -> None:
        keys = tuple(sorted(self.keys, key=lambda k: k.at))
        if not keys:
            raise ValueError("a model path needs at least one keyframe")
        ats = [k.at for k in keys]
        if len(set(ats)) != len(ats):
            raise ValueError(f"two model keyframes share the same 'at': {ats}")
        object.__setattr__(self, "keys", keys)
        Model(keys[0].name, zoom=self.zoom, pan=self.pan)  # validates zoom and pan
        object.__setattr__(self, "zoom", float(self.zoom))
        object.__setattr__(self, "pan", complex(self.pan))

    @classmethod
    def single(cls, name: str, zoom: float = 1.0, pan: complex = 0j) -> ModelPath:
        return cls((ModelKey(0.0, name),), zoom=zoom, pan=pan)

    def _model(self, name: str) -> Model:
        return Model(name, zoom=self.zoom, pan=self.pan)

    def at(self, phase: float, wrap: bool = False) -> Model:
        """The model (or transition) at a loop fraction in [0, 1].

        ``wrap``: the loop repeats (ping-pong and cycle), so the first keyframe is reached from
        the last one across the wrap, with the first keyframe's ``span``, and the picture at the
        loop's end is the one at its start (no jump when it starts over). Without it (``once``)
        the first keyframe's model is shown from the start.
        """
        keys = self.keys
        n = len(keys)
        k = n - 1
        while k >= 0 and keys[k].at > phase:
            k -= 1
        if k < 0:  # before the first keyframe
            if not wrap or n == 1:
                return self._model(keys[0].name)
            k, since, prev, gap = n - 1, phase + 1.0 - keys[-1].at, keys[-2], keys[-1].at - keys[-2].at
        elif k == 0:
            if not wrap or n == 1:
                return self._model(keys[0].name)
            since, prev, gap = phase - keys[0].at, keys[-1], keys[0].at + 1.0 - keys[-1].at
        else:
            since, prev, gap = phase - keys[k].at, keys[k - 1], keys[k].at - keys[k - 1].at
        cur = self._model(keys[k].name)
        span = min(keys[k].span, gap)
        if span <= 0.0 or prev.name == keys[k].name:
            return cur
        return transition(self._model(prev.name), cur, since / span)

    @property
    def name(self) -> str:
        """The first keyframe's model name."""
        return self.keys[0].name

    def to_toml(self) -> dict[str, Any]:
        """The scene keys for this path (``model`` as a name or keyframe tables, ``zoom``, ``pan``)."""
        out: dict[str, Any] = {}
        if len(self.keys) == 1 and self.keys[0].at == 0.0:
            out["model"] = self.keys[0].name
        else:
            out["model"] = [{"at": k.at, "name": k.name, "span": k.span} for k in self.keys]
        if self.zoom != 1.0:
            out["zoom"] = self.zoom
        if self.pan != 0j:
            out["pan"] = [self.pan.real, self.pan.imag]
        return out


def model_path_from(value: Any, zoom: Any = 1.0, pan: Any = (0.0, 0.0), where: str = "scene") -> ModelPath:
    """A :class:`ModelPath` from scene values: ``model`` a name, a table or a list of tables."""
    try:
        if isinstance(pan, (list, tuple)):
            if len(pan) != 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in pan):
                raise ValueError(f"pan must be [x, y], got {pan!r}")
            pan = complex(pan[0], pan[1])
        if isinstance(zoom, bool) or not isinstance(zoom, (int, float)):
            raise ValueError(f"zoom must be a number > 0, got {zoom!r}")
        if isinstance(value, ModelPath):
            return ModelPath(value.keys, zoom=zoom, pan=pan)
        if isinstance(value, Model):
            value = value.name
        if isinstance(value, str):
            return ModelPath.single(value, zoom=zoom, pan=pan)
        if isinstance(value, dict):
            value = [value]
        if not isinstance(value, list) or not value:
            raise ValueError(f"model must be a name ({', '.join(MODEL_NAMES)}) or [[model]] tables, got {value!r}")
        keys = []
        for i, item in enumerate(value):
            if not isinstance(item, dict):
                raise ValueError(f"model[{i}] must be a table with at and name, got {item!r}")
            unknown = sorted(set(item) - {"at", "name", "span"})
            if unknown:
                raise ValueError(f"unknown key 'model[{i}].{unknown[0]}' (known keys: at, name, span)")
            if "name" not in item:
                raise ValueError(f"model[{i}] needs a name ({', '.join(MODEL_NAMES)})")
            at = item.get("at", 0.0 if len(value) == 1 else i / (len(value) - 1))
            keys.append(ModelKey(at=at, name=item["name"], span=item.get("span", DEFAULT_SPAN)))
        return ModelPath(tuple(keys), zoom=zoom, pan=pan)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None

"""Projection models: the same picture drawn on the disc, the half-plane, Klein, the band, …

The renderer works in the Poincaré disc: every tile's map and the view send the motif to disc
points ``w`` (``|w| < 1``). A *model* is then one more map, from ``w`` to the *model plane*, in
units of the image's disc radius (so that ``disc`` is the identity and the picture keeps its
size), followed by the screen window's ``zoom`` and ``pan``. The GPU applies it per vertex
(``shaders/lib/models.glsl``); this module is its float64 twin, used by the SVG writer and for
culling and level of detail, and the one place that knows the models' formulas:

========== ======================================================= ==========================
name       map of ``w`` (|w| < 1; ``t = |w|``)                      preserves
========== ======================================================= ==========================
disc       ``w``                                                   angles
half-plane ``z/2 − i`` with ``z = i (1 + w)/(1 − w)``               angles
klein      ``2w / (1 + t²)``                                        geodesics as straight lines
band       ``(4/π) artanh w``  (the strip ``|Im| < 1``)             angles
hyperboloid the point ``(2w, 1 + t²)/(1 − t²)`` of ``x²+y²−t²=−1``  (perspective view)
           seen by a camera at distance ``distance`` from the
           vertex, tilted by ``tilt`` about the x axis
hemisphere ``(2w, 1 − t²)/(1 + t²)`` on the unit sphere, tilted    (orthographic view)
           by ``tilt`` and seen orthographically
gans       ``w / (1 − t²)`` (half the hyperboloid's x, y)           distances along diameters
                                                                   are monotone; symmetric
azimuthal  ``artanh(t) · w/t`` (half the distance from the centre)  distances from the centre
========== ======================================================= ==========================

A :class:`Model` may also be a *transition*: ``to`` another model and ``mix`` in [0, 1]; every
point is then drawn at ``(1 − mix)·A(w) + mix·B(w)`` (both after their zoom and pan), so a
transition moves every vertex continuously from one picture to the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "ALIASES",
    "MODEL_NAMES",
    "Model",
    "as_model",
    "boundary_runs",
    "cycle",
    "front",
    "hyperboloid_points",
    "image_extent",
    "jacobian",
    "model_plane",
    "region_polygon",
    "screen",
    "to_disc",
    "width_scale",
]

#: The models, in the order the window's ``m`` key cycles them.
MODEL_NAMES: tuple[str, ...] = ("disc", "half-plane", "klein", "band", "hyperboloid", "hemisphere", "gans", "azimuthal")
#: Other accepted spellings (not listed in ``--help``).
ALIASES: dict[str, str] = {
    "poincare": "disc", "poincaré": "disc", "poincare-disc": "disc",
    "halfplane": "half-plane", "upper-half-plane": "half-plane", "uhp": "half-plane",
    "beltrami-klein": "klein", "projective": "klein",
    "strip": "band", "minkowski": "hyperboloid", "azimuthal-equidistant": "azimuthal", "equidistant": "azimuthal",
}
#: Index of each model in the shaders (``u_model``).
MODEL_ID: dict[str, int] = {name: i for i, name in enumerate(MODEL_NAMES)}
#: Models whose boundary lies at infinity (no boundary image, the whole plane is the picture).
_AT_INFINITY = ("gans", "azimuthal")
_DEFAULT_TILT = {"hyperboloid": 0.35, "hemisphere": 0.6}
_DEFAULT_DISTANCE = 2.0


def _canonical(name: str) -> str:
    if not isinstance(name, str):
        raise ValueError(f"model must be a name ({', '.join(MODEL_NAMES)}), got {name!r}")
    key = name.strip().lower().replace("_", "-").replace(" ", "-")
    key = ALIASES.get(key, key)
    if key not in MODEL_ID:
        raise ValueError(f"unknown model {name!r}; known models: {', '.join(MODEL_NAMES)}")
    return key


@dataclass(frozen=True)
class Model:
    """A projection model and its screen window.

    Parameters
    ----------
    name : str
        One of :data:`MODEL_NAMES` (or an alias in :data:`ALIASES`).
    zoom : float
        Scale of the screen window about the image centre (> 0; 1 = the disc's size).
    pan : complex
        Model-plane point shown at the image centre (in disc radii).
    tilt : float, optional
        Camera tilt in radians, in [0, π/2] (the hyperboloid's camera must also stay inside the
        origin's past light cone, see ``distance``); default 0.35 (hyperboloid) and 0.6 (hemisphere).
    distance : float
        Hyperboloid camera's distance from the sheet's vertex (0, 0, 1), with
        ``distance · (cos tilt − sin tilt) >= 1`` (every line of sight then meets the sheet once,
        so the picture does not fold over itself): 2 and no tilt is
        the disc, 1 the Klein model.
    to : Model, optional
        A transition: the model being blended towards.
    mix : float
        Transition parameter in [0, 1] (0 = this model, 1 = ``to``).
    """

    name: str = "disc"
    zoom: float = 1.0
    pan: complex = 0j
    tilt: float | None = None
    distance: float = _DEFAULT_DISTANCE
    to: Model | None = None
    mix: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "name", _canonical(self.name))
        zoom = float(self.zoom)
        if not (zoom > 0 and math.isfinite(zoom)):
            raise ValueError(f"model zoom must be a finite number > 0, got {self.zoom!r}")
        object.__setattr__(self, "zoom", zoom)
        try:
            pan = complex(self.pan) if not isinstance(self.pan, (list, tuple)) else complex(*self.pan)
        except (TypeError, ValueError):
            raise ValueError(f"model pan must be a point [x, y], got {self.pan!r}") from None
        if not (math.isfinite(pan.real) and math.isfinite(pan.imag)):
            raise ValueError(f"model pan must be finite, got {self.pan!r}")
        object.__setattr__(self, "pan", pan)
        tilt = _DEFAULT_TILT.get(self.name, 0.0) if self.tilt is None else float(self.tilt)
        limit = math.pi / 2
        if not 0.0 <= tilt <= limit:
            raise ValueError(f"{self.name} tilt must be in [0, {limit:.3g}] radians, got {self.tilt!r}")
        object.__setattr__(self, "tilt", tilt)
        distance = float(self.distance)
        if not (distance > 0.0 and math.isfinite(distance)):
            raise ValueError(f"hyperboloid camera distance must be a finite number > 0, got {self.distance!r}")
        if self.name == "hyperboloid" and distance * (math.cos(tilt) - math.sin(tilt)) < 1.0 - 1e-12:
            raise ValueError(
                f"hyperboloid camera at distance {distance:g} with tilt {tilt:g} leaves the light cone "
                "(the sheet would fold over itself): need distance * (cos tilt - sin tilt) >= 1")
        object.__setattr__(self, "distance", distance)
        mix = float(self.mix)
        if not 0.0 <= mix <= 1.0:
            raise ValueError(f"model mix must be in [0, 1], got {self.mix!r}")
        object.__setattr__(self, "mix", mix)
        if self.to is not None:
            to = as_model(self.to)
            if to.to is not None:
                raise ValueError("a transition's target must be a plain model, not another transition")
            object.__setattr__(self, "to", to)

    @property
    def is_disc(self) -> bool:
        """The plain Poincaré disc with the default window (the renderer's original path)."""
        if self.to is not None and self.mix > 0.0:
            return False
        return self.name == "disc" and self.zoom == 1.0 and self.pan == 0j

    @property
    def unbounded(self) -> bool:
        """Whether the model's image leaves every bounded window (so zoom and pan matter)."""
        return self.name in ("half-plane", "band", "gans", "azimuthal")

    def blend(self, other: Model | str, mix: float) -> Model:
        """The transition from this model (its own window) towards ``other`` at ``mix``."""
        base = replace(self, to=None, mix=0.0)
        return replace(base, to=as_model(other), mix=mix)

    def ends(self) -> list[tuple[Model, float]]:
        """(plain model, weight) pairs whose weighted sum of screen points is this model's."""
        if self.to is None or self.mix == 0.0:
            return [(replace(self, to=None, mix=0.0), 1.0)]
        if self.mix == 1.0:
            return [(self.to, 1.0)]
        return [(replace(self, to=None, mix=0.0), 1.0 - self.mix), (self.to, self.mix)]

    def with_window(self, zoom: float | None = None, pan: complex | None = None) -> Model:
        """A copy with another screen window (a transition keeps its target's own window)."""
        return replace(self, zoom=self.zoom if zoom is None else zoom, pan=self.pan if pan is None else pan)


def as_model(model: Any) -> Model:
    """A :class:`Model` from a Model, a name, a mapping of Model fields, or None (the disc)."""
    if model is None:
        return Model()
    if isinstance(model, Model):
        return model
    if isinstance(model, str):
        return Model(model)
    if isinstance(model, dict):
        try:
            return Model(**model)
        except TypeError as exc:
            raise ValueError(f"model: {exc}") from None
    raise ValueError(f"model must be a name ({', '.join(MODEL_NAMES)}) or a Model, got {type(model).__name__}")


def cycle(model: Model | str, step: int = 1) -> Model:
    """The next (``step`` = 1) or previous (−1) model in :data:`MODEL_NAMES`, with the default window."""
    m = as_model(model)
    name = m.to.name if (m.to is not None and m.mix >= 0.5) else m.name
    return Model(MODEL_NAMES[(MODEL_NAMES.index(name) + step) % len(MODEL_NAMES)])


# ----------------------------------------------------------------------------------- the maps


@lru_cache(maxsize=64)
def _camera(tilt: float, distance: float) -> tuple[NDArray, NDArray, NDArray, NDArray, float, complex]:
    """Hyperboloid camera: position, right, up and forward axes, and the fit (scale, centre) that
    puts the horizon's bounding box at [−1, 1] (for tilt 0: the unit circle, scale 1)."""
    s, c = math.sin(tilt), math.cos(tilt)
    pos = np.array([0.0, -distance * s, 1.0 - distance * c])
    right = np.array([1.0, 0.0, 0.0])
    up = np.array([0.0, c, -s])
    fwd = np.array([0.0, s, c])
    phi = np.linspace(0.0, 2 * np.pi, 721)
    d = np.stack([np.cos(phi), np.sin(phi), np.ones_like(phi)])  # light-cone directions
    den = fwd @ d
    hx, hy = (right @ d) / den, (up @ d) / den
    half = max(0.5 * (hx.max() - hx.min()), 0.5 * (hy.max() - hy.min()))
    centre = complex(0.5 * (hx.max() + hx.min()), 0.5 * (hy.max() + hy.min()))
    if tilt == 0.0:
        half, centre = 1.0, 0j
    return pos, right, up, fwd, 1.0 / half, centre


def hyperboloid_points(w: NDArray[np.complex128]) -> NDArray[np.float64]:
    """Disc points lifted to the upper sheet ``x² + y² − t² = −1``: (…, 3) array of (x, y, t)."""
    w = np.asarray(w, dtype=np.complex128)
    r2 = np.abs(w) ** 2
    den = 1.0 - r2
    return np.stack([2 * w.real / den, 2 * w.imag / den, (1.0 + r2) / den], axis=-1)


def model_plane(w: NDArray[np.complex128], model: Model) -> NDArray[np.complex128]:
    """Disc points ``w`` in the plain model's plane (before the window), in disc radii."""
    w = np.asarray(w, dtype=np.complex128)
    name = model.name
    if name == "disc":
        return w.copy()
    r2 = np.abs(w) ** 2
    if name == "klein":
        return 2 * w / (1 + r2)
    if name == "half-plane":
        return 0.5j * (1 + w) / (1 - w) - 1j
    if name == "band":
        return (4 / np.pi) * np.arctanh(w)
    if name == "gans":
        return w / (1 - r2)
    if name == "azimuthal":
        t = np.sqrt(r2)
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.where(t > 1e-8, np.arctanh(np.minimum(t, 1 - 1e-16)) / np.maximum(t, 1e-300), 1.0 + r2 / 3)
        return w * f
    if name == "hemisphere":
        den = 1 + r2
        sx, sy, sz = 2 * w.real / den, 2 * w.imag / den, (1 - r2) / den
        ct, st = math.cos(model.tilt), math.sin(model.tilt)
        # the sphere seen orthographically after a tilt about the x axis; the picture (the
        # equator's ellipse and the dome's top) centred vertically
        y_mid = 0.5 * (1 - ct) if model.tilt <= math.pi / 2 else 0.0
        return sx + 1j * (sy * ct + sz * st - y_mid)
    if name == "hyperboloid":
        pos, right, up, fwd, scale, centre = _camera(model.tilt, model.distance)
        p = hyperboloid_points(w) - pos
        den = p @ fwd
        return scale * ((p @ right) + 1j * (p @ up)) / den - scale * centre
    raise AssertionError(name)


def screen(w: NDArray[np.complex128], model: Model | str | None) -> NDArray[np.complex128]:
    """Disc points ``w`` on the screen, in disc radii about the image centre (y up): the model's
    plane through its window (``(m − pan)·zoom``), blended for a transition."""
    model = as_model(model)
    out = None
    for m, weight in model.ends():
        s = (model_plane(w, m) - m.pan) * m.zoom
        out = weight * s if out is None else out + weight * s
    return out


def jacobian(w: NDArray[np.complex128], model: Model | str | None) -> tuple[NDArray, NDArray]:
    """Columns of the screen map's Jacobian at ``w``: d screen / d Re w and d screen / d Im w (complex)."""
    model = as_model(model)
    w = np.asarray(w, dtype=np.complex128)
    h = 1e-6 * np.maximum(1.0 - np.abs(w), 1e-9)
    dx = (screen(w + h, model) - screen(w - h, model)) / (2 * h)
    dy = (screen(w + 1j * h, model) - screen(w - 1j * h, model)) / (2 * h)
    return dx, dy


def width_scale(w: NDArray[np.complex128], model: Model | str | None, direction: NDArray | None = None) -> NDArray:
    """Factor by which the model stretches the disc's line widths at ``w``.

    A line through ``w`` along the disc direction ``direction`` (default: the geometric mean over
    directions) of constant hyperbolic width is drawn ``width_scale`` times as wide as in the
    plain disc: ``|det J| / |J t|`` (the width across its image), or ``sqrt|det J|``.
    """
    dx, dy = jacobian(w, model)
    det = np.abs(dx.real * dy.imag - dx.imag * dy.real)
    if direction is None:
        return np.sqrt(det)
    t = np.asarray(direction, dtype=np.complex128)
    t = t / np.maximum(np.abs(t), 1e-300)
    jt = np.abs(dx * t.real + dy * t.imag)
    return det / np.maximum(jt, 1e-300)


# ------------------------------------------------------------------------ boundary and region


def boundary_runs(model: Model | str | None, reach: float, n: int = 4096,
                  step: float | None = None) -> list[tuple[NDArray[np.complex128], bool]]:
    """The image of the disc's boundary on the screen (disc radii) as polylines within ``|x|, |y| <=
    reach``: (points, closed) pairs, thinned to segments about ``step`` long if given. Empty for
    models whose boundary lies at infinity."""
    model = as_model(model)
    if any(m.name in _AT_INFINITY for m, _ in model.ends()):
        return []
    ring = np.exp(2j * np.pi * (np.arange(n) + 0.5) / n) * (1 - 1e-9)
    pts = screen(ring, model)
    inside = (np.abs(pts.real) <= reach) & (np.abs(pts.imag) <= reach) & front(ring, model)
    if inside.all():
        return [(_thin(pts, step), True)]
    # runs of consecutive inside points, the ring's start joined to its end
    start = int(np.flatnonzero(~inside)[0])
    order = np.roll(np.arange(n), -start)
    runs, cur = [], []
    for i in order:
        if inside[i]:
            cur.append(i)
        elif cur:
            runs.append(cur)
            cur = []
    if cur:
        runs.append(cur)
    return [(_thin(pts[np.array(r)], step), False) for r in runs if len(r) >= 2]


def _thin(pts: NDArray[np.complex128], step: float | None) -> NDArray[np.complex128]:
    """The first point of each stretch ``step`` long along the polyline, and its last point."""
    if step is None or len(pts) < 3:
        return pts
    cum = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(pts)))])
    bucket = np.floor(cum / step)
    keep = np.flatnonzero(np.diff(bucket, prepend=-1.0) > 0)
    keep = np.union1d(keep, [len(pts) - 1])
    return pts[keep] if len(keep) >= 3 else pts[[0, len(pts) // 2, len(pts) - 1]]


def region_polygon(model: Model | str | None, reach: float, n: int = 2048) -> NDArray[np.complex128] | None:
    """The model's image of the disc as a polygon on the screen (disc radii), clamped to ``reach``;
    None where it is the whole plane. Star-shaped about the image of 0 for every model."""
    model = as_model(model)
    if any(m.name in _AT_INFINITY for m, _ in model.ends()):
        return None
    ring = np.exp(2j * np.pi * np.arange(n) / n) * (1 - 1e-9)
    pts = screen(ring, model)
    if model.name == "hemisphere" and len(model.ends()) == 1:
        # the dome's outline: the equator's ellipse below, the sphere's silhouette above
        y_mid = 0.5 * (1 - math.cos(model.tilt))
        top = ring.imag > 0
        pts = np.where(top, (ring.real + 1j * (ring.imag - y_mid) - model.pan) * model.zoom, pts)
    return np.clip(pts.real, -reach, reach) + 1j * np.clip(pts.imag, -reach, reach)


def front(w: NDArray[np.complex128], model: Model | str | None) -> NDArray[np.bool_]:
    """Whether the points are seen (False: on the far side of the hemisphere's dome, hidden by it)."""
    model = as_model(model)
    w = np.asarray(w, dtype=np.complex128)
    ends = model.ends()
    if len(ends) != 1 or ends[0][0].name != "hemisphere":
        return np.ones(w.shape, bool)
    tilt = ends[0][0].tilt
    r2 = np.abs(w) ** 2
    return -2 * w.imag * math.sin(tilt) + (1 - r2) * math.cos(tilt) >= 0


def image_extent(a: NDArray[np.complex128], b: NDArray[np.complex128], centre: NDArray[np.complex128],
                 radius: NDArray[np.float64], model: Model) -> tuple[NDArray, NDArray]:
    """Screen centres and radii (disc radii) of the images of the disc circles ``(centre, radius)``.

    Sampled at 8 points of each circle and its centre: the half-diagonal of their bounding box.
    """
    k = np.exp(2j * np.pi * np.arange(8) / 8)
    pts = np.concatenate([centre[:, None], centre[:, None] + radius[:, None] * k[None, :]], axis=1)
    mag = np.abs(pts)
    pts = np.where(mag < 1.0, pts, pts / np.maximum(mag, 1e-300) * (1 - 1e-12))
    s = screen(pts, model)
    lo_x, hi_x = s.real.min(axis=1), s.real.max(axis=1)
    lo_y, hi_y = s.imag.min(axis=1), s.imag.max(axis=1)
    c = 0.5 * (lo_x + hi_x) + 0.5j * (lo_y + hi_y)
    r = 0.5 * np.hypot(hi_x - lo_x, hi_y - lo_y)
    return c, r


def uniforms(model: Model) -> dict[str, Any]:
    """The shaders' model uniforms (``shaders/lib/models.glsl``) for ``model``."""
    ends = model.ends()
    out: dict[str, Any] = {"u_model_mix": 0.0 if len(ends) == 1 else float(ends[1][1])}
    for slot, (m, _) in zip(("a", "b"), ends + ends[:1] * (2 - len(ends))):
        pos, _right, _up, _fwd, scale, centre = _camera(m.tilt, m.distance)
        if m.name == "hemisphere":
            extra = (math.cos(m.tilt), math.sin(m.tilt), 0.5 * (1 - math.cos(m.tilt)), 0.0)
        else:
            extra = (float(pos[1]), float(pos[2]), math.sin(m.tilt), math.cos(m.tilt))
        out[f"u_model_{slot}"] = MODEL_ID[m.name]
        out[f"u_window_{slot}"] = (m.pan.real, m.pan.imag, m.zoom, 0.0)
        out[f"u_camera_{slot}"] = extra
        out[f"u_fit_{slot}"] = (scale, centre.real, centre.imag, 0.0)
    return out


def _plane_to_disc(m: NDArray[np.complex128], model: Model) -> NDArray[np.complex128]:
    """Inverse of :func:`model_plane` for a plain model (points off the model's image: NaN)."""
    m = np.asarray(m, dtype=np.complex128)
    name = model.name
    with np.errstate(invalid="ignore", divide="ignore"):
        if name == "disc":
            w = m.copy()
        elif name == "klein":
            w = m / (1 + np.sqrt(1 - np.abs(m) ** 2))
        elif name == "half-plane":
            z = 2 * (m + 1j)
            w = np.where(z.imag > 0, (z - 1j) / (z + 1j), np.nan)
        elif name == "band":
            w = np.where(np.abs(m.imag) < 1, np.tanh(np.pi * m / 4), np.nan)
        elif name == "gans":
            g = 2 * m
            w = g / (1 + np.sqrt(1 + np.abs(g) ** 2))
        elif name == "azimuthal":
            t = np.abs(m)
            w = np.where(t > 0, np.tanh(t) * m / np.maximum(t, 1e-300), 0j)
        elif name == "hemisphere":
            ct, st = math.cos(model.tilt), math.sin(model.tilt)
            x, y = m.real, m.imag + 0.5 * (1 - ct)
            u = np.sqrt(1 - x * x - y * y)  # depth towards the viewer: the visible side
            sy, sz = y * ct - u * st, y * st + u * ct
            k = x + 1j * sy
            w = np.where(sz >= 0, k / (1 + np.sqrt(1 - np.abs(k) ** 2)), np.nan)
        elif name == "hyperboloid":
            pos, right, up, fwd, scale, centre = _camera(model.tilt, model.distance)
            img = m / scale + centre
            d = right[:, None] * img.real.ravel() + up[:, None] * img.imag.ravel() + fwd[:, None]
            # |pos + λ d|² (Minkowski) = −1: a λ² + 2 b λ + c = 0, the nearer root in front
            mink = np.array([1.0, 1.0, -1.0])
            a = (mink[:, None] * d * d).sum(0)
            b = (mink[:, None] * d * pos[:, None]).sum(0)
            c = float((mink * pos * pos).sum()) + 1.0
            disc = b * b - a * c
            lam = np.where(np.abs(a) > 1e-12, (-b - np.sqrt(disc)) / a, -c / (2 * b))
            lam = np.where(lam > 0, lam, (-b + np.sqrt(disc)) / a)
            p = pos[:, None] + lam * d
            w = ((p[0] + 1j * p[1]) / (1 + p[2])).reshape(m.shape)
            w = np.where(p[2].reshape(m.shape) > 0, w, np.nan)
        else:
            raise AssertionError(name)
    return w


def to_disc(s: NDArray[np.complex128] | complex, model: Model | str | None) -> NDArray[np.complex128]:
    """Screen points (disc radii about the image centre, y up) back to disc points: the inverse of
    :func:`screen`, NaN off the model's image (Newton steps on a transition's blended map)."""
    model = as_model(model)
    s = np.asarray(s, dtype=np.complex128)
    ends = model.ends()
    if len(ends) == 1:
        m = ends[0][0]
        return _plane_to_disc(s / m.zoom + m.pan, m)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        # start from whichever end's inverse lands nearer
        guesses = [np.where(np.isfinite(g), g, 0j) for g in (_plane_to_disc(s / m.zoom + m.pan, m) for m, _ in ends)]
        miss = [np.abs(screen(g, model) - s) for g in guesses]
        w = np.where(miss[0] <= miss[1], guesses[0], guesses[1])
        for _ in range(100):
            f = screen(w, model) - s
            dx, dy = jacobian(w, model)
            det = dx.real * dy.imag - dx.imag * dy.real
            step = ((f.real * dy.imag - f.imag * dy.real) + 1j * (dx.real * f.imag - dx.imag * f.real)) / det
            step = np.where(np.isfinite(step), step, 0j)
            # damped: never more than half the way to the rim
            limit = 0.5 * (1 - np.abs(w))
            size = np.abs(step)
            w = w - np.where(size > limit, step * limit / np.maximum(size, 1e-300), step)
    return np.where(np.abs(screen(w, model) - s) < 1e-6, w, np.nan)

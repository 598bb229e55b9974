"""Matplotlib pictures of blends: the frames rasterized, and the paper's diagnostics (figs. 6–7).

matplotlib (Agg backend) is imported inside the functions, so importing this module is cheap and
never touches a display. Files are written atomically (temp file beside the target, then
``os.replace``).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from numpy.typing import NDArray

from tiler.atomic import atomic_path
from tiler.defaults import METHODS

__all__ = ["ramp", "frames_png", "diagnostics_png", "curvature_series"]

Complex = NDArray[np.complex128]

#: Colour ramp over t: t = 0 blue → t = 1 red (through purple), as RGB in [0, 1].
_T0 = np.array([0.12, 0.35, 0.85])
_T1 = np.array([0.85, 0.15, 0.20])


def ramp(t: float) -> tuple[float, float, float]:
    """Colour of the frame at blend time ``t`` (blue at 0, red at 1)."""
    c = (1.0 - t) * _T0 + t * _T1
    return float(c[0]), float(c[1]), float(c[2])


def _figure(width: float, height: float, dpi: int):
    """A figure drawn by the Agg canvas, outside pyplot (no global backend or figure state)."""
    from tiler.animate.extras import require

    FigureCanvasAgg = require("matplotlib.backends.backend_agg", "the diagnostic plots", "plot").FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path: str, dpi: int) -> None:
    """Save a figure as PNG atomically."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)


def frames_png(frames: Sequence[tuple[float, Sequence[Complex]]], path: str, *, size: int = 800) -> None:
    """The blend drawing as a PNG: the unit circle and every frame's curves, coloured by t.

    Parameters
    ----------
    frames : sequence of (t, curves)
        Each frame's blend time and its closed curves (complex vertex arrays).
    path : str
        Output PNG file.
    size : int
        Image width and height in pixels.
    """
    dpi = 100
    fig = _figure(size / dpi, size / dpi, dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    s = np.linspace(0, 2 * np.pi, 721)
    ax.plot(np.cos(s), np.sin(s), color="0.2", lw=1.0)
    for t, curves in frames:
        for z in curves:
            z = np.append(z, z[:1])
            ax.plot(z.real, z.imag, color=ramp(t), lw=1.2)
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_aspect("equal")
    ax.axis("off")
    _save(fig, path, dpi)


def curvature_series(blenders: Sequence, targets: Sequence[Complex], ts: Sequence[float]) -> NDArray[np.float64]:
    """``‖κ_t − κ_target‖₂`` (all curves of the network together) at each t, for one method's blenders."""
    from core.correspond import curvature_profile

    k1 = np.concatenate([curvature_profile(z) for z in targets])
    out = []
    for t in ts:
        try:
            kt = np.concatenate([curvature_profile(b.at(float(t)).vertices) for b in blenders])
        except ValueError:  # a frame that cannot be closed leaves a gap in the plot
            out.append(np.nan)
            continue
        out.append(float(np.linalg.norm(kt - k1)))
    return np.asarray(out)


def diagnostics_png(
    sources: Sequence[Complex],
    targets: Sequence[Complex],
    path: str,
    *,
    t_mid: float = 0.5,
    samples: int = 21,
) -> dict:
    """The paper's figs. 6–7 for both algorithms, as one PNG.

    Left: geodesic curvature along the curve (vertex index) of the in-between curves at ``t_mid``
    by Algorithm 1 ("angle") and Algorithm 2 ("curvature"), against the target's (fig. 6).
    Right: ``‖κ_t − κ_target‖`` over t for both methods (fig. 7). Network curves are concatenated.

    Returns
    -------
    dict
        ``{"t": [...], "angle": [...], "curvature": [...]}``, the plotted norms (NaN where a frame
        could not be closed).
    """
    from core.blend import Blender
    from core.correspond import curvature_profile

    ts = np.linspace(0.0, 1.0, samples)
    colours = {"angle": "tab:red", "curvature": "tab:blue"}
    norms: dict = {"t": ts.tolist()}
    fig = _figure(12, 4.5, 100)
    ax0, ax1 = fig.subplots(1, 2)
    k1 = np.concatenate([curvature_profile(z) for z in targets])
    ax0.plot(k1, color="k", lw=1.4, label="target")
    for method in METHODS:
        blenders = [Blender(s, g, method=method) for s, g in zip(sources, targets)]
        try:
            km = np.concatenate([curvature_profile(b.at(t_mid).vertices) for b in blenders])
            label = f"{method} (Alg. {1 if method == 'angle' else 2}), t = {t_mid:g}"
            ax0.plot(km, color=colours[method], lw=1.0, label=label)
        except ValueError:
            pass
        series = curvature_series(blenders, targets, ts)
        norms[method] = series.tolist()
        ax1.plot(ts, series, "o-", ms=3, color=colours[method], label=f"{method} (Alg. {1 if method == 'angle' else 2})")
    ax0.set_xlabel("vertex index")
    ax0.set_ylabel("geodesic curvature κ")
    ax0.set_title("curvature of the in-between curve vs the target (fig. 6)")
    ax0.legend(fontsize=8)
    ax1.set_xlabel("t")
    ax1.set_ylabel("‖κ_t − κ_target‖")
    ax1.set_title("distance to the target's curvature over t (fig. 7)")
    ax1.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path, 100)
    return norms

"""Frame inputs shared by the GPU renderer and the SVG writer: motifs, tiles, view, plan options.

Both back ends take the same arguments (a motif as curves or :class:`core.Blend` objects, tiles
as :class:`tiler.Tiles` or anything with ``a``/``b`` or ``matrices``, a view as a matrix or an
object with ``.matrix``) and normalise them here, so they draw the same picture from the same input.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from tiler.render import lod
from tiler.render.style import Style

__all__ = ["as_curves", "as_view", "plan_options", "tile_fields"]

#: The identity view.
IDENTITY = np.eye(2, dtype=np.complex128)


def as_curves(motifs: Any) -> list[NDArray[np.complex128]]:
    """Normalise a motif argument to a list of closed curves (complex arrays, closed implicitly).

    Accepts one complex array, a list of them (a network), or objects with a ``vertices``
    attribute (e.g. :class:`core.blend.Blend`).

    Raises
    ------
    ValueError
        For an empty motif, a curve with fewer than 3 vertices, non-finite values or points
        outside the open unit disc.
    """
    if hasattr(motifs, "vertices"):
        motifs = motifs.vertices
    if isinstance(motifs, np.ndarray) and (
        motifs.ndim == 1 or (motifs.ndim == 2 and motifs.shape[1] == 2 and not np.iscomplexobj(motifs))
    ):
        motifs = [motifs]  # one curve: complex (n,) or real (n, 2)
    curves = []
    for k, c in enumerate(motifs):
        if hasattr(c, "vertices"):
            c = c.vertices
        arr = np.asarray(c)
        if arr.ndim == 2 and arr.shape[1] == 2 and not np.iscomplexobj(arr):
            arr = arr[:, 0] + 1j * arr[:, 1]
        arr = np.asarray(arr, dtype=np.complex128).ravel()
        if len(arr) < 3:
            raise ValueError(f"motif curve {k} has {len(arr)} vertices; a closed curve needs at least 3")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"motif curve {k} has non-finite vertices")
        if np.max(np.abs(arr)) >= 1.0:
            raise ValueError(f"motif curve {k} leaves the open unit disc (max |z| = {np.max(np.abs(arr)):.6g})")
        curves.append(arr)
    if not curves:
        raise ValueError("the motif has no curves")
    return curves


def tile_fields(tiles: Any) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.bool_], NDArray[np.int64]]:
    """First rows ``a``, ``b`` of the tiles' matrices, reflection flags and colour indices."""
    if hasattr(tiles, "a") and hasattr(tiles, "b"):
        ta = np.asarray(tiles.a, dtype=np.complex128).ravel()
        tb = np.asarray(tiles.b, dtype=np.complex128).ravel()
        if ta.shape != tb.shape:
            raise ValueError(f"tiles.a and tiles.b differ in shape: {ta.shape} vs {tb.shape}")
    else:
        m = np.asarray(tiles.matrices, dtype=np.complex128)
        if m.ndim != 3 or m.shape[1:] != (2, 2):
            raise ValueError(f"tiles.matrices must have shape (N, 2, 2), got {m.shape}")
        ta, tb = m[:, 0, 0], m[:, 0, 1]
    n = len(ta)
    refl = getattr(tiles, "reflected", None)
    refl = np.zeros(n, bool) if refl is None else np.asarray(refl, dtype=bool).reshape(n)
    colors = getattr(tiles, "colors", None)
    colors = np.zeros(n, np.int64) if colors is None else np.asarray(colors, dtype=np.int64).reshape(n)
    return ta, tb, refl, colors


def plan_options(size: tuple[int, int], style: Style) -> dict:
    """The keyword arguments of :func:`tiler.render.lod.plan` for an image of ``size`` in ``style``."""
    radius, center = lod.disc_geometry(size, style.margin_px)
    return {
        "disc_px": radius,
        "center_px": center,
        "size": tuple(size),
        "min_px": style.min_tile_px,
        "lod_px": style.lod_px,
        "line_width": style.line_width if style.outlines else 0.0,
    }


def as_view(view: Any, tiles: Any) -> NDArray[np.complex128]:
    """The view matrix: ``view`` (a matrix or an object with ``.matrix``), else ``tiles.view``, else I."""
    if view is None:
        view = getattr(tiles, "view", None)
    if view is None:
        return IDENTITY
    return np.asarray(getattr(view, "matrix", view), dtype=np.complex128)

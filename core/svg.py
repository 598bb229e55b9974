"""SVG import with svgelements: every closed subpath of a drawing becomes one curve.

Paths, polygons, polylines, circles, ellipses and rects are read with all transforms (nested
groups included) applied. Each subpath is sampled finely — every segment (line, Bézier, arc) at
a number of points proportional to its length, at least :data:`MIN_POINTS_PER_SEGMENT` — so that
the later resampling by hyperbolic arc length (:func:`core.resample`) is exact on the drawn
curve to within that sampling. Coordinates are returned with y pointing *up* (``x − i y`` of the
SVG user coordinates), so a drawing keeps its upright look in the disc; fit it there with
:func:`core.fit_to_disc`.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from typing import IO

import numpy as np
from numpy.typing import NDArray

__all__ = ["load_svg", "parse_svg", "count_curves", "MAX_CURVES"]

Complex = NDArray[np.complex128]

#: Points per subpath (spread over its segments by length) when sampling Bézier segments.
POINTS_PER_PATH = 4000
MIN_POINTS_PER_SEGMENT = 8
#: At most this many curves (closed subpaths) per drawing: each is blended and drawn on its own.
MAX_CURVES = 2000
#: Points sampled over a whole drawing at most; a drawing of many curves samples each more coarsely
#: (never below :data:`MIN_POINTS_PER_PATH`), so memory stays bounded (64 MB of complex128).
POINTS_BUDGET = 4_000_000
MIN_POINTS_PER_PATH = 256
#: Points at which a curved segment is evaluated to measure its length.
LENGTH_SAMPLES = 64

#: Shape elements whose every one makes at least one curve.
_SHAPE_TAGS = frozenset({"path", "rect", "circle", "ellipse", "polygon", "polyline", "line"})
#: NaN and infinity in coordinates or path data (svgelements drops the rest of such a path).
_NON_FINITE = re.compile(r"(?i)(?<![a-z])(nan|inf(inity)?)(?![a-z])")
_EXPONENT = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)[eE][-+]?\d+")


def _segment_length(seg) -> float:
    """Euclidean length of one drawn segment, measured as a fine polyline.

    svgelements' own ``length()`` of Bézier curves and arcs falls back on a bare ``except:`` that
    swallows KeyboardInterrupt (Ctrl-C while loading a drawing would be ignored); the length only
    spreads the samples over the segments, so a 64-point polyline (relative error ~1e-4 on smooth
    curves) is plenty.
    """
    import svgelements as se

    if isinstance(seg, (se.Line, se.Close)):
        return abs(complex(*seg.end) - complex(*seg.start))
    xy = np.asarray(seg.npoint(np.linspace(0.0, 1.0, LENGTH_SAMPLES + 1)), dtype=np.float64)
    return float(np.sum(np.hypot(np.diff(xy[:, 0]), np.diff(xy[:, 1]))))


def _subpath_length(subpath) -> float:
    import svgelements as se

    return sum(
        _segment_length(seg)
        for seg in subpath
        if not isinstance(seg, se.Move) and seg.start is not None and seg.end is not None
    )


def count_curves(source: str | os.PathLike | IO) -> int:
    """Number of shape elements in an SVG document, read without building or sampling any of them.

    A lower bound of the curves :func:`parse_svg` finds (a path may hold several subpaths), cheap
    enough to refuse a drawing of a million shapes in seconds. ValueError if it is not XML.
    """
    count = 0
    try:
        for _event, elem in ET.iterparse(source, events=("end",)):
            if elem.tag.rpartition("}")[2] in _SHAPE_TAGS:
                count += 1
            elem.clear()
    except ET.ParseError as exc:
        raise ValueError(f"not a readable SVG file ({exc})") from None
    return count


def _sample_subpath(subpath, density: float) -> tuple[Complex, bool]:
    """Sample one subpath's drawn segments; returns (points, closed)."""
    import svgelements as se

    chunks: list[Complex] = []
    start = None
    closed = False
    for seg in subpath:
        if isinstance(seg, se.Move):
            start = seg.end
            continue
        if seg.start is None or seg.end is None:
            continue
        if isinstance(seg, se.Close):
            closed = True
        length = _segment_length(seg)
        if length == 0.0:
            continue
        if isinstance(seg, (se.Line, se.Close)):
            count = max(2, int(np.ceil(length * density)))
        else:
            count = max(MIN_POINTS_PER_SEGMENT, int(np.ceil(length * density)))
        t = np.linspace(0.0, 1.0, count + 1)[:-1]  # each segment's end is the next one's start
        xy = np.asarray(seg.npoint(t), dtype=np.float64)
        chunks.append(xy[:, 0] - 1j * xy[:, 1])
    if not chunks:
        return np.zeros(0, dtype=np.complex128), closed
    z = np.concatenate(chunks)
    last = subpath[-1]
    if last.end is not None:
        end = complex(last.end[0], -last.end[1])
        if start is not None and not closed:
            first = complex(start[0], -start[1])
            span = max(float(np.ptp(z.real)), float(np.ptp(z.imag)), 1e-300)
            closed = abs(end - first) <= 1e-9 * span  # drawn back to its start without a "Z"
        if not closed:
            z = np.append(z, end)
    return z, closed


def parse_svg(source: str | os.PathLike | IO, *, close_open: bool = False, label: str | None = None) -> list[Complex]:
    """Like :func:`load_svg`, reading from a path or an open text/binary stream."""
    import svgelements as se

    name = label or (os.fspath(source) if isinstance(source, (str, os.PathLike)) else "<svg stream>")
    if isinstance(source, (str, os.PathLike)):
        try:
            shapes = count_curves(source)
        except ValueError as exc:
            raise ValueError(f"{name}: {exc}") from None
        except OSError as exc:
            raise ValueError(f"{name}: cannot read SVG file ({exc.strerror or exc})") from None
        if shapes > MAX_CURVES:
            raise ValueError(
                f"{name}: {shapes:,} shapes, more than the {MAX_CURVES:,} curves a drawing may have "
                "(core.svg.MAX_CURVES); simplify or merge the drawing"
            )
    try:
        svg = se.SVG.parse(source)
    except (ET.ParseError, ValueError, TypeError, AttributeError, IndexError) as exc:
        raise ValueError(f"{name}: not a readable SVG file ({exc})") from None
    except OSError as exc:
        raise ValueError(f"{name}: cannot read SVG file ({exc.strerror or exc})") from None
    if not isinstance(svg, se.SVG):
        raise ValueError(f"{name}: not an SVG document")
    curves: list[Complex] = []
    # count every curve before sampling any: bounded work, and the points budget shared out
    shapes: list[tuple[int, object, list]] = []
    index = -1
    total = 0
    for element in svg.elements():
        if not isinstance(element, se.Shape):
            continue
        if isinstance(element, se.SimpleLine):
            index += 1
            if not close_open:
                raise ValueError(f"{name}: path {index} (a <line>) is open; closed curves only")
            continue
        index += 1
        _check_finite(element, name, index)
        path = se.Path(element)
        path.reify()  # bake every transform into the coordinates
        subpaths = [se.Path(sub) for sub in path.as_subpaths()]
        total += len(subpaths)
        if total > MAX_CURVES:
            raise ValueError(
                f"{name}: more than the {MAX_CURVES:,} curves a drawing may have (core.svg.MAX_CURVES); "
                "simplify or merge the drawing"
            )
        shapes.append((index, element, subpaths))
    per_path = max(MIN_POINTS_PER_PATH, min(POINTS_PER_PATH, POINTS_BUDGET // max(total, 1)))
    for index, element, subpaths in shapes:
        for j, sub in enumerate(subpaths):
            if len(sub) == 0:
                continue
            sub_len = _subpath_length(sub)
            where = f"path {index}" + (f", subpath {j}" if len(subpaths) > 1 else "")
            if not np.isfinite(sub_len):
                raise ValueError(f"{name}: {where} has a coordinate that is not a finite number (NaN or infinity)")
            if sub_len == 0.0:
                continue
            density = per_path / max(sub_len, 1e-300)
            z, closed = _sample_subpath(sub, density)
            if not closed and not close_open:
                raise ValueError(f"{name}: {where} is open; closed curves only (or close open paths explicitly)")
            if np.unique(z).size < 3:
                raise ValueError(f"{name}: {where} is degenerate (fewer than 3 distinct points)")
            span = max(float(np.ptp(z.real)), float(np.ptp(z.imag)))
            area = 0.5 * abs(float(np.sum(np.imag(np.conj(z) * np.roll(z, -1)))))
            if area <= 1e-12 * span * span:
                raise ValueError(f"{name}: {where} is degenerate (encloses no area)")
            curves.append(z)
    if not curves:
        raise ValueError(f"{name}: no closed path in the drawing")
    return curves


def _check_finite(element, name: str, index: int) -> None:
    """Refuse NaN or infinite coordinates, which svgelements silently drops (with the rest of the path)."""
    values = getattr(element, "values", None) or {}
    for key in ("d", "points", "x", "y", "width", "height", "cx", "cy", "r", "rx", "ry", "transform"):
        text = values.get(key)
        if isinstance(text, str) and (
            _NON_FINITE.search(text) or any(not np.isfinite(float(x)) for x in _EXPONENT.findall(text))
        ):
            raise ValueError(
                f"{name}: path {index} has a coordinate that is not a finite number (NaN or infinity) "
                f"in its {key!r} attribute"
            )


def load_svg(path: str | os.PathLike, *, close_open: bool = False) -> list[Complex]:
    """Read the closed curves of an SVG file.

    Parameters
    ----------
    path : str or path-like
        The SVG file.
    close_open : bool
        Close an open subpath with a straight edge back to its start instead of rejecting it.

    Returns
    -------
    list of ndarray of complex
        One densely sampled polyline per closed subpath, in document order, in the drawing's
        coordinates with y up (no closing duplicate point). Several curves form a network.

    Raises
    ------
    ValueError
        If the file cannot be read or is not SVG, a subpath is open (naming the file and the path
        index, counting shape elements from 0 in document order), a subpath is degenerate, or the
        drawing has no closed path at all.
    """
    name = os.fspath(path)
    if not os.path.isfile(name):
        raise ValueError(f"{name}: no such SVG file")
    return parse_svg(name, close_open=close_open, label=name)

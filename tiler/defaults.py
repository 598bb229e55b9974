"""Built-in defaults and size limits, shared by the scene model, the library API and the command line.

Values here are what a user gets when neither a flag nor a scene file says otherwise; the
command line shows them in its help texts, the scene model fills them in.
"""

from __future__ import annotations

import os
from typing import Any

from core.fit import SYMMETRIES
from core.validate import METHODS

__all__ = [
    "DEFAULTS", "ALIGNS", "METHODS", "SYMMETRIES", "VIDEO_SIZE", "STILL_SIZE", "MAX_SIDE", "parse_size", "split_size",
    "check_still_memory", "available_memory",
]

#: Built-in defaults, used where neither a flag nor a scene file gives a value.
DEFAULTS: dict[str, Any] = {
    "source": "bat",
    "target": "butterfly",
    "method": "angle",
    "n": 256,
    "p": 7,
    "q": 3,
    "symmetry": "tile",
    "size": (1024, 1024),
    "t": 0.5,
    # correspondence of each curve pair (core.correspond): corners map to corners (core.align)
    "align": "features",
}
#: The correspondences a scene or a flag may name (core.correspond's ``align``).
ALIGNS = ("shift", "features")

#: Image sizes when the scene gives none: videos, and stills (PNG or SVG).
VIDEO_SIZE = (1280, 720)
STILL_SIZE = (1024, 1024)

#: Largest image side in pixels. Stills beyond the GL's framebuffer are drawn in windows and
#: stitched (:mod:`tiler.render.tiled`), so the real bound is memory: see :func:`check_still_memory`.
MAX_SIDE = 65536

#: Memory a still needs besides its pixels (windows, read-back, encoder), in bytes.
_STILL_OVERHEAD = 256 << 20


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (Linux ``MemAvailable``), or None if unknown."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def still_memory(size: tuple[int, int], supersample: int = 1) -> int:
    """Bytes a still of ``size`` needs: the RGBA image twice (stitched, and the PNG encoder's
    copy) plus the windows (4096² at ``supersample``² pixels each, float blocks) and a margin."""
    w, h = size
    window = min(w * supersample, 4096) * min(h * supersample, 4096)
    return 2 * 4 * w * h + window * 4 * (1 + 4 * (supersample > 1)) + _STILL_OVERHEAD


def check_still_memory(size: tuple[int, int], supersample: int = 1, available: int | None = None) -> None:
    """Refuse, in one line naming a size that fits, a still larger than the memory available."""
    w, h = size
    if not (0 < w <= MAX_SIDE and 0 < h <= MAX_SIDE):
        raise ValueError(f"size {w}x{h} out of range (1..{MAX_SIDE} per side)")
    available = available_memory() if available is None else available
    need = still_memory(size, supersample)
    if available is None or need <= available:
        return
    scale = ((available - _STILL_OVERHEAD) / max(need - _STILL_OVERHEAD, 1)) ** 0.5 if available > _STILL_OVERHEAD else 0.0
    fw, fh = (max(int(v * scale * 0.95) // 16 * 16, 16) for v in (w, h))
    raise ValueError(
        f"a {w}x{h} still needs {need / 1e9:.1f} GB of memory and {available / 1e9:.1f} GB is available: "
        f"{fw}x{fh} would fit"
    )


def split_size(text: str) -> tuple[int, int]:
    """Split ``WxH`` (e.g. ``1280x720``) into two ints, without a range check; ValueError if malformed."""
    try:
        w, h = (int(part) for part in str(text).lower().split("x"))
    except ValueError:
        raise ValueError(f"size must look like 1280x720, got {text!r}") from None
    return w, h


def parse_size(text: str) -> tuple[int, int]:
    """Parse ``WxH`` (e.g. ``1280x720``) into ``(width, height)``; ValueError if malformed or out of range."""
    w, h = split_size(text)
    if w <= 0 or h <= 0 or w > MAX_SIDE or h > MAX_SIDE:
        raise ValueError(f"size {text!r} out of range (1..{MAX_SIDE} per side)")
    return w, h

"""Built-in defaults and size limits, shared by the scene model, the library API and the command line.

Values here are what a user gets when neither a flag nor a scene file says otherwise; the
command line shows them in its help texts, the scene model fills them in.
"""

from __future__ import annotations

from typing import Any

from core.fit import SYMMETRIES
from core.validate import METHODS

__all__ = ["DEFAULTS", "METHODS", "SYMMETRIES", "VIDEO_SIZE", "STILL_SIZE", "MAX_SIDE", "parse_size", "split_size"]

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
}

#: Image sizes when the scene gives none: videos, and stills (PNG or SVG).
VIDEO_SIZE = (1280, 720)
STILL_SIZE = (1024, 1024)

#: Largest image side in pixels (the offscreen framebuffer's limit).
MAX_SIDE = 16384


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

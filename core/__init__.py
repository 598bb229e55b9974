"""Blending of hyperbolic closed curves (Ikemakhen & Ahanchaou, SGP 2021) on the Poincaré disc.

Pure numpy/scipy: no GL, window or video import anywhere in ``core``.
"""

from __future__ import annotations

from core import disc

__all__ = ["disc"]

"""Crater measures.

Crater size (seed §3.5)
-----------------------
The fraction of bed disks that moved more than 0.1 r (r the bed disks' radius) from where
they started: crater size = (number of affected disks) / (number of disks).
"""

from __future__ import annotations

import numpy as np


def displaced(x0, y0, x, y, radius, threshold=0.1):
    """Boolean mask of disks that moved more than ``threshold`` × radius from their start
    (seed §3.5: "affected" if moved more than 0.1 r)."""
    d = np.hypot(np.asarray(x) - np.asarray(x0), np.asarray(y) - np.asarray(y0))
    return d > threshold * np.asarray(radius)


def crater_size(x0, y0, x, y, radius, threshold=0.1):
    """Crater size = (number of bed disks displaced by more than 0.1 r) / (number of bed
    disks), seed §3.5.  Pass the bed disks only (not the projectile)."""
    m = displaced(x0, y0, x, y, radius, threshold)
    if m.size == 0:
        raise ValueError("crater_size needs at least one bed disk")
    return float(np.mean(m))

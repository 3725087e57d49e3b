"""Markdown tables of the reports: how a number and a cell are written."""

from __future__ import annotations

import math

import numpy as np


def fmt(v, nonfinite="-") -> str:
    """A table number: integers as they are, 0 as ``0``, others to 3 significant digits;
    None and non-finite floats as ``nonfinite`` (``None``: written as ``inf``, ``nan``)."""
    if v is None:
        return "-"
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            return str(float(v)) if nonfinite is None else nonfinite
        if v == 0:
            return "0"
        return f"{v:.3g}"
    return str(v)


def cell(text) -> str:
    """Text for a markdown table cell: pipes escaped (a literal | would end the cell), no line
    breaks."""
    return str(text).replace("|", "\\|").replace("\n", " ")

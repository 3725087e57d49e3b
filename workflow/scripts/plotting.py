"""Shared look and helpers of the figure scripts (imported by them; declared as an input of
every figure rule, so a change here redraws the figures)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

#: units of the simulation (box side, light-disk mass, time such that speeds are box lengths
#: per time unit)
UNIT_LENGTH = "L"
UNIT_SPEED = "L/τ"
UNIT_INV_SPEED = "τ/L"
UNIT_ENERGY = r"$m_0 L^2/\tau^2$"

STYLE = {
    "figure.dpi": 110,
    "savefig.dpi": 200,
    "savefig.bbox": "tight",
    "font.size": 10,
    "axes.titlesize": 10,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "legend.frameon": False,
    "axes.grid": True,
    "grid.alpha": 0.25,
    "lines.linewidth": 1.4,
    "errorbar.capsize": 2.5,
}
COLORS = {
    "light": "tab:blue",
    "heavy": "tab:red",
    "all": "0.2",
    "theory": "k",
    "paper": "tab:orange",
}


def setup():
    plt.rcParams.update(STYLE)


def save(fig, outputs):
    """Write the figure to every output file (format from the suffix)."""
    for path in outputs:
        if str(path).endswith((".png", ".pdf", ".svg")):
            fig.savefig(path)
    plt.close(fig)


def sem(a, axis=0):
    """Standard error of the mean over ``axis`` (ddof = 1; NaN when there is one value)."""
    a = np.asarray(a, dtype=np.float64)
    n = np.sum(np.isfinite(a), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.nanstd(a, axis=axis, ddof=1) / np.sqrt(n)


def member_histograms(speeds, bins):
    """Density histogram of each member's speeds: (mean, standard error) over members.

    ``speeds`` is (member, particle); NaN entries (absent disks) are left out.
    """
    h = []
    for row in np.atleast_2d(speeds):
        row = row[np.isfinite(row)]
        counts, _ = np.histogram(row, bins=bins)
        h.append(counts / (row.size * np.diff(bins)))
    h = np.array(h)
    return h.mean(axis=0), sem(h) if h.shape[0] > 1 else np.zeros(h.shape[1])


def bar_histogram(ax, bins, mean, err, color, label):
    """A histogram as steps with error bars at the bin centres."""
    centres = 0.5 * (bins[1:] + bins[:-1])
    ax.stairs(mean, bins, fill=True, color=color, alpha=0.35, label=label)
    ax.errorbar(centres, mean, yerr=err, fmt="none", ecolor=color, elinewidth=0.8)


def headroom(ax, factor=1.55):
    """Room above the data for the legend and notes."""
    lo, hi = ax.get_ylim()
    ax.set_ylim(0, hi * factor)


def draw_disks(ax, x, y, radius, colors, **kw):
    """Disks to scale: an EllipseCollection sized in data units (the axes must be equal)."""
    d = 2.0 * np.asarray(radius)
    coll = EllipseCollection(
        d,
        d,
        np.zeros_like(d),
        units="xy",
        offsets=np.column_stack([x, y]),
        offset_transform=ax.transData,
        facecolors=colors,
        **kw,
    )
    ax.add_collection(coll)
    return coll


def box_axes(ax, width=1.0, height=1.0):
    """Equal aspect, the whole box, its walls drawn."""
    ax.set_aspect("equal")
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.grid(False)
    ax.set_xlabel(f"x [{UNIT_LENGTH}]")
    ax.set_ylabel(f"y [{UNIT_LENGTH}]")

"""The cell grid: its size, its linked lists, and an O(N) overlap check.

Cell width (see ../shared/design/engine.md, "The grid").  A cell must be at least as wide as
the largest diameter of the disks in it, so that any touching pair sits in neighbouring
cells.  In a dilute gas that width is far below the spacing between disks: at the seed's gas
(N = 1000, r = 0.001, φ ≈ 0.003) diameter-sized cells make a disk cross ~90 cells between
collisions.  The width is therefore

    w = max(min(λ/2, 2 s), d_small),   λ = 1/(√8 n d) (mean free path),  s = √(W·H/N),

d_small the largest small diameter, a rule measured in ``benchmarks/bench_engine.py``; a
``cell_factor`` α overrides it with w = max(α s, d_small).  Disks wider than
max(w, 2 × median diameter) are *large*: they stay out of the cell lists, sit in a short list
that every small disk checks, and themselves check the cells that their disk plus one small
diameter covers; so a projectile 25× the bed's radius does not force 25×-wide cells on the bed.

Systems with few disks (and open boundaries) need no grid: every disk checks every other.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .errors import InputError

#: Below this many disks in a walled box, checking all pairs is cheaper than a grid.
NO_GRID_MAX = 12
DEFAULT_CELL_FACTOR = 1.0


def plan_grid(radius, box_width, box_height, boundary, cell_factor=None, use_grid=None):
    """Return (use_grid, nx, ny, large_mask) for a set of radii.

    ``use_grid=None`` decides by the rules above; periodic boxes always use a grid (its
    crossings are what bring the right periodic image into view).
    """
    n = radius.shape[0]
    alpha = DEFAULT_CELL_FACTOR if cell_factor is None else float(cell_factor)
    if not alpha > 0:
        raise InputError(f"cell_factor must be positive, got {cell_factor}")
    if use_grid is None:
        use_grid = boundary == "periodic" or (boundary == "walls" and n > NO_GRID_MAX)
    if boundary == "open" and use_grid:
        raise InputError("an open (unbounded) system has no box to lay a grid on")
    if boundary == "periodic" and not use_grid:
        raise InputError("a periodic box needs the cell grid")
    if not use_grid:
        return False, 1, 1, np.zeros(n, np.bool_)
    d = 2.0 * radius
    d_med = float(np.median(d))
    spacing = math.sqrt(box_width * box_height / n)
    if cell_factor is None:
        # half a mean free path λ = 1/(√8 n d) (Chapman–Enskog, dilute 2D gas), at most two
        # spacings: measured best at φ = 0.003 … 0.3 (benchmarks/bench_engine.py)
        mfp = box_width * box_height / (math.sqrt(8.0) * n * d_med)
        target = min(0.5 * mfp, 2.0 * spacing)
    else:
        target = alpha * spacing
    thresh = max(target, 2.0 * d_med)
    large = d > thresh
    d_small = float(d[~large].max())
    w = max(target, d_small) * (1.0 + 1e-9)
    if boundary == "periodic":
        # a periodic grid needs 3 cells per side (else a neighbour is its own image); few
        # disks would ask for wider cells, but any width down to d_small is correct
        w = max(min(w, box_width / 3.0, box_height / 3.0), d_small * (1.0 + 1e-9))
    nx = max(1, int(box_width // w))
    ny = max(1, int(box_height // w))
    if boundary == "periodic" and (nx < 3 or ny < 3):
        raise InputError(f"periodic box {box_width:g} x {box_height:g} is too small for disks "
                         f"of diameter {d_small:g}: a periodic box must be at least 3 "
                         f"diameters wide")
    return True, nx, ny, large


@njit(cache=True)
def cell_of(x, y, wx, wy, nx, ny):
    cx = int(math.floor(x / wx))
    cy = int(math.floor(y / wy))
    cx = min(max(cx, 0), nx - 1)
    cy = min(max(cy, 0), ny - 1)
    return cx, cy


@njit(cache=True, inline="always")
def list_insert(head, lnk, c, i):
    """Push disk i on cell c's list (lnk[:, 0] next, lnk[:, 1] previous)."""
    h = head[c]
    lnk[i, 0] = h
    lnk[i, 1] = -1
    if h >= 0:
        lnk[h, 1] = i
    head[c] = i


@njit(cache=True, inline="always")
def list_remove(head, lnk, c, i):
    p = lnk[i, 1]
    q = lnk[i, 0]
    if p >= 0:
        lnk[p, 0] = q
    else:
        head[c] = q
    if q >= 0:
        lnk[q, 1] = p


@njit(cache=True)
def _first_overlap(x, y, r, W, H, periodic, tol):
    n = x.shape[0]
    # cells sized by the median diameter: disks above it are checked against everyone
    rs = np.sort(r)
    rmed = rs[n // 2]
    big = 4.0 * rmed
    w = big
    nx = max(1, min(int(W // w), 4096))
    ny = max(1, min(int(H // w), 4096))
    if periodic and (nx < 3 or ny < 3):
        nx = 1
        ny = 1
    wx = W / nx
    wy = H / ny
    start = np.zeros(nx * ny + 1, np.int64)
    cell = np.empty(n, np.int64)
    for i in range(n):
        cx, cy = cell_of(x[i], y[i], wx, wy, nx, ny)
        cell[i] = cx + nx * cy
        start[cell[i] + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    members = np.empty(n, np.int64)
    for i in range(n):
        members[fill[cell[i]]] = i
        fill[cell[i]] += 1
    small_grid = nx > 1 or ny > 1
    for i in range(n):
        if small_grid and 2.0 * r[i] <= big:
            cx = cell[i] % nx
            cy = cell[i] // nx
            for ox in range(-1, 2):
                gx = cx + ox
                if periodic:
                    gx %= nx
                elif gx < 0 or gx >= nx:
                    continue
                for oy in range(-1, 2):
                    gy = cy + oy
                    if periodic:
                        gy %= ny
                    elif gy < 0 or gy >= ny:
                        continue
                    c = gx + nx * gy
                    for k in range(start[c], start[c + 1]):
                        j = members[k]
                        if j <= i or (2.0 * r[j] > big):
                            continue
                        g = _gap(x, y, r, i, j, W, H, periodic, tol)
                        if g > 0.0:
                            return i, j, g
        else:
            for j in range(n):
                if j == i or (j < i and not small_grid):
                    continue
                g = _gap(x, y, r, i, j, W, H, periodic, tol)
                if g > 0.0:
                    return min(i, j), max(i, j), g
    return -1, -1, 0.0


@njit(cache=True, inline="always")
def _gap(x, y, r, i, j, W, H, periodic, tol):
    """Overlap depth relative to σ when beyond ``tol``, else 0."""
    dx = x[j] - x[i]
    dy = y[j] - y[i]
    if periodic:
        dx -= W * np.round(dx / W)
        dy -= H * np.round(dy / H)
    s = r[i] + r[j]
    d2 = dx * dx + dy * dy
    lim = s * (1.0 - tol)
    if d2 < lim * lim:
        return (s - math.sqrt(d2)) / s
    return 0.0


def first_overlap(x, y, radius, W, H, periodic, tol):
    """First pair (i, j, depth/σ) overlapping by more than ``tol``·σ, or (−1, −1, 0)."""
    return _first_overlap(np.ascontiguousarray(x, np.float64), np.ascontiguousarray(y, np.float64),
                          np.ascontiguousarray(radius, np.float64), float(W), float(H),
                          bool(periodic), float(tol))

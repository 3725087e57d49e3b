"""Initial configurations: random and dense packings of disks, the crater start, and their cache.

Methods
-------
*Random sequential addition* (RSA; Rényi 1958, Feder 1980, J. Theor. Biol. 87, 237; the seed's
§2.5): disks are placed one after another at uniformly random centres, and a candidate that
overlaps a placed disk or sticks out of the region is thrown away and drawn again.  Every disk
lies wholly inside the region (xa, xb) × (yc, yd): centres are uniform in
[xa + r, xb − r) × [yc + r, yd − r) (the seed writes [xa − r, xb − r), a slip that would let
disks cross the region's lower edges).  The overlap test looks only at the 3 × 3 cells around the
candidate in a cell grid, so a trial costs O(1).  For two sizes the large disks are placed first
(a late large disk would rarely find room).  RSA jams at φ ≈ 0.547 in 2D (Feder 1980;
Hinrichsen, Feder & Jøssang 1986, J. Stat. Phys. 44, 793) and the number of trials per disk
grows like (φ_J − φ)^-3 on the way, so requests above ``RSA_PHI_MAX = 0.52`` are refused.

*Dense packings* by soft-disk energy minimisation (O'Hern, Silbert, Liu & Nagel 2003, PRE 68,
011306): centres start uniformly random (heavily overlapping), each overlapping pair carries the
harmonic energy ½ (σ_ij − d_ij)² (O'Hern's (ε/2)(1 − d/σ)² with ε = σ_ij², so the stiffness is
1 in every contact) and each wall the energy ½ (r_i − h_i)² for a centre at distance h_i < r_i
from it (soft walls), and the total is minimised by FIRE (Bitzek, Koskinen, Gähler, Moseler &
Gumbsch 2006, PRL 97, 170201) with its standard parameters N_min = 5, f_inc = 1.1, f_dec = 0.5,
α_start = 0.1, f_α = 0.99, unit masses and the semi-implicit Euler step that Guénolé et al.
(2020, Comput. Mater. Sci. 175, 109584) recommend for it.  The minimisation runs at
radii inflated by ``INFLATION = 1e-3`` (relative) and stops as soon as no pair overlaps by more
than half of that inflation, so the hard disks at the true radii have every gap
d_ij − σ_ij ≥ 5e-4 σ_ij (and every wall gap ≥ 5e-4 r_i).  Below jamming the minimum has zero
energy; a minimisation that ends force-balanced with overlaps left is jammed and starts again
from new random centres (at most ``DENSE_ATTEMPTS`` times).  Bidisperse 1:1.4 disks jam near
φ_J ≈ 0.84 in periodic boxes (O'Hern et al. 2003) and lower against walls, so requests above
``DENSE_PHI_MAX = 0.84`` are refused.  Between about 0.82 and 0.84 success depends on N and
the sizes (measured in the unit box with walls, 1:1.4 half and half: N = 10⁴ reaches 0.83 but
not 0.84, N = 1000 reaches 0.82 but not 0.83, N ≤ 300 jams at 0.82; equal disks, which partly
crystallise, reach 0.84 from N = 300 on), and a request that cannot be met ends with a
"jammed" or time-budget error.  Forces use a cell
list (counting sort by cell, each pair once).  The result is a random packing at the requested
φ; it is *not* RSA-distributed.  Walls only: periodic packings are not made here.

``method="auto"`` takes RSA up to φ = ``AUTO_RSA_PHI_MAX`` (0.45) and the dense method above.

Sizes, species, velocities
--------------------------
φ = Σ π r_i² / A, A = (xb − xa)(yd − yc).  Equal disks: r = √(φ A / (π N)).  Two sizes: n_L =
round(f_L N) large disks of radius ρ r_s (``size_ratio`` ρ ≥ 1),
r_s = √(φ A / (π (N − n_L + n_L ρ²))).  Any other radii: ``make_packing(radii=...)``.
Masses: ``mass`` m0 for light disks and ``mass_ratio`` · m0 for n_H = round(f_H N) heavy ones (the
seed's mixture: half m0, half 4 m0).  ``species`` is 0 for light and 1 for heavy disks; when all
masses are equal it is 0 for small and 1 for large disks (so it marks whichever of the two
differs; with both, it follows the mass).  Which disks get the label: ``assign="random"`` draws
a uniformly random set of exactly n disks; ``"alternating"`` spreads them evenly over the index
(disk i is labelled when ⌊(i+1)n/N⌋ > ⌊i n/N⌋, i.e. every odd index for a half).  Positions are
independent of the index either way, so both give well-mixed species.  Velocities:
``"rest"``; ``"speed"``: every disk at speed v0 in a uniformly random direction
(v0 cos θ, v0 sin θ) (the seed's start); ``"maxwell"``: each component normal with variance kT/m
(the 2D Maxwell–Boltzmann law, mean kinetic energy kT per disk).

Random numbers come from ``numpy.random.default_rng`` (PCG64) seeded by
``SeedSequence(seed).spawn(4)``: one stream each for positions, size labels, mass labels and
velocities; so the same seed gives the same positions bit for bit whatever the masses and
velocities, and a time budget never changes a stream (RSA candidates are drawn in batches of
fixed size; FIRE is deterministic).  RSA runs that jam (with few disks and walls this can
happen well below 0.547) start again from an empty region.

The seed's crater start
-----------------------
:func:`crater_bed`: N disks of radius r = (4πN)^-1/2 (φ = 1/2 in (0, 1) × (0, 0.5); r ≈ 8.92e-3 for
N = 1000), at rest, mass 1, species 0, placed by RSA and cached.  :func:`add_projectile` adds the
projectile (radius R, mass M, species 1) at (0.5, 0.75) moving at (0, −v0), after checking that it
fits in the box above the bed.

The cache
---------
Packings are state files under ``results/packings/`` named by what made them
(:func:`packing_path`)::

    n1000_phi0.5_region0-1-0-0.5_rsa_seed1.nc
    n300_phi0.8_region0-1-0-1_dense_seed2_sr1.4_fl0.5.nc
    n1000_phi0.003_region0-1-0-1_rsa_seed1_mr4_fh0.5_speed1.nc

followed, only where they differ from the defaults, by ``_box{W}x{H}``, ``_sr{size_ratio}_fl
{fraction_large}``, ``_mr{mass_ratio}_fh{fraction_heavy}``, ``_m{mass}``, ``_alt`` (alternating
labels) and ``_speed{v0}`` or ``_maxwell{kT}`` (the default velocities are ``rest``).  Numbers
are written in their shortest round-trip decimal form without exponent, so a name parses back
to exactly the request (:func:`parse_packing_path`).  :func:`get_packing` loads the file if it
exists, else makes and writes it (atomically); the file's global attributes record the
provenance (request, radii, generator, method statistics, ``engine.__version__``).

Usage
-----
``python -m engine pack --n 1000 --phi 0.5 --region 0,1,0,0.5 --method rsa --seed 1 --out
bed.nc`` places 1000 equal disks at φ = 0.5 in the lower half of the unit box by RSA.
Options: ``--box W,H``; ``--size-ratio 1.4 --fraction-large 0.5`` for two sizes; ``--mass 1
--mass-ratio 4 --fraction-heavy 0.5`` for two masses; ``--assign random|alternating``;
``--velocities rest|speed|maxwell`` with ``--v0`` or ``--kT``; ``--method auto|rsa|dense``;
``--time-budget SECONDS`` (default 120).  ``python -m engine pack --n 10000 --phi 0.8
--size-ratio 1.4 --method dense --seed 1 --out dense.nc`` makes a dense bidisperse packing.
``python -m engine crater --bed bed.nc --mass 25 --radius-ratio 5 --v0 5 --out crater.nc``
adds the seed's projectile (mass M, radius R = ratio × bed radius, or ``--radius R``) at
(0.5, 0.75) moving down at v0; ``--n 1000 --seed 1`` instead of ``--bed`` takes the bed from
the cache (``--cache-root``, default ``results/packings``), making it there first if needed.
A bad request exits with status 2 after one line ``error: ...`` and writes nothing.
"""

from __future__ import annotations

import dataclasses
import math
import operator
import re
import time
from pathlib import Path

import numpy as np
from numba import njit

from . import __version__, source_hash
from .errors import InputError
from .state import State, make_state, read_state, write_state

RSA_PHI_MAX = 0.52
DENSE_PHI_MAX = 0.84
AUTO_RSA_PHI_MAX = 0.45
INFLATION = 1e-3
DENSE_ATTEMPTS = 10
DEFAULT_TIME_BUDGET = 120.0
DEFAULT_ROOT = "results/packings"
CRATER_PHI = 0.5
CRATER_REGION = (0.0, 1.0, 0.0, 0.5)
CRATER_POSITION = (0.5, 0.75)

METHODS = ("auto", "rsa", "dense")
VELOCITIES = ("rest", "speed", "maxwell")
ASSIGNS = ("random", "alternating")
GENERATOR = ("numpy.random.default_rng(PCG64) on SeedSequence(seed).spawn(4): "
             "positions, size labels, mass labels, velocities")

# RSA candidates per batch: fixed, so that the random stream never depends on timing.
_RSA_BATCH = 1 << 15
# Rejections in a row after which an RSA run counts as jammed (P = (1 − p)^1e6 is negligible
# unless the free area fraction p is below ~1e-5, far past what φ ≤ 0.52 leaves).
_RSA_STALL = 1_000_000
# FIRE steps between time-budget checks: ~2e6 disk-steps (about a second or less).
_FIRE_WORK = 2_000_000
# FIRE parameters (Bitzek et al. 2006); the time unit is sqrt(m/k) = 1 (unit mass and stiffness).
_FIRE_NMIN = 5
_FIRE_FINC = 1.1
_FIRE_FDEC = 0.5
_FIRE_ALPHA0 = 0.1
_FIRE_FALPHA = 0.99
_FIRE_DT0 = 0.05
_FIRE_DTMAX = 0.5
_FIRE_DTMIN = 1e-4


# ============================================================================= kernels

@njit(cache=True)
def _cell_index(v, v0, inv_w, nc):
    # Clamping keeps a centre that a soft wall let stray outside in the edge cell; it never
    # puts two disks further apart in cells than they are in space, so no close pair is lost.
    t = (v - v0) * inv_w
    if t < 0.0:
        return 0
    c = int(t)
    return c if c < nc else nc - 1


@njit(cache=True)
def _bucket(x, y, x0, y0, wx, wy, nx, ny, start, order, cell):
    """Counting sort by cell: afterwards the disks of cell c are order[start[c]:start[c+1]].

    Cells are numbered row by row (c = iy·nx + ix), so the three cells of a row segment are
    one contiguous run of ``order``.
    """
    n = x.shape[0]
    ncell = nx * ny
    ix_w = 1.0 / wx
    iy_w = 1.0 / wy
    start[:] = 0
    for i in range(n):
        c = _cell_index(y[i], y0, iy_w, ny) * nx + _cell_index(x[i], x0, ix_w, nx)
        cell[i] = c
        start[c + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    # Filling from the back with a pre-decrement leaves start[c + 1] at the first slot of
    # cell c; shifting down by one restores the offsets without a second work array.
    for i in range(n - 1, -1, -1):
        c = cell[i]
        start[c + 1] -= 1
        order[start[c + 1]] = i
    for c in range(ncell):
        start[c] = start[c + 1]
    start[ncell] = n


@njit(cache=True, inline="always")
def _half_shell(c, cx, cy, nx, ny, start):
    """Slot ranges holding the neighbours of cell c that come after it: the rest of c and the
    cell to its right (one run), and the three cells of the row above (one run)."""
    hi1 = start[c + 2] if cx + 1 < nx else start[c + 1]
    if cy + 1 < ny:
        up = (cy + 1) * nx
        lo2 = start[up + max(cx - 1, 0)]
        hi2 = start[up + min(cx + 1, nx - 1) + 1]
    else:
        lo2 = 0
        hi2 = 0
    return hi1, lo2, hi2


@njit(cache=True)
def _gather(order, x, y, r, xs, ys, rs):
    # disks in cell order: the pair loops then read neighbouring memory
    for a in range(order.shape[0]):
        i = order[a]
        xs[a] = x[i]
        ys[a] = y[i]
        rs[a] = r[i]


@njit(cache=True)
def _closest_pair(x, y, radius, x0, y0, wx, wy, nx, ny, start, order, cell, work):
    """Return (i, j, min d_ij / (r_i + r_j)) over all pairs in neighbouring cells.

    Cells must be at least as wide as the largest diameter; pairs further apart than a cell
    have a ratio above 1 and are not looked at.  (-1, -1, inf) if no pair is that close.
    """
    _bucket(x, y, x0, y0, wx, wy, nx, ny, start, order, cell)
    xs = work[0]
    ys = work[1]
    rs = work[2]
    _gather(order, x, y, radius, xs, ys, rs)
    best2 = np.inf
    ba = -1
    bb = -1
    for cy in range(ny):
        for cx in range(nx):
            c = cy * nx + cx
            hi1, lo2, hi2 = _half_shell(c, cx, cy, nx, ny, start)
            for a in range(start[c], start[c + 1]):
                for t in range(a + 1, hi1 + hi2 - lo2):
                    b = t if t < hi1 else t - hi1 + lo2  # past the first run: the second
                    dx = xs[b] - xs[a]
                    dy = ys[b] - ys[a]
                    s = rs[a] + rs[b]
                    q = (dx * dx + dy * dy) / (s * s)
                    if q < best2:
                        best2 = q
                        ba = a
                        bb = b
    if ba < 0:
        return -1, -1, np.inf
    i = order[ba]
    j = order[bb]
    return min(i, j), max(i, j), math.sqrt(best2)


@njit(cache=True)
def _rsa_kernel(u, order, radius, x, y, k, fails, stall, x0, x1, y0, y1, wx, wy, nx, ny, head,
                nxt):
    """Place disks order[k], order[k+1], ... from the candidates u.

    Candidate c is (u[2c], u[2c+1]) in [0, 1)², mapped to [x0 + r, x1 − r) × [y0 + r, y1 − r).
    It is accepted when every placed disk j in the 3 × 3 cells around it has d² > (r + r_j)²
    (cells are at least as wide as the largest diameter, so no disk further away can touch).
    Placed disks are kept in per-cell linked lists (head, nxt).  Stops early when ``fails``,
    the count of rejections in a row, reaches ``stall``.  Returns (k, candidates used, fails).
    """
    n = order.shape[0]
    m = u.shape[0] // 2
    ix_w = 1.0 / wx
    iy_w = 1.0 / wy
    c = 0
    while c < m and k < n and fails < stall:
        i = order[k]
        r = radius[i]
        xc = x0 + r + u[2 * c] * (x1 - x0 - 2.0 * r)
        yc = y0 + r + u[2 * c + 1] * (y1 - y0 - 2.0 * r)
        c += 1
        # rounding must not carry a centre past the last allowed value
        if xc > x1 - r:
            xc = x1 - r
        if yc > y1 - r:
            yc = y1 - r
        ix = _cell_index(xc, x0, ix_w, nx)
        iy = _cell_index(yc, y0, iy_w, ny)
        ok = True
        for jy in range(max(iy - 1, 0), min(iy + 2, ny)):
            for jx in range(max(ix - 1, 0), min(ix + 2, nx)):
                j = head[jy * nx + jx]
                while j >= 0:
                    dx = xc - x[j]
                    dy = yc - y[j]
                    s = r + radius[j]
                    if dx * dx + dy * dy <= s * s:
                        ok = False
                        break
                    j = nxt[j]
                if not ok:
                    break
            if not ok:
                break
        if ok:
            x[i] = xc
            y[i] = yc
            cc = iy * nx + ix
            nxt[i] = head[cc]
            head[cc] = i
            k += 1
            fails = 0
        else:
            fails += 1
    return k, c, fails


@njit(cache=True, inline="always")
def _wall(h, r, rc):
    # push of one soft wall on a centre at distance h, its energy, and whether it is close
    if h < r:
        return r - h, 0.5 * (r - h) * (r - h), 1 if h < rc else 0
    return 0.0, 0.0, 0


@njit(cache=True)
def _soft_forces(x, y, rad, cf, x0, x1, y0, y1, wx, wy, nx, ny, start, order, cell, work,
                 fx, fy):
    """Harmonic soft-disk forces F = −∇U, U = Σ_pairs ½(σ_ij − d_ij)² + Σ_walls ½(r_i − h_i)².

    Returns (U, n_close, max |F_i|), n_close counting contacts (pairs and walls) with
    d < cf · σ_ij (or h < cf · r_i): the ones that would still be too close once the
    inflation is taken off.  ``work`` is a (5, N) scratch array.
    """
    n = x.shape[0]
    _bucket(x, y, x0, y0, wx, wy, nx, ny, start, order, cell)
    xs = work[0]
    ys = work[1]
    rs = work[2]
    gx = work[3]
    gy = work[4]
    _gather(order, x, y, rad, xs, ys, rs)
    energy = 0.0
    nclose = 0
    for a in range(n):
        r = rs[a]
        rc = r * cf
        f1, e1, k1 = _wall(xs[a] - x0, r, rc)
        f2, e2, k2 = _wall(x1 - xs[a], r, rc)
        f3, e3, k3 = _wall(ys[a] - y0, r, rc)
        f4, e4, k4 = _wall(y1 - ys[a], r, rc)
        gx[a] = f1 - f2
        gy[a] = f3 - f4
        energy += e1 + e2 + e3 + e4
        nclose += k1 + k2 + k3 + k4
    for cy in range(ny):
        for cx in range(nx):
            c = cy * nx + cx
            hi1, lo2, hi2 = _half_shell(c, cx, cy, nx, ny, start)
            for a in range(start[c], start[c + 1]):
                xa = xs[a]
                ya = ys[a]
                ra = rs[a]
                for t in range(a + 1, hi1 + hi2 - lo2):
                    b = t if t < hi1 else t - hi1 + lo2  # past the first run: the second
                    dx = xs[b] - xa
                    dy = ys[b] - ya
                    s = ra + rs[b]
                    d2 = dx * dx + dy * dy
                    if d2 < s * s:
                        d = math.sqrt(d2)
                        ov = s - d
                        energy += 0.5 * ov * ov
                        if d < s * cf:
                            nclose += 1
                        if d > 0.0:
                            ux = dx / d
                            uy = dy / d
                        else:  # coincident centres: any direction separates them
                            ux = 1.0
                            uy = 0.0
                        gx[a] -= ov * ux
                        gy[a] -= ov * uy
                        gx[b] += ov * ux
                        gy[b] += ov * uy
    f2max = 0.0
    for a in range(n):
        i = order[a]
        fx[i] = gx[a]
        fy[i] = gy[a]
        g = gx[a] * gx[a] + gy[a] * gy[a]
        if g > f2max:
            f2max = g
    return energy, nclose, math.sqrt(f2max)


@njit(cache=True)
def _fire(x, y, vx, vy, fx, fy, rad, cf, x0, x1, y0, y1, wx, wy, nx, ny, start, order, cell,
          work, fs, nsteps, ftol):
    """Up to ``nsteps`` FIRE steps (Bitzek et al. 2006) on the soft-disk energy.

    Each step: P = F·v; if P > 0, v ← (1 − α) v + α |v| F/|F| and, after more than N_min such
    steps in a row, Δt ← min(f_inc Δt, Δt_max), α ← f_α α; if P < 0, v ← 0, Δt ← f_dec Δt,
    α ← α_start.  Then a semi-implicit Euler step v ← v + Δt F, x ← x + Δt v (unit masses).
    ``fs`` = [Δt, α, steps since P < 0, total steps] carries FIRE's state between calls, and
    fx, fy must hold the forces at x, y on entry.  Returns (status, n_close, max |F|, U):
    status 1 = no contact is closer than cf · σ (done), 2 = forces balanced with contacts
    left (jammed: max |F| < ftol), 0 = neither yet.
    """
    n = x.shape[0]
    dt = fs[0]
    alpha = fs[1]
    npos = int(fs[2])
    steps = int(fs[3])
    status = 0
    nclose = -1
    fmax = np.inf
    energy = np.inf
    for _ in range(nsteps):
        p = 0.0
        vv = 0.0
        ff = 0.0
        for i in range(n):
            p += fx[i] * vx[i] + fy[i] * vy[i]
            vv += vx[i] * vx[i] + vy[i] * vy[i]
            ff += fx[i] * fx[i] + fy[i] * fy[i]
        if p > 0.0:
            scale = alpha * math.sqrt(vv / ff) if ff > 0.0 else 0.0
            for i in range(n):
                vx[i] = (1.0 - alpha) * vx[i] + scale * fx[i]
                vy[i] = (1.0 - alpha) * vy[i] + scale * fy[i]
            if npos > _FIRE_NMIN:
                dt = min(dt * _FIRE_FINC, _FIRE_DTMAX)
                alpha *= _FIRE_FALPHA
            npos += 1
        elif p < 0.0:
            npos = 0
            dt = max(dt * _FIRE_FDEC, _FIRE_DTMIN)
            alpha = _FIRE_ALPHA0
            vx[:] = 0.0
            vy[:] = 0.0
        # p == 0 only at rest (the first step): plain descent, nothing to judge FIRE by
        for i in range(n):
            vx[i] += dt * fx[i]
            vy[i] += dt * fy[i]
            x[i] += dt * vx[i]
            y[i] += dt * vy[i]
        energy, nclose, fmax = _soft_forces(x, y, rad, cf, x0, x1, y0, y1, wx, wy, nx, ny,
                                            start, order, cell, work, fx, fy)
        steps += 1
        if nclose == 0:
            status = 1
            break
        if fmax < ftol:
            status = 2
            break
    fs[0] = dt
    fs[1] = alpha
    fs[2] = npos
    fs[3] = steps
    return status, nclose, fmax, energy


# ============================================================================= helpers

def _num(v) -> str:
    """Shortest decimal that reads back as the same float, without exponent (for file names)."""
    return np.format_float_positional(float(v), trim="-")


def _finite(v, name) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {v!r}") from None
    if not math.isfinite(f):
        raise InputError(f"{name} must be finite, got {v!r}")
    return f


def _integer(v, name, minimum) -> int:
    if isinstance(v, bool):
        raise InputError(f"{name} must be an integer, got {v!r}")
    try:
        i = operator.index(v)
    except TypeError:
        if isinstance(v, float) and v.is_integer():
            i = int(v)
        else:
            raise InputError(f"{name} must be an integer, got {v!r}") from None
    if i < minimum:
        raise InputError(f"{name} must be at least {minimum}, got {i}")
    return int(i)


def _check_box(box) -> tuple[float, float]:
    try:
        w, h = box
    except (TypeError, ValueError):
        raise InputError(f"box must be two numbers W, H, got {box!r}") from None
    w = _finite(w, "box width")
    h = _finite(h, "box height")
    if w <= 0 or h <= 0:
        raise InputError(f"box must have positive size, got {w:g} x {h:g}")
    return w, h


def _check_region(region, box) -> tuple[float, float, float, float]:
    w, h = box
    if region is None:
        return (0.0, w, 0.0, h)
    try:
        xa, xb, yc, yd = (_finite(v, "region") for v in region)
    except (TypeError, ValueError):
        raise InputError(f"region must be four numbers XA, XB, YC, YD, got {region!r}") from None
    if not (xa < xb and yc < yd):
        raise InputError(f"region ({xa:g}, {xb:g}) x ({yc:g}, {yd:g}) is empty: it needs "
                         "XA < XB and YC < YD")
    if xa < 0 or yc < 0 or xb > w or yd > h:
        raise InputError(f"region ({xa:g}, {xb:g}) x ({yc:g}, {yd:g}) is not inside the "
                         f"{w:g} x {h:g} box")
    return (xa, xb, yc, yd)


def _fraction(v, name) -> float:
    f = _finite(v, name)
    if not 0.0 <= f <= 1.0:
        raise InputError(f"{name} must be between 0 and 1, got {f:g}")
    return f


def _resolve_method(method, phi) -> str:
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if method == "auto":
        return "rsa" if phi <= AUTO_RSA_PHI_MAX else "dense"
    return method


def _check_phi_for_method(phi, method):
    if method == "rsa" and phi > RSA_PHI_MAX:
        raise InputError(f"phi = {phi:g} is beyond random sequential addition, which jams near "
                         f"0.547 in 2D and is refused above {RSA_PHI_MAX:g}: use method dense "
                         f"(--method dense), which reaches up to {DENSE_PHI_MAX:g}")
    if method == "dense" and phi > DENSE_PHI_MAX:
        raise InputError(f"phi = {phi:g} is beyond the dense method (soft-disk quench, which "
                         f"jams near 0.84 with walls and is refused above {DENSE_PHI_MAX:g}); "
                         "hexagonal order (up to 0.9069) needs a lattice start, not a random one")


def _labels(n, count, rng, assign) -> np.ndarray:
    """Exactly ``count`` of ``n`` labels set to 1: a random subset, or evenly spread."""
    lab = np.zeros(n, dtype=np.int32)
    if count == 0:
        return lab
    if assign == "random":
        lab[rng.permutation(n)[:count]] = 1
    else:
        i = np.arange(n, dtype=np.int64)
        lab[:] = ((i + 1) * count) // n - (i * count) // n
    return lab


def _plan_cells(region, dmax, n):
    """Cells over the region at least ``dmax`` wide, and no more than about 2 per disk."""
    xa, xb, yc, yd = region
    lx, ly = xb - xa, yd - yc
    w = max(dmax, math.sqrt(lx * ly / (2.0 * n))) * (1.0 + 1e-9)
    nx = max(1, min(int(lx // w), 1 << 14))
    ny = max(1, min(int(ly // w), 1 << 14))
    return lx / nx, ly / ny, nx, ny


def _streams(seed):
    """Independent generators for positions, size labels, mass labels, velocities."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(4)]


def _time_left(t_start, budget):
    return budget - (time.perf_counter() - t_start)


# ============================================================================= positions

def rsa_positions(radius, region, rng, time_budget=DEFAULT_TIME_BUDGET, t_start=None):
    """Random sequential addition of disks of the given radii in ``region``; see module doc.

    Disks are placed in order of decreasing radius (stable, so equal disks in index order).
    A run that rejects ``_RSA_STALL`` candidates in a row is taken as jammed (with few disks
    and walls RSA can reach a state with no room left at moderate φ) and starts again from an
    empty region; the result is then RSA conditioned on not jamming.  Returns
    (x, y, info) with info = dict(trials, restarts).  Raises :class:`InputError` when the
    time budget runs out.
    """
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    n = radius.shape[0]
    xa, xb, yc, yd = region
    t_start = time.perf_counter() if t_start is None else t_start
    wx, wy, nx, ny = _plan_cells(region, 2.0 * float(radius.max()), n)
    order = np.argsort(-radius, kind="stable").astype(np.int64)
    x = np.full(n, np.nan)
    y = np.full(n, np.nan)
    head = np.full(nx * ny, -1, dtype=np.int64)
    nxt = np.full(n, -1, dtype=np.int64)
    k = 0
    fails = 0
    trials = 0
    restarts = 0
    while k < n:
        u = rng.random(2 * _RSA_BATCH)
        k, used, fails = _rsa_kernel(u, order, radius, x, y, k, fails, _RSA_STALL, xa, xb, yc,
                                     yd, wx, wy, nx, ny, head, nxt)
        trials += int(used)
        if fails >= _RSA_STALL:
            # the rest of this batch is dropped: what is drawn never depends on timing
            restarts += 1
            k = 0
            fails = 0
            head[:] = -1
            x[:] = np.nan
            y[:] = np.nan
        if k < n and _time_left(t_start, time_budget) < 0:
            phi_got = float(np.pi * np.sum(radius[order[:k]] ** 2) / ((xb - xa) * (yd - yc)))
            raise InputError(
                f"random sequential addition placed {k} of {n} disks (phi {phi_got:.4g}) in "
                f"{time_budget:g} s ({trials} trials, {restarts} restarts after jamming): it "
                "slows down sharply as phi nears its jamming limit (~0.547, less with walls "
                "and few disks); raise --time-budget, lower --phi, or use --method dense")
    return x, y, {"trials": trials, "restarts": restarts}


def dense_positions(radius, region, rng, time_budget=DEFAULT_TIME_BUDGET, t_start=None,
                    inflation=INFLATION):
    """Dense random packing by FIRE minimisation of harmonic soft disks; see module doc.

    Radii are inflated by ``1 + inflation`` and the minimisation stops when no contact is
    closer than (1 + inflation/2) times the true contact distance.  Returns (x, y, info) with
    info = dict(attempts, fire_steps, jammed_attempts).  Raises :class:`InputError` when
    the time budget runs out or every attempt jams.
    """
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    n = radius.shape[0]
    xa, xb, yc, yd = region
    t_start = time.perf_counter() if t_start is None else t_start
    rad = radius * (1.0 + inflation)
    cf = (1.0 + 0.5 * inflation) / (1.0 + inflation)
    # a contact that counts as close pushes with at least (inflation/2)·σ_min; balanced to a
    # millionth of that, it is not going to open up
    ftol = 1e-6 * 0.5 * inflation * 2.0 * float(radius.min())
    wx, wy, nx, ny = _plan_cells(region, 2.0 * float(rad.max()), n)
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    order = np.zeros(n, dtype=np.int64)
    cell = np.zeros(n, dtype=np.int64)
    work = np.zeros((5, n))
    fx = np.zeros(n)
    fy = np.zeros(n)
    chunk = max(1, min(500, _FIRE_WORK // n))  # changes nothing but how often time is checked
    total_steps = 0
    jammed = 0
    for attempt in range(1, DENSE_ATTEMPTS + 1):
        x = xa + radius + rng.random(n) * ((xb - xa) - 2.0 * radius)
        y = yc + radius + rng.random(n) * ((yd - yc) - 2.0 * radius)
        vx = np.zeros(n)
        vy = np.zeros(n)
        fs = np.array([_FIRE_DT0, _FIRE_ALPHA0, 0.0, 0.0])
        _, nclose, _ = _soft_forces(x, y, rad, cf, xa, xb, yc, yd, wx, wy, nx, ny, start, order,
                                    cell, work, fx, fy)
        status = 1 if nclose == 0 else 0
        while status == 0:
            status, nclose, fmax, energy = _fire(x, y, vx, vy, fx, fy, rad, cf, xa, xb, yc, yd,
                                                 wx, wy, nx, ny, start, order, cell, work,
                                                 fs, chunk, ftol)
            if status == 0 and _time_left(t_start, time_budget) < 0:
                raise InputError(
                    f"dense packing of {n} disks did not finish in {time_budget:g} s (attempt "
                    f"{attempt}, {total_steps + int(fs[3])} FIRE steps, {nclose} contacts still "
                    "too close): raise --time-budget, lower --phi, or use fewer disks")
        total_steps += int(fs[3])
        if status == 1:
            return x, y, {"attempts": attempt, "fire_steps": total_steps,
                          "jammed_attempts": jammed}
        jammed += 1
    raise InputError(
        f"dense packing of {n} disks jammed in all {DENSE_ATTEMPTS} attempts (force balance with "
        "overlaps left): phi is at or above the jamming density of this system, which walls "
        "lower the more the fewer disks there are; lower --phi or use more disks")


def initial_velocities(kind, mass, rng, v0=1.0, kT=1.0):
    """Velocities (vx, vy): ``rest``; ``speed``: v0 (cos θ, sin θ) with θ uniform in [0, 2π)
    (the seed's start); ``maxwell``: each component normal with variance kT/m_i (2D
    Maxwell–Boltzmann, mean kinetic energy kT per disk)."""
    mass = np.asarray(mass, dtype=np.float64)
    n = mass.shape[0]
    if kind not in VELOCITIES:
        raise InputError(f"velocities must be one of {', '.join(VELOCITIES)}, got {kind!r}")
    if kind == "rest":
        return np.zeros(n), np.zeros(n)
    if kind == "speed":
        v0 = _finite(v0, "v0")
        if v0 < 0:
            raise InputError(f"v0 must not be negative, got {v0:g}")
        theta = rng.uniform(0.0, 2.0 * np.pi, n)
        return v0 * np.cos(theta), v0 * np.sin(theta)
    kT = _finite(kT, "kT")
    if kT < 0:
        raise InputError(f"kT must not be negative, got {kT:g}")
    s = np.sqrt(kT / mass)
    return s * rng.standard_normal(n), s * rng.standard_normal(n)


def bidisperse_radii(n, phi, region, size_ratio=1.0, fraction_large=0.5):
    """(r_small, r_large, n_large) giving area fraction ``phi`` in ``region`` (see module doc)."""
    xa, xb, yc, yd = region
    area = (xb - xa) * (yd - yc)
    n_large = int(round(fraction_large * n)) if size_ratio != 1.0 else 0
    r_small = math.sqrt(phi * area / (math.pi * ((n - n_large) + n_large * size_ratio ** 2)))
    return r_small, size_ratio * r_small, n_large


# ============================================================================= checks

def check_packing(x, y, radius, region, what="packing"):
    """Raise :class:`InputError` unless every disk lies in ``region`` and no two overlap.

    Grid-based O(N) check (not engine.grid's, which is being written alongside).  Returns
    (min pair ratio d_ij/(r_i + r_j), min wall gap ratio h_i/r_i).
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    xa, xb, yc, yd = region
    tol = 1e-12 * max(xb - xa, yd - yc)
    h = np.minimum.reduce([x - xa, xb - x, y - yc, yd - y]) / radius
    out = (x - radius < xa - tol) | (x + radius > xb + tol) | (y - radius < yc - tol) \
        | (y + radius > yd + tol) | ~np.isfinite(h)
    if out.any():
        i = int(np.flatnonzero(out)[0])
        raise InputError(f"{what}: disk {i} at ({x[i]:.6g}, {y[i]:.6g}) with radius "
                         f"{radius[i]:.6g} is not inside the region ({xa:g}, {xb:g}) x "
                         f"({yc:g}, {yd:g})")
    n = x.shape[0]
    if n < 2:
        return math.inf, float(h.min())
    # A few disks much larger than the rest (a projectile) would force wide cells on all:
    # check them against every disk directly and grid only the others.
    big = radius > 4.0 * float(np.median(radius))
    if big.sum() > 64:
        big[:] = False
    ratio, i, j = math.inf, -1, -1
    for b in np.flatnonzero(big):
        q = np.hypot(x - x[b], y - y[b]) / (radius + radius[b])
        q[b] = np.inf
        k = int(np.argmin(q))
        if q[k] < ratio:
            ratio, i, j = float(q[k]), int(min(b, k)), int(max(b, k))
    small = np.flatnonzero(~big)
    if small.size >= 2:
        xs, ys, rs = x[small], y[small], radius[small]
        wx, wy, nx, ny = _plan_cells(region, 2.0 * float(rs.max()), small.size)
        start = np.zeros(nx * ny + 1, dtype=np.int64)
        order = np.zeros(small.size, dtype=np.int64)
        cell = np.zeros(small.size, dtype=np.int64)
        a, b, q = _closest_pair(xs, ys, rs, xa, yc, wx, wy, nx, ny, start, order, cell,
                                np.zeros((3, small.size)))
        if a >= 0 and q < ratio:
            ratio, i, j = float(q), int(small[a]), int(small[b])
    if i >= 0 and ratio <= 1.0:
        raise InputError(f"{what}: disks {i} and {j} overlap (distance {ratio:.12g} of their "
                         "contact distance)")
    return ratio, float(h.min())


# ============================================================================= requests

_NAME_RE = re.compile(
    r"^n(?P<n>[0-9]+)_phi(?P<phi>[0-9.]+)_region(?P<region>[0-9.]+-[0-9.]+-[0-9.]+-[0-9.]+)"
    r"_(?P<method>rsa|dense)_seed(?P<seed>[0-9]+)(?P<extra>(?:_[a-z]+[0-9.x]*)*)\.nc$")
_TOKEN_RE = re.compile(r"_([a-z]+)([0-9.x]*)")


@dataclasses.dataclass(frozen=True)
class PackingSpec:
    """A validated, canonical packing request (the method resolved, unused options at their
    defaults) : what names a cache file.  Build it with :func:`packing_spec`."""

    n: int
    phi: float
    region: tuple
    method: str
    seed: int
    box: tuple = (1.0, 1.0)
    size_ratio: float = 1.0
    fraction_large: float = 0.5
    mass: float = 1.0
    mass_ratio: float = 1.0
    fraction_heavy: float = 0.5
    assign: str = "random"
    velocities: str = "rest"
    v0: float = 1.0
    kT: float = 1.0

    @property
    def name(self) -> str:
        """File name without directory, e.g. ``n1000_phi0.5_region0-1-0-0.5_rsa_seed1.nc``."""
        parts = [f"n{self.n}", f"phi{_num(self.phi)}",
                 "region" + "-".join(_num(v) for v in self.region), self.method,
                 f"seed{self.seed}"]
        if self.box != (1.0, 1.0):
            parts.append(f"box{_num(self.box[0])}x{_num(self.box[1])}")
        if self.size_ratio != 1.0:
            parts += [f"sr{_num(self.size_ratio)}", f"fl{_num(self.fraction_large)}"]
        if self.mass_ratio != 1.0:
            parts += [f"mr{_num(self.mass_ratio)}", f"fh{_num(self.fraction_heavy)}"]
        if self.mass != 1.0:
            parts.append(f"m{_num(self.mass)}")
        if self.assign != "random":
            parts.append("alt")
        if self.velocities == "speed":
            parts.append(f"speed{_num(self.v0)}")
        elif self.velocities == "maxwell":
            parts.append(f"maxwell{_num(self.kT)}")
        return "_".join(parts) + ".nc"

    def path(self, root=DEFAULT_ROOT) -> Path:
        return Path(root) / self.name

    def options(self) -> dict:
        """Keyword arguments for :func:`make_packing` / :func:`get_packing` (without n, phi,
        region, method, seed)."""
        d = dataclasses.asdict(self)
        for k in ("n", "phi", "region", "method", "seed"):
            d.pop(k)
        return d

    def cli_args(self) -> list[str]:
        """Arguments of ``python -m engine pack`` (without ``--out``) that make this packing."""
        a = ["--n", str(self.n), "--phi", _num(self.phi),
             "--region", ",".join(_num(v) for v in self.region), "--method", self.method,
             "--seed", str(self.seed), "--box", f"{_num(self.box[0])},{_num(self.box[1])}"]
        if self.size_ratio != 1.0:
            a += ["--size-ratio", _num(self.size_ratio),
                  "--fraction-large", _num(self.fraction_large)]
        if self.mass_ratio != 1.0:
            a += ["--mass-ratio", _num(self.mass_ratio),
                  "--fraction-heavy", _num(self.fraction_heavy)]
        if self.mass != 1.0:
            a += ["--mass", _num(self.mass)]
        if self.assign != "random":
            a += ["--assign", self.assign]
        a += ["--velocities", self.velocities]
        if self.velocities == "speed":
            a += ["--v0", _num(self.v0)]
        elif self.velocities == "maxwell":
            a += ["--kT", _num(self.kT)]
        return a


def packing_spec(n, phi, region=None, method="auto", seed=0, *, box=(1.0, 1.0),
                 size_ratio=1.0, fraction_large=0.5, mass=1.0, mass_ratio=1.0,
                 fraction_heavy=0.5, assign="random", velocities="rest", v0=1.0,
                 kT=1.0) -> PackingSpec:
    """Validate a request and return its canonical :class:`PackingSpec`.

    Every check that needs no generation happens here, so a bad request fails at once:
    n < 1, phi ≤ 0 or beyond the method, a region outside the box or empty, disks larger
    than the region, bad fractions, ratios or velocity options.
    """
    n = _integer(n, "n (number of disks)", 1)
    phi = _finite(phi, "phi")
    if phi <= 0:
        raise InputError(f"phi must be positive, got {phi:g}")
    seed = _integer(seed, "seed", 0)
    box = _check_box(box)
    region = _check_region(region, box)
    method = _resolve_method(method, phi)
    _check_phi_for_method(phi, method)
    size_ratio = _finite(size_ratio, "size_ratio")
    if size_ratio < 1.0:
        raise InputError(f"size_ratio (large/small radius) must be at least 1, got "
                         f"{size_ratio:g}")
    fraction_large = _fraction(fraction_large, "fraction_large") if size_ratio != 1.0 else 0.5
    mass = _finite(mass, "mass")
    if mass <= 0:
        raise InputError(f"mass must be positive, got {mass:g}")
    mass_ratio = _finite(mass_ratio, "mass_ratio")
    if mass_ratio < 1.0:
        raise InputError(f"mass_ratio (heavy/light) must be at least 1, got {mass_ratio:g}")
    fraction_heavy = _fraction(fraction_heavy, "fraction_heavy") if mass_ratio != 1.0 else 0.5
    if assign not in ASSIGNS:
        raise InputError(f"assign must be one of {', '.join(ASSIGNS)}, got {assign!r}")
    if size_ratio == 1.0 and mass_ratio == 1.0:
        assign = "random"  # nothing to assign: one name for one packing
    if velocities not in VELOCITIES:
        raise InputError(f"velocities must be one of {', '.join(VELOCITIES)}, got "
                         f"{velocities!r}")
    v0 = _finite(v0, "v0")
    kT = _finite(kT, "kT")
    if velocities == "speed" and v0 < 0:
        raise InputError(f"v0 must not be negative, got {v0:g}")
    if velocities == "maxwell" and kT < 0:
        raise InputError(f"kT must not be negative, got {kT:g}")
    if velocities != "speed":
        v0 = 1.0
    if velocities != "maxwell":
        kT = 1.0
    spec = PackingSpec(n, phi, region, method, seed, box, size_ratio, fraction_large, mass,
                       mass_ratio, fraction_heavy, assign, velocities, v0, kT)
    r_small, r_large, n_large = bidisperse_radii(n, phi, region, size_ratio, fraction_large)
    _check_fit(r_large if n_large else r_small, region)
    return spec


def _check_fit(rmax, region):
    xa, xb, yc, yd = region
    if 2.0 * rmax > min(xb - xa, yd - yc):
        raise InputError(f"a disk of radius {rmax:.6g} does not fit in the region "
                         f"{xb - xa:g} x {yd - yc:g}: use more disks, a lower phi or a larger "
                         "region")


def packing_path(root, n, phi, region=None, method="auto", seed=0, **options) -> Path:
    """Cache file of a packing request: ``root / spec.name`` (see the module doc for the scheme).

    ``method="auto"`` is resolved first, so the name says which method made the file.
    """
    return packing_spec(n, phi, region, method, seed, **options).path(root)


def parse_packing_path(path) -> PackingSpec:
    """The request a cache file name stands for (inverse of :func:`packing_path`)."""
    name = Path(path).name
    m = _NAME_RE.match(name)
    if not m:
        raise InputError(f"{name!r} is not a packing file name (like "
                         "n1000_phi0.5_region0-1-0-0.5_rsa_seed1.nc)")
    opts = {}
    keys = {"sr": "size_ratio", "fl": "fraction_large", "mr": "mass_ratio",
            "fh": "fraction_heavy", "m": "mass", "speed": "v0", "maxwell": "kT"}
    for key, val in _TOKEN_RE.findall(m["extra"]):
        try:
            if key == "box":
                w, h = val.split("x")
                opts["box"] = (float(w), float(h))
            elif key == "alt" and val == "":
                opts["assign"] = "alternating"
            elif key in keys:
                opts[keys[key]] = float(val)
                if key in ("speed", "maxwell"):
                    opts["velocities"] = key
            else:
                raise ValueError
        except ValueError:
            raise InputError(f"{name!r}: cannot read the part _{key}{val}") from None
    spec = packing_spec(int(m["n"]), float(m["phi"]),
                        tuple(float(v) for v in m["region"].split("-")), m["method"],
                        int(m["seed"]), **opts)
    if spec.name != name:
        raise InputError(f"{name!r} is not in canonical form (expected {spec.name!r})")
    return spec


def pack_cli_args(path) -> list[str]:
    """``python -m engine pack`` arguments, ``--out`` included, that make the cache file
    ``path`` (for the Snakemake rule)."""
    return parse_packing_path(path).cli_args() + ["--out", str(path)]


# ============================================================================= packings

def make_packing(n, phi, region=None, method="auto", seed=0, *, radii=None,
                 time_budget=DEFAULT_TIME_BUDGET, **options):
    """Make a packing; return (State, attrs), attrs being the provenance for the state file.

    ``options`` as :func:`packing_spec` (box, size_ratio, fraction_large, mass, mass_ratio,
    fraction_heavy, assign, velocities, v0, kT).  ``radii`` (an array) replaces n and the
    size options: with ``phi=None`` the radii are used as given, else scaled by one common
    factor to area fraction phi; ``n`` may then be None.
    """
    t_start = time.perf_counter()
    time_budget = _finite(time_budget, "time_budget")
    if time_budget <= 0:
        raise InputError(f"time_budget must be positive, got {time_budget:g} s")
    streams = _streams(_integer(seed, "seed", 0))
    if radii is not None:
        radius = np.array(radii, dtype=np.float64).reshape(-1)
        if radius.size == 0 or not np.all(np.isfinite(radius)) or np.any(radius <= 0):
            raise InputError("radii must be a non-empty array of positive finite numbers")
        if n is not None and _integer(n, "n (number of disks)", 1) != radius.size:
            raise InputError(f"n = {n} but {radius.size} radii were given")
        n = radius.size
        if options.get("size_ratio", 1.0) != 1.0:
            raise InputError("give either radii or size_ratio, not both")
        box = _check_box(options.get("box", (1.0, 1.0)))
        reg = _check_region(region, box)
        area = (reg[1] - reg[0]) * (reg[3] - reg[2])
        if phi is not None:
            phi = _finite(phi, "phi")
            if phi <= 0:
                raise InputError(f"phi must be positive, got {phi:g}")
            radius = radius * math.sqrt(phi * area / (math.pi * float(np.sum(radius ** 2))))
        phi_req = float(np.pi * np.sum(radius ** 2) / area)
        spec = packing_spec(n, phi_req, reg, method, seed, **options)
        _check_fit(float(radius.max()), reg)
        large = np.zeros(n, dtype=np.int32)
    else:
        spec = packing_spec(n, phi, region, method, seed, **options)
        r_small, r_large, n_large = bidisperse_radii(spec.n, spec.phi, spec.region,
                                                     spec.size_ratio, spec.fraction_large)
        large = _labels(spec.n, n_large, streams[1], spec.assign)
        radius = np.where(large == 1, r_large, r_small)
    n = spec.n
    if spec.method == "rsa":
        x, y, info = rsa_positions(radius, spec.region, streams[0], time_budget, t_start)
        method_info = {"rsa_trials": info["trials"], "rsa_restarts": info["restarts"]}
    else:
        x, y, info = dense_positions(radius, spec.region, streams[0], time_budget, t_start)
        method_info = {"dense_inflation": INFLATION, "dense_attempts": info["attempts"],
                       "dense_jammed_attempts": info["jammed_attempts"],
                       "dense_fire_steps": info["fire_steps"]}
    n_heavy = int(round(spec.fraction_heavy * n)) if spec.mass_ratio != 1.0 else 0
    heavy = _labels(n, n_heavy, streams[2], spec.assign)
    mass = np.where(heavy == 1, spec.mass * spec.mass_ratio, spec.mass)
    species = heavy if spec.mass_ratio != 1.0 else large
    vx, vy = initial_velocities(spec.velocities, mass, streams[3], spec.v0, spec.kT)
    pair_ratio, wall_ratio = check_packing(x, y, radius, spec.region)
    st = make_state(x, y, vx, vy, radius, mass, species, spec.box[0], spec.box[1],
                    boundary="walls", check=False)
    area = (spec.region[1] - spec.region[0]) * (spec.region[3] - spec.region[2])
    attrs = {
        "made_by": "engine.configs.make_packing",
        "packing_name": spec.name if radii is None else "",
        "n": n, "phi": spec.phi,
        "phi_actual": float(np.pi * np.sum(radius ** 2) / area),
        "region": np.array(spec.region, dtype=np.float64),
        "method": spec.method, "seed": spec.seed,
        "radii_given": int(radii is not None),
        "radius_min": float(radius.min()), "radius_max": float(radius.max()),
        "size_ratio": spec.size_ratio, "fraction_large": spec.fraction_large,
        "n_large": int(large.sum()),
        "mass_light": spec.mass, "mass_ratio": spec.mass_ratio,
        "fraction_heavy": spec.fraction_heavy, "n_heavy": n_heavy, "assign": spec.assign,
        "species_marks": "heavy" if spec.mass_ratio != 1.0 else "large",
        "velocities": spec.velocities, "v0": spec.v0, "kT": spec.kT,
        "generator": GENERATOR, "numpy_version": np.__version__,
        "min_contact_ratio": pair_ratio, "min_wall_gap_ratio": wall_ratio,
        "generation_seconds": time.perf_counter() - t_start,
        "engine_version": __version__, "engine_source_hash": source_hash(),
        **method_info,
    }
    return st, attrs


def _read_attrs(path) -> dict:
    import netCDF4

    with netCDF4.Dataset(path, "r") as ds:
        return {k: ds.getncattr(k) for k in ds.ncattrs()}


def load_packing(path, expect_name=None) -> State:
    """Read a packing file and check it (own grid check; state.validate needs engine.grid).

    With ``expect_name``, the file's ``packing_name`` attribute must match it.
    """
    path = Path(path)
    st = read_state(path, check=False)
    attrs = _read_attrs(path)
    if expect_name is not None and attrs.get("packing_name") != expect_name:
        raise InputError(f"{path} exists but was not made by this request (its packing_name is "
                         f"{attrs.get('packing_name')!r}): remove it and ask again")
    region = tuple(float(v) for v in np.atleast_1d(attrs["region"])) if "region" in attrs \
        else (0.0, st.box_width, 0.0, st.box_height)
    check_packing(st.x, st.y, st.radius, region, what=str(path))
    return st


def get_packing(n, phi, region=None, method="auto", seed=0, *, root=DEFAULT_ROOT,
                time_budget=DEFAULT_TIME_BUDGET, **options) -> State:
    """The packing of this request from the cache ``root``: made once, then loaded.

    If :func:`packing_path` exists it is read (and checked); otherwise the packing is made
    with :func:`make_packing` and written there atomically (with its provenance).
    """
    spec = packing_spec(n, phi, region, method, seed, **options)
    path = spec.path(root)
    if path.exists():
        return load_packing(path, expect_name=spec.name)
    st, attrs = make_packing(spec.n, spec.phi, spec.region, spec.method, spec.seed,
                             time_budget=time_budget, **spec.options())
    write_state(path, st, attrs=attrs)
    return st


# ============================================================================= crater

def crater_bed_path(n, seed, root=DEFAULT_ROOT, method="rsa") -> Path:
    """Cache file of the seed's crater bed (N disks at phi = 1/2 in (0, 1) × (0, 0.5))."""
    return packing_path(root, n, CRATER_PHI, CRATER_REGION, method, seed)


def crater_bed(n, seed, *, root=DEFAULT_ROOT, method="rsa",
               time_budget=DEFAULT_TIME_BUDGET) -> State:
    """The seed's crater bed, from the cache or made there: N disks of radius (4πN)^-1/2
    (φ = 1/2 in (0, 1) × (0, 0.5)), at rest, mass 1, species 0, by RSA (seed §3.5)."""
    return get_packing(n, CRATER_PHI, CRATER_REGION, method, seed, root=root,
                       time_budget=time_budget)


def add_projectile(bed: State, *, mass, v0, radius=None, radius_ratio=None,
                   position=CRATER_POSITION) -> State:
    """The bed plus a projectile (last disk, species 1; bed species 0) of ``mass`` and radius
    R (``radius``, or ``radius_ratio`` × the bed's radius) at ``position`` moving at (0, −v0).

    Raises :class:`InputError` if the projectile does not fit in the box or touches the bed.
    """
    mass = _finite(mass, "projectile mass")
    if mass <= 0:
        raise InputError(f"projectile mass must be positive, got {mass:g}")
    v0 = _finite(v0, "v0")
    if (radius is None) == (radius_ratio is None):
        raise InputError("give the projectile's radius or its radius ratio R/r, one of them")
    if radius is None:
        ratio = _finite(radius_ratio, "radius ratio R/r")
        if ratio <= 0:
            raise InputError(f"radius ratio R/r must be positive, got {ratio:g}")
        r_bed = float(bed.radius[0])
        if not np.all(bed.radius == r_bed):
            raise InputError("the bed has disks of several radii: give the projectile's radius "
                             "itself (--radius), not a ratio")
        radius = ratio * r_bed
    radius = _finite(radius, "projectile radius")
    if radius <= 0:
        raise InputError(f"projectile radius must be positive, got {radius:g}")
    try:
        px, py = (_finite(v, "projectile position") for v in position)
    except (TypeError, ValueError):
        raise InputError(f"projectile position must be two numbers X, Y, got {position!r}") \
            from None
    W, H = bed.box_width, bed.box_height
    if not (0.0 < px < W and 0.0 < py < H):
        raise InputError(f"projectile position ({px:g}, {py:g}) is outside the {W:g} x {H:g} box")
    gap = np.hypot(bed.x - px, bed.y - py) - bed.radius
    room = min(px, W - px, py, H - py, float(gap.min()))
    if radius >= room:
        i = int(np.argmin(gap))
        where = ("would cross the box edge" if room < float(gap.min())
                 else f"would overlap bed disk {i} at ({bed.x[i]:.4g}, {bed.y[i]:.4g})")
        ratio_txt = ""
        if np.all(bed.radius == bed.radius[0]):
            ratio_txt = f", i.e. R/r < {room / float(bed.radius[0]):.4g}"
        raise InputError(f"a projectile of radius {radius:.6g} at ({px:g}, {py:g}) does not fit "
                         f"in the box above the bed: it {where}; it needs R < "
                         f"{max(room, 0.0):.6g}{ratio_txt}")
    cat = np.concatenate
    return make_state(cat([bed.x, [px]]), cat([bed.y, [py]]), cat([bed.vx, [0.0]]),
                      cat([bed.vy, [-v0]]), cat([bed.radius, [radius]]),
                      cat([bed.mass, [mass]]),
                      cat([np.zeros(bed.n, dtype=np.int32), np.ones(1, dtype=np.int32)]),
                      W, H, time=bed.time, boundary=bed.boundary, check=False)


# ============================================================================= command line

def _floats(k, what):
    def parse(text):
        import argparse

        try:
            vals = tuple(float(v) for v in text.split(","))
        except ValueError:
            vals = ()
        if len(vals) != k:
            raise argparse.ArgumentTypeError(f"{what} must be {k} comma-separated numbers, "
                                             f"got {text!r}")
        return vals
    return parse


def _cmd_pack(args) -> int:
    opts = dict(box=args.box, size_ratio=args.size_ratio, fraction_large=args.fraction_large,
                mass=args.mass, mass_ratio=args.mass_ratio, fraction_heavy=args.fraction_heavy,
                assign=args.assign, velocities=args.velocities, v0=args.v0, kT=args.kT)
    st, attrs = make_packing(args.n, args.phi, args.region, args.method, args.seed,
                             time_budget=args.time_budget, **opts)
    write_state(args.out, st, attrs=attrs)
    print(f"wrote {args.out}: {st.n} disks, phi {attrs['phi_actual']:.12g}, "
          f"{attrs['method']}, {attrs['generation_seconds']:.2f} s")
    return 0


def _cmd_crater(args) -> int:
    if args.bed is not None:
        if args.n is not None:
            raise InputError("give --bed or --n/--seed, not both")
        bed = load_packing(args.bed)
        bed_src = str(args.bed)
    else:
        if args.n is None:
            raise InputError("give the bed: --bed BED.nc, or --n N (and --seed S) for the cache")
        bed = crater_bed(args.n, args.seed, root=args.cache_root, time_budget=args.time_budget)
        bed_src = str(crater_bed_path(args.n, args.seed, args.cache_root))
    st = add_projectile(bed, mass=args.mass, v0=args.v0, radius=args.radius,
                        radius_ratio=args.radius_ratio, position=args.position)
    attrs = {"made_by": "engine.configs.add_projectile", "bed": bed_src,
             "projectile_mass": args.mass, "projectile_radius": float(st.radius[-1]),
             "projectile_v0": args.v0, "projectile_position": np.array(args.position),
             "engine_version": __version__, "engine_source_hash": source_hash()}
    if args.radius_ratio is not None:
        attrs["radius_ratio"] = args.radius_ratio
    write_state(args.out, st, attrs=attrs)
    print(f"wrote {args.out}: bed of {bed.n} disks + projectile R = {st.radius[-1]:.6g}, "
          f"M = {args.mass:g}, v0 = {args.v0:g}")
    return 0


def register(subparsers) -> None:
    """Add the ``pack`` and ``crater`` subcommands to the engine's command line."""
    p = subparsers.add_parser("pack", help="random or dense packing of disks into a state file",
                              description="Place N disks at area fraction PHI in a region of "
                              "the box (see engine/configs.py).")
    p.add_argument("--n", type=int, required=True, help="number of disks")
    p.add_argument("--phi", type=float, required=True, help="area fraction in the region")
    p.add_argument("--region", type=_floats(4, "--region"), default=None,
                   metavar="XA,XB,YC,YD", help="region to fill (default: the whole box)")
    p.add_argument("--box", type=_floats(2, "--box"), default=(1.0, 1.0), metavar="W,H")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--method", choices=METHODS, default="auto",
                   help=f"rsa (phi <= {RSA_PHI_MAX}), dense (phi <= {DENSE_PHI_MAX}) or auto "
                   f"(rsa up to {AUTO_RSA_PHI_MAX})")
    p.add_argument("--size-ratio", type=float, default=1.0, help="large/small radius")
    p.add_argument("--fraction-large", type=float, default=0.5)
    p.add_argument("--mass", type=float, default=1.0, help="mass of the light disks")
    p.add_argument("--mass-ratio", type=float, default=1.0, help="heavy/light mass")
    p.add_argument("--fraction-heavy", type=float, default=0.5)
    p.add_argument("--assign", choices=ASSIGNS, default="random",
                   help="which disks are large/heavy: a random set or evenly spread in index")
    p.add_argument("--velocities", choices=VELOCITIES, default="rest")
    p.add_argument("--v0", type=float, default=1.0, help="speed for --velocities speed")
    p.add_argument("--kT", type=float, default=1.0, help="temperature for --velocities maxwell")
    p.add_argument("--time-budget", type=float, default=DEFAULT_TIME_BUDGET, metavar="SECONDS")
    p.add_argument("--out", required=True, metavar="FILE.nc")
    p.set_defaults(func=_cmd_pack)

    c = subparsers.add_parser("crater", help="the seed's crater start: bed plus projectile",
                              description="Add a projectile at (0.5, 0.75) moving at (0, -v0) "
                              "to a bed (see engine/configs.py).")
    c.add_argument("--bed", default=None, metavar="BED.nc", help="bed state file")
    c.add_argument("--n", type=int, default=None, help="bed from the cache: number of disks")
    c.add_argument("--seed", type=int, default=0, help="bed from the cache: seed")
    c.add_argument("--cache-root", default=DEFAULT_ROOT, metavar="DIR")
    c.add_argument("--mass", type=float, required=True, help="projectile mass M")
    g = c.add_mutually_exclusive_group(required=True)
    g.add_argument("--radius-ratio", type=float, default=None, help="R / r (bed radius)")
    g.add_argument("--radius", type=float, default=None, help="projectile radius R")
    c.add_argument("--v0", type=float, required=True, help="projectile speed (moving down)")
    c.add_argument("--position", type=_floats(2, "--position"), default=CRATER_POSITION,
                   metavar="X,Y")
    c.add_argument("--time-budget", type=float, default=DEFAULT_TIME_BUDGET, metavar="SECONDS")
    c.add_argument("--out", required=True, metavar="FILE.nc")
    c.set_defaults(func=_cmd_crater)


__all__ = ["RSA_PHI_MAX", "DENSE_PHI_MAX", "AUTO_RSA_PHI_MAX", "INFLATION", "DEFAULT_ROOT",
           "PackingSpec", "packing_spec", "packing_path", "parse_packing_path", "pack_cli_args",
           "make_packing", "get_packing", "load_packing", "check_packing", "rsa_positions",
           "dense_positions", "initial_velocities", "bidisperse_radii", "crater_bed",
           "crater_bed_path", "add_projectile", "register"]

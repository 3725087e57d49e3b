"""Force balance of a bed of frictionless disks under gravity: is it a mechanical equilibrium?

Contacts are the pairs, and the disk–wall pairs (floor y = 0, lid y = H, and the side walls
x = 0, W of a walled box; x is periodic for ``periodic_x``), whose gap d_ij − σ_ij (or
y_i − r_i, …) is at most ``tol``.  Each contact c carries an unknown push-only normal force
f_c ≥ 0 (frictionless: along the line of centres or the wall normal).  Disk i is balanced
when Σ_c f_c u_ic = m_i g ŷ, u_ic the unit push of contact c on i, i.e. A f = w.  The measure
solves the linear program

    minimise Σ_i (|r_ix| + |r_iy|)  over f ≥ 0,   r = A f − w,

(HiGHS through :func:`scipy.optimize.linprog`; a contact-network linear program as in the
jamming test of Donev, Torquato, Stillinger & Connelly, J. Comput. Phys. (2004),
doi:10.1016/j.jcp.2003.11.022), which is 0 exactly when push-only forces on these contacts
can hold every disk, and reports (:class:`Balance`):

* ``residual``: Σ_i |r_i| / Σ_i m_i g, the unbalanced force as a fraction of the total weight;
* ``unbalanced_fraction``: the fraction of disks with |r_i| > ``UNBALANCED`` m_i g;
* ``unsupported``: disks whose weight no push on them can hold whatever their neighbours do:
  ŷ outside the cone of their push directions u_ic (e.g. a disk on one support off its top);
* ``coordination``: mean contacts per disk, a disk–disk contact counted by both disks and a
  wall contact by its disk, over the disks with at least one contact (``rattlers``, disks
  with none, counted apart).  Maxwell counting: 2N balance equations need generically
  C ≥ 2N contact forces, so a frictionless equilibrium has (2 C_pp + C_w)/N ≥ 4 − C_w/N.

Exact answers (tests/test_balance.py): 0 for a hexagonal slab on the floor and for a single
column; tan θ for a disk resting on one disk at θ from its top.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..cells import near_pairs
from ..errors import InputError

#: a disk is unbalanced when its net force exceeds this fraction of its own weight
UNBALANCED = 0.01
#: push directions within this angle (rad) of vertical count as vertical in the cone test
CONE_TOL = 1e-9


@dataclasses.dataclass(frozen=True)
class Balance:
    """The force-balance measure of a bed (module doc); lengths in the bed's units."""

    tol: float
    residual: float
    unbalanced_fraction: float
    unsupported: int
    coordination: float
    rattlers: int
    n_pair_contacts: int
    n_wall_contacts: int
    #: per contact: disk i, disk j (−1 for a wall), the unit push (ux, uy) on i, the force f
    contact_i: np.ndarray
    contact_j: np.ndarray
    push: np.ndarray
    force: np.ndarray
    #: per disk: the net force r_i = (A f − w)_i and the contacts on it
    net: np.ndarray
    contacts_per_disk: np.ndarray

    def attrs(self, prefix="balance") -> dict:
        """The scalar results as file attributes ``{prefix}_{name}``."""
        keys = ("tol", "residual", "unbalanced_fraction", "unsupported", "coordination",
                "rattlers", "n_pair_contacts", "n_wall_contacts")  # fmt: skip
        return {f"{prefix}_{k}": getattr(self, k) for k in keys}


def contacts(x, y, radius, box_width, box_height, boundary, tol):
    """(i, j, ux, uy) of every contact with gap ≤ ``tol``: disk pairs (i < j, the push on i
    pointing from j to i, the nearest periodic image in x for ``periodic_x``) then walls
    (j = −1)."""
    x, y, radius = (np.ascontiguousarray(a, np.float64) for a in (x, y, radius))
    W, H = float(box_width), float(box_height)
    periodic = "x" if boundary == "periodic_x" else False
    ratio = 1.0 + tol / (2.0 * float(radius.min()))
    if x.shape[0] >= 2:
        i, j = near_pairs(x, y, radius, (0.0, W, 0.0, H), periodic, ratio)
    else:
        i = j = np.empty(0, np.int64)
    dx = x[j] - x[i]
    if periodic:
        dx -= W * np.round(dx / W)
    dy = y[j] - y[i]
    d = np.hypot(dx, dy)
    keep = d - (radius[i] + radius[j]) <= tol
    i, j, dx, dy, d = i[keep], j[keep], dx[keep], dy[keep], d[keep]
    swap = i > j
    i, j = np.where(swap, j, i), np.where(swap, i, j)
    dx, dy = np.where(swap, -dx, dx), np.where(swap, -dy, dy)
    walls = [(y - radius, 0.0, 1.0), (H - y - radius, 0.0, -1.0)]
    if boundary == "walls":
        walls += [(x - radius, 1.0, 0.0), (W - x - radius, -1.0, 0.0)]
    wi, wux, wuy = [i], [-dx / d], [-dy / d]
    wj = [j]
    for gap, ux, uy in walls:
        k = np.flatnonzero(gap <= tol)
        wi.append(k)
        wj.append(np.full(k.size, -1, np.int64))
        wux.append(np.full(k.size, ux))
        wuy.append(np.full(k.size, uy))
    return (np.concatenate(wi).astype(np.int64), np.concatenate(wj).astype(np.int64),
            np.concatenate(wux), np.concatenate(wuy))  # fmt: skip


def _solve(n, ci, cj, ux, uy, weight):
    """f ≥ 0 minimising Σ |A f − w|₁ (module doc), w = (0, m_i g); returns (f, net)."""
    # scipy.optimize costs 0.3–0.6 s to import, in every job that imports the packings
    # (every crater member); only a bed's balance check solves the program
    import scipy.sparse as sp
    from scipy.optimize import linprog

    nc = ci.size
    pair = cj >= 0
    scale = float(np.mean(weight))
    rows = np.concatenate([2 * ci, 2 * ci + 1, 2 * cj[pair], 2 * cj[pair] + 1])
    cols = np.concatenate(
        [np.arange(nc), np.arange(nc), np.flatnonzero(pair), np.flatnonzero(pair)]
    )
    vals = np.concatenate([ux, uy, -ux[pair], -uy[pair]])
    A = sp.csr_matrix((vals, (rows, cols)), shape=(2 * n, nc))
    b = np.zeros(2 * n)
    b[1::2] = weight / scale
    eye = sp.identity(2 * n, format="csr")
    res = linprog(
        np.concatenate([np.zeros(nc), np.ones(4 * n)]),
        A_eq=sp.hstack([A, eye, -eye], format="csr"),
        b_eq=b,
        bounds=(0.0, None),
        method="highs-ipm",
        options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10},
    )
    if res.status != 0:
        raise InputError(f"force balance: the linear program failed ({res.message})")
    f = np.maximum(res.x[:nc], 0.0)
    net = (A @ f - b).reshape(n, 2) * scale
    return f * scale, net


def _unsupported(n, ci, cj, ux, uy):
    """Mask of the disks whose push directions do not span ŷ (module doc): ŷ is in the cone
    of directions at angles φ from vertical iff one is vertical, or the nearest on either
    side are at most π apart."""
    ends = np.concatenate([ci, cj[cj >= 0]])
    uxs = np.concatenate([ux, -ux[cj >= 0]])
    uys = np.concatenate([uy, -uy[cj >= 0]])
    phi = np.arctan2(uxs, uys)  # 0 straight up, > 0 to the right
    left = np.full(n, -np.inf)
    right = np.full(n, np.inf)
    up = np.zeros(n, bool)
    vertical = np.abs(phi) <= CONE_TOL
    up[ends[vertical]] = True
    np.maximum.at(left, ends[phi < 0], phi[phi < 0])
    np.minimum.at(right, ends[phi > 0], phi[phi > 0])
    return ~(up | (right - left <= math.pi + CONE_TOL))


def force_balance(x, y, radius, mass, gravity, box_width, box_height, boundary, tol):
    """The force-balance measure of disks at (x, y) under gravity g (module doc)."""
    if boundary not in ("walls", "periodic_x"):
        raise InputError(
            f"force balance needs a floor: boundary walls or periodic_x, got {boundary!r}"
        )
    if not (tol >= 0.0 and math.isfinite(tol)):
        raise InputError(f"force balance: the gap tolerance must be finite and >= 0, got {tol!r}")
    if not gravity > 0.0:
        raise InputError(f"force balance needs gravity > 0, got {gravity!r}")
    x = np.asarray(x, np.float64)
    n = x.shape[0]
    weight = np.asarray(mass, np.float64) * float(gravity) * np.ones(n)
    ci, cj, ux, uy = contacts(x, y, radius, box_width, box_height, boundary, tol)
    f, net = _solve(n, ci, cj, ux, uy, weight)
    per_disk = np.bincount(ci, minlength=n) + np.bincount(cj[cj >= 0], minlength=n)
    held = per_disk > 0
    norm = np.hypot(net[:, 0], net[:, 1])
    n_pair = int(np.count_nonzero(cj >= 0))
    return Balance(
        tol=float(tol),
        residual=float(norm.sum() / weight.sum()),
        unbalanced_fraction=float(np.mean(norm > UNBALANCED * weight)),
        unsupported=int(np.count_nonzero(_unsupported(n, ci, cj, ux, uy))),
        coordination=float(per_disk[held].mean()) if held.any() else 0.0,
        rattlers=int(n - np.count_nonzero(held)),
        n_pair_contacts=n_pair,
        n_wall_contacts=int(ci.size - n_pair),
        contact_i=ci,
        contact_j=cj,
        push=np.column_stack([ux, uy]),
        force=f,
        net=net,
        contacts_per_disk=per_disk,
    )


def state_balance(st, tol) -> Balance:
    """:func:`force_balance` of a :class:`engine.state.State` under its own gravity."""
    return force_balance(
        st.x, st.y, st.radius, st.mass, st.gravity, st.box_width, st.box_height, st.boundary, tol
    )

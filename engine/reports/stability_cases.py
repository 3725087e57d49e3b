"""The cases of the stability suite (see :mod:`engine.reports.stability`): each a function
returning a :class:`Record`, against an independent answer.
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from fractions import Fraction

import numpy as np

from .. import make_state, run
from ..cells import first_overlap, near_pairs, overlap_depth
from ..tolerances import OVERLAP_TOL

EPS = float(np.finfo(np.float64).eps)
#: relative energy drift allowed in elastic runs
DRIFT_TOL = 1e-10


@dataclasses.dataclass
class Record:
    name: str
    checks: str
    worst: float
    threshold: float
    metric: str
    events: int
    pp_collisions: int
    wall_seconds: float
    passed: bool
    stop_reason: str = ""
    details: str = ""

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


class _Case:
    """Collects the measured quantities and the run counters of one case."""

    def __init__(self, name: str, checks: str):
        self.name = name
        self.checks = checks
        self.metrics: list[tuple[str, float, float]] = []  # (what, value, threshold)
        self.events = 0
        self.pp = 0
        self.seconds = 0.0
        self.reasons: list[str] = []
        self.notes: list[str] = []
        self.t0 = _time.perf_counter()

    def run(self, state, **kw):
        res = run(state, progress=False, **kw)
        self.events += res.events
        self.pp += res.pp_collisions
        self.seconds += res.wall_seconds
        self.reasons.append(res.stop_reason)
        return res

    def le(self, what: str, value, threshold: float):
        """Record ``value`` (≥ 0, smaller is better) that must not exceed ``threshold``."""
        v = float(value)
        if not math.isfinite(v):
            v = math.inf
        self.metrics.append((what, abs(v), float(threshold)))

    def ok(self, what: str, cond: bool):
        """Record an exact condition: 0 when it holds, 1 when not (threshold 0)."""
        self.metrics.append((what, 0.0 if cond else 1.0, 0.0))

    def note(self, text: str):
        self.notes.append(text)

    def record(self) -> Record:
        def ratio(m):
            _, v, th = m
            if th == 0.0:
                return math.inf if v > 0 else 0.0
            return v / th

        passed = all(v <= th for _, v, th in self.metrics) and bool(self.metrics)
        numeric = [m for m in self.metrics if m[2] > 0]
        failing = [m for m in self.metrics if m[1] > m[2]]
        if failing:
            worst = max(failing, key=ratio)
        elif numeric:
            worst = max(numeric, key=ratio)
        elif self.metrics:
            worst = self.metrics[0]
        else:
            worst = ("no check made", math.inf, 0.0)
        details = "; ".join(f"{w} {v:.3g} (≤ {th:.3g})" for w, v, th in self.metrics)
        if self.notes:
            details += " | " + "; ".join(self.notes)
        reasons = sorted(set(self.reasons), key=self.reasons.index)
        return Record(
            self.name,
            self.checks,
            worst[1],
            worst[2],
            worst[0],
            self.events,
            self.pp,
            self.seconds,
            passed,
            ",".join(reasons),
            details,
        )


def max_overlap(state) -> float:
    """Largest overlap depth (σ − d)/σ over all pairs of a state (0 if none overlap); the pairs
    come from :func:`engine.cells.near_pairs`."""
    x, y, r = state.x, state.y, state.radius
    W, H = state.box_width, state.box_height
    i, j = near_pairs(x, y, r, (0.0, W, 0.0, H), state.periodic, ratio=1.0 + 1e-9)
    if i.size == 0:
        return 0.0
    return max(float(overlap_depth(x, y, r, i, j, W, H, state.periodic).max()), 0.0)


def _overlap_checker(worst: list):
    """An on_sample callback that keeps the largest overlap seen in ``worst[0]``."""

    def check(t, s, c):
        worst[0] = max(worst[0], max_overlap(s))
        i, _, _ = first_overlap(
            s.x, s.y, s.radius, s.box_width, s.box_height, s.periodic, OVERLAP_TOL
        )
        if i >= 0:
            worst[1] += 1

    return check


def triangular_bed(
    phi, nx, ny, seed, boundary="periodic", v0=1.0, jitter=0.9, width=1.0, zero_momentum=True
):
    """nx × ny equal disks on a jittered triangular lattice at area fraction ``phi``.

    The box is ``width`` × ny·a·√3/2 with lattice constant a = width/nx, so the lattice fits
    the periodic box; each disk is moved by less than half the gap a − 2r, so none overlap.
    Velocities have speed v0 in uniformly random directions, less their mean when
    ``zero_momentum`` (in a periodic box the centre-of-mass motion is never dissipated: an
    inelastic bed would cool down to it, E/E0 ≈ 1/N, and stop there).
    """
    rng = np.random.default_rng(seed)
    a = width / nx
    H = ny * a * math.sqrt(3.0) / 2.0
    W = width
    n = nx * ny
    r = math.sqrt(phi * W * H / (n * math.pi))
    if not 2.0 * r < a:
        raise ValueError(f"phi = {phi} is above triangular close packing")
    I, J = np.meshgrid(np.arange(nx), np.arange(ny))
    x = ((I + 0.5 * (J % 2) + 0.25) * a).ravel()
    y = ((J + 0.5) * a * math.sqrt(3.0) / 2.0).ravel()
    if boundary == "walls":
        # shrink the lattice about the centre so the outer row keeps off the walls
        s = 1.0 - 2.2 * r / min(W, H)
        x = W / 2 + (x - W / 2) * s
        y = H / 2 + (y - H / 2) * s
        free = max(0.5 * (a * s - 2.0 * r) * jitter, 0.0)
    else:
        free = 0.5 * (a - 2.0 * r) * jitter
    rr = free * np.sqrt(rng.uniform(0.0, 1.0, n))
    ang = rng.uniform(0.0, 2.0 * np.pi, n)
    x = x + rr * np.cos(ang)
    y = y + rr * np.sin(ang)
    if boundary == "periodic":
        x = np.mod(x, W)
        y = np.mod(y, H)
    th = rng.uniform(0.0, 2.0 * np.pi, n)
    vx = v0 * np.cos(th)
    vy = v0 * np.sin(th)
    if zero_momentum:
        vx -= vx.mean()
        vy -= vy.mean()
    return make_state(x, y, vx, vy, r, 1.0, box_width=W, box_height=H, boundary=boundary)


def _momentum(s):
    return np.array([np.sum(s.mass * s.vx), np.sum(s.mass * s.vy)])


def _rel_energy(res, state0):
    e0 = state0.kinetic_energy()
    return abs(res.state.kinetic_energy() - e0) / e0


def _collision_rate(state, pairs=20_000, **kw):
    """Pair collisions per unit time of ``state``, from a short pilot run."""
    res = run(state, until_pp_collisions=pairs, progress=False, **kw)
    return res.pp_collisions / max(res.state.time - state.time, 1e-300)


def _scatter(b_frac, m_light, m_heavy, r_heavy=0.1, r_light=0.001, exact_b=None):
    """A light disk moving at +1 along x, offset b, onto a heavy disk at rest (open box)."""
    R = r_heavy + r_light
    b = R * b_frac if exact_b is None else exact_b
    st = make_state(
        [0.0, -(R + 0.05)],
        [0.0, b],
        [0.0, 1.0],
        [0.0, 0.0],
        [r_heavy, r_light],
        [m_heavy, m_light],
        boundary="open",
    )
    return st, b, R


def _scatter_exact(b, R, m_light, m_heavy):
    """Lab-frame answer: light disk's angle θ and the heavy disk's recoil velocity vector.

    χ = 2 arccos(b/R) is the centre-of-mass deflection; tan θ = sin χ/(cos χ + m_l/m_h); the
    heavy disk recoils along the line of centres at contact, at angle −(π − χ)/2 from the
    incoming direction, with speed 2 m_l/(m_l + m_h) · sin(χ/2).
    """
    chi = 2.0 * math.acos(min(b / R, 1.0))
    theta = math.atan2(math.sin(chi), math.cos(chi) + m_light / m_heavy)
    speed = 2.0 * m_light / (m_light + m_heavy) * math.sin(chi / 2.0)
    phi = -(math.pi - chi) / 2.0
    return theta, np.array([speed * math.cos(phi), speed * math.sin(phi)])


def _check_scatter(case, b_frac, m_light, m_heavy, exact_b=None):
    st, b, R = _scatter(b_frac, m_light, m_heavy, exact_b=exact_b)
    res = case.run(st, max_events=100)
    s = res.state
    theta = math.atan2(s.vy[1], s.vx[1])
    theta_x, recoil_x = _scatter_exact(b, R, m_light, m_heavy)
    recoil_scale = 2.0 * m_light / (m_light + m_heavy)
    p0 = _momentum(st)
    return dict(
        theta=theta,
        theta_exact=theta_x,
        res=res,
        theta_err=abs(theta - theta_x),
        recoil_err=float(np.abs(np.array([s.vx[0], s.vy[0]]) - recoil_x).max() / recoil_scale),
        energy_err=abs(s.kinetic_energy() - st.kinetic_energy()) / st.kinetic_energy(),
        momentum_err=float(np.abs(_momentum(s) - p0).max() / np.abs(p0).max()),
        pp=res.pp_collisions,
        reason=res.stop_reason,
    )


B_FRACS = (0.0, 0.25, 0.5, 0.75, 0.9, 0.99, 1 - 1e-6, 1 - 1e-9, 1 - 1e-12)


def case_mass_ratio_scatter(ratio):
    def case(quick=False):
        c = _Case(
            f"mass_ratio_{ratio:.0e}_scatter".replace("+", ""),
            f"light disk onto one {ratio:.0e}x heavier: lab angle and heavy recoil match "
            "two-body law, E and p to round-off",
        )
        worst = dict(theta_err=0.0, recoil_err=0.0, energy_err=0.0, momentum_err=0.0)
        hits = True
        for bf in B_FRACS:
            r = _check_scatter(c, bf, 1.0, ratio)
            hits &= r["pp"] == 1 and r["reason"] == "no_events"
            for k in worst:
                worst[k] = max(worst[k], r[k])
        c.ok("one collision per impact, then no events", hits)
        c.le("max |θ - θ_exact| (rad)", worst["theta_err"], 1e-9)
        c.le("max |V_heavy - exact| / (2m/(m+M))", worst["recoil_err"], 1e-9)
        c.le("max |ΔE|/E", worst["energy_err"], 1e-14)
        c.le("max |Δp|/|p|", worst["momentum_err"], 1e-14)
        return c.record()

    case.__name__ = f"case_mass_ratio_{ratio:.0e}_scatter".replace("+", "")
    return case


def case_heavy_plough(ratio):
    """A heavy disk ploughing through a gas of light ones, periodic and between walls."""

    def case(quick=False):
        c = _Case(
            f"mass_ratio_{ratio:.0e}_plough".replace("+", ""),
            f"a {ratio:.0e}x heavier disk ploughs through ~400 light ones (periodic and "
            "walls): no overlap, E (and p) kept, energy balance at the round-off floor",
        )
        T = 1.0 if quick else 4.0
        worst = [0.0, 0]
        worst_e = worst_p = worst_bal = 0.0
        hits = []
        for boundary in ("periodic", "walls"):
            bed = triangular_bed(0.15, 20, 23, seed=11, boundary=boundary)
            R = 0.08
            cx, cy = 0.5, 0.5 * bed.box_height
            keep = np.hypot(bed.x - cx, bed.y - cy) > R + bed.radius[0] + 1e-3
            V = np.array([1.0, 0.37]) / math.hypot(1.0, 0.37)
            m = np.append(np.ones(keep.sum()), ratio)
            st = make_state(
                np.append(bed.x[keep], cx),
                np.append(bed.y[keep], cy),
                np.append(bed.vx[keep], V[0]),
                np.append(bed.vy[keep], V[1]),
                np.append(bed.radius[keep], R),
                m,
                box_width=bed.box_width,
                box_height=bed.box_height,
                boundary=boundary,
            )
            h = st.n - 1
            res = c.run(
                st,
                until_time=T,
                sample_times=np.linspace(T / 20, T, 20),
                on_sample=_overlap_checker(worst),
            )
            s = res.state
            worst_e = max(worst_e, _rel_energy(res, st))
            if boundary == "periodic":
                p0 = _momentum(st)
                worst_p = np.abs(_momentum(s) - p0).max() / np.abs(p0).max()
            # energy given to the light disks against energy taken from the heavy one: the
            # heavy disk's velocity is only known to one ulp, so each of its K collisions
            # leaves M·|V|·ulp(|V|) of energy undetermined; the balance must sit at that floor
            light = np.arange(st.n) != h
            de_light = 0.5 * np.sum(
                m[light]
                * (s.vx[light] ** 2 + s.vy[light] ** 2 - st.vx[light] ** 2 - st.vy[light] ** 2)
            )
            V0 = np.array([st.vx[h], st.vy[h]])
            V1 = np.array([s.vx[h], s.vy[h]])
            de_heavy = 0.5 * ratio * float(np.dot(V1 - V0, V1 + V0))
            k_h = int(res.collisions[h])
            hits.append(k_h)
            floor = EPS * ratio * float(V0 @ V0) * math.sqrt(
                max(k_h, 1)
            ) + EPS * st.kinetic_energy() * math.sqrt(max(res.pp_collisions, 1))
            worst_bal = max(worst_bal, abs(de_light + de_heavy) / floor)
            c.note(f"{boundary}: heavy collisions {k_h}, ΔE_light {de_light:.4g}")
        c.le("max overlap depth/σ at 20 samples", worst[0], OVERLAP_TOL)
        c.ok("grid.first_overlap agrees: no pair beyond 1e-10 σ", worst[1] == 0)
        c.le("|E - E0|/E0 (total)", worst_e, 1e-13)
        c.le("|P - P0|/|P0| (periodic)", worst_p, 1e-13)
        c.le("|ΔE_light + ΔE_heavy| / round-off floor", worst_bal, 10.0)
        c.ok("heavy disk took part in 50+ collisions", min(hits) >= 50)
        return c.record()

    case.__name__ = f"case_mass_ratio_{ratio:.0e}_plough".replace("+", "")
    return case


def case_radius_ratio_1000(quick=False):
    c = _Case(
        "radius_ratio_1000",
        "one disk 1000x the radius of ~10^4 small ones (walls; periodic, lying across "
        "the boundary): no overlap, E conserved",
    )
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(21)
    R, r = 0.2, 2e-4
    n = 10_000
    T = 1.0 if quick else 4.0
    worst = [0.0, 0]
    worst_e = 0.0
    ok = True
    # walls: the large disk in the middle, slow; periodic: near a corner, so that it lies
    # across both boundaries, and fast enough to cross one (its images must be seen)
    for boundary, (cx, cy), V in (
        ("walls", (0.5, 0.5), (0.01, 0.004)),
        ("periodic", (0.08, 0.93), (0.03, 0.02)),
    ):
        pts = rng.uniform(r * 1.01, 1 - r * 1.01, size=(3 * n, 2))
        d = pts - [cx, cy]
        if boundary == "periodic":
            d -= np.round(d)
        pts = pts[np.hypot(d[:, 0], d[:, 1]) > R + r + 1e-4]
        pairs = cKDTree(pts).query_pairs(2.05 * r, output_type="ndarray")
        bad = np.zeros(len(pts), bool)
        bad[pairs[:, 0]] = True
        pts = pts[~bad][:n]
        th = rng.uniform(0, 2 * np.pi, len(pts))
        st = make_state(
            np.append(pts[:, 0], cx),
            np.append(pts[:, 1], cy),
            np.append(np.cos(th), V[0]),
            np.append(np.sin(th), V[1]),
            np.append(np.full(len(pts), r), R),
            np.append(np.ones(len(pts)), (R / r) ** 2),
            boundary=boundary,
        )
        res = c.run(
            st,
            until_time=T,
            sample_times=np.linspace(T / 20, T, 20),
            on_sample=_overlap_checker(worst),
        )
        worst_e = max(worst_e, _rel_energy(res, st))
        ok &= res.cells[2] == 1 and res.collisions[-1] > 100
        c.note(f"{boundary}: large-disk collisions {int(res.collisions[-1])}, grid {res.cells}")
    c.le("max overlap depth/σ at 20 samples", worst[0], OVERLAP_TOL)
    c.ok("grid.first_overlap agrees: no pair beyond 1e-10 σ", worst[1] == 0)
    c.le("|E - E0|/E0", worst_e, DRIFT_TOL)
    c.ok("large disk kept out of the grid, and hit 100+ times", ok)
    return c.record()


def _piston_exact(xl, xh, rl, rh, ul, uh, m, M, T, digits=50):
    """1D light disk (left) between the wall x = 0 and a heavy disk, to time T, in decimal
    arithmetic of ``digits`` digits (the motion is not chaotic: this is exact for doubles).

    Returns (pair collisions, x_light, x_heavy, u_light, u_heavy) at T."""
    from decimal import Decimal, localcontext

    with localcontext() as ctx:
        ctx.prec = digits
        xl, xh, rl, rh, ul, uh, m, M, T = (
            Decimal(float(v)) for v in (xl, xh, rl, rh, ul, uh, m, M, T)
        )
        a, b = (m - M) / (m + M), 2 * M / (m + M)
        cc, dd = (M - m) / (m + M), 2 * m / (m + M)
        sig = rl + rh
        t = Decimal(0)
        k = 0
        while True:
            tw = (xl - rl) / (-ul) if ul < 0 else None
            th = (xh - xl - sig) / (ul - uh) if ul > uh else None
            if tw is None and th is None:
                dt, kind = T - t + 1, 0
            elif tw is not None and (th is None or tw < th):
                dt, kind = tw, 0
            else:
                dt, kind = th, 1
            if t + dt > T:
                xl += ul * (T - t)
                xh += uh * (T - t)
                break
            xl += ul * dt
            xh += uh * dt
            t += dt
            if kind == 0:
                ul = -ul
            else:
                ul, uh = a * ul + b * uh, cc * uh + dd * ul
                k += 1
        return k, float(xl), float(xh), float(ul), float(uh)


def case_piston(quick=False):
    c = _Case(
        "mass_ratio_piston",
        "light disk squeezed between a wall and a 1e6/1e9/1e12x heavier disk (1D, up to "
        "1.6e6 collisions): matches 50-digit arithmetic, E kept, to K·ε",
    )
    worst_ov = 0.0
    worst = dict(energy=0.0, heavy=0.0, light=0.0, pos=0.0)
    ok = True
    T = 0.6
    for ratio in (1e6, 1e9, 1e12):
        st = make_state([0.5, 0.2], [0.5, 0.5], [-1.0, 0.0], [0.0, 0.0], [0.1, 0.01], [ratio, 1.0])
        ov = [0.0, 0]
        res = c.run(
            st,
            until_time=T,
            max_events=20_000_000,
            sample_times=np.linspace(0.05, T, 12),
            on_sample=_overlap_checker(ov),
        )
        s = res.state
        worst_ov = max(worst_ov, ov[0])
        k = res.pp_collisions
        # each collision may be off by a few ulps, and here the same pair collides K times
        # with the same rounding of the fixed mass factors, so the errors add up linearly
        kε = max(k, 1) * EPS
        u_max = math.sqrt(ratio)  # the light disk's top speed, with |V0| = 1
        worst["energy"] = max(worst["energy"], _rel_energy(res, st) / kε)
        c.note(f"{ratio:.0e}: K = {k}, |ΔE|/E = {_rel_energy(res, st):.3g}")
        if quick and ratio > 1e9:
            continue
        kx, x_l, x_h, u_l, u_h = _piston_exact(0.2, 0.5, 0.01, 0.1, 0.0, -1.0, 1.0, ratio, T)
        ok &= kx == k
        worst["heavy"] = max(worst["heavy"], abs(s.vx[0] - u_h) / kε)
        worst["light"] = max(worst["light"], abs(s.vx[1] - u_l) / u_max / kε)
        # positions on the scale each disk moves over the run (the light one at up to u_max)
        worst["pos"] = max(
            worst["pos"], max(abs(s.x[0] - x_h) / T, abs(s.x[1] - x_l) / (u_max * T)) / kε
        )
    c.ok("collision counts equal the 50-digit answer's", ok)
    c.le("max overlap depth/σ at 12 samples", worst_ov, OVERLAP_TOL)
    c.le("|E - E0|/E0 / (K·ε)", worst["energy"], 2.0)
    c.le("|V_heavy - exact| / (K·ε)", worst["heavy"], 2.0)
    c.le("|u_light - exact| / u_max / (K·ε)", worst["light"], 2.0)
    c.le("max |x - exact| / (T·|v|max) / (K·ε)", worst["pos"], 2.0)
    return c.record()


def case_grazing_1e12(quick=False):
    c = _Case(
        "grazing_b=R(1-1e-12)",
        "b/R12 = 1 - 1e-12, mass ratios 1, 1e6, 1e12: θ and recoil match two-body law",
    )
    worst = dict(theta_err=0.0, recoil_err=0.0, energy_err=0.0, momentum_err=0.0)
    hits = True
    for mh in (1.0, 1e6, 1e12):
        r = _check_scatter(c, 1 - 1e-12, 1.0, mh)
        hits &= r["pp"] == 1
        for k in worst:
            worst[k] = max(worst[k], r[k])
    c.ok("exactly one collision each", hits)
    c.le("max |θ - θ_exact| (rad)", worst["theta_err"], 1e-9)
    c.le("max |V_heavy - exact| / (2m/(m+M))", worst["recoil_err"], 1e-9)
    c.le("max |ΔE|/E", worst["energy_err"], 1e-14)
    c.le("max |Δp|/|p|", worst["momentum_err"], 1e-14)
    return c.record()


def case_grazing_exact(quick=False):
    c = _Case(
        "grazing_b=R",
        "b = R12 exactly (a tangent touch): θ = 0 to √ulp, at most one collision, E kept",
    )
    worst_theta = 0.0
    worst_e = 0.0
    pp_ok = True
    for mh in (1.0, 1e6, 1e12):
        R = 0.1 + 0.001
        r = _check_scatter(c, 1.0, 1.0, mh, exact_b=R)
        worst_theta = max(worst_theta, abs(r["theta"]))
        worst_e = max(worst_e, r["energy_err"])
        pp_ok &= r["pp"] <= 1 and r["reason"] == "no_events"
    c.ok("at most one collision, then no events", pp_ok)
    # arccos(1 - k·ε) ≈ √(2kε) ≈ 2e-8 for k ≈ 1: θ = 2 arccos(b/R) is below ~1e-7
    c.le("max |θ| (rad)", worst_theta, 1e-7)
    c.le("max |ΔE|/E", worst_e, 1e-14)
    return c.record()


def case_head_on(quick=False):
    c = _Case(
        "head_on_b=0",
        "b = 0: light disk reversed (θ = π, v_y = 0 exactly), 1D velocities to round-off",
    )
    worst_v = 0.0
    exact = True
    for mh in (1.0, 1e6, 1e9, 1e12):
        st, b, R = _scatter(0.0, 1.0, mh)
        res = c.run(st, max_events=100)
        s = res.state
        ml = 1.0
        u = 1.0
        v_l = (ml - mh) / (ml + mh) * u
        v_h = 2.0 * ml / (ml + mh) * u
        worst_v = max(worst_v, abs(s.vx[1] - v_l) / u, abs(s.vx[0] - v_h) / v_h)
        exact &= s.vy[0] == 0.0 and s.vy[1] == 0.0 and res.pp_collisions == 1
        if mh > 1.0:
            exact &= math.atan2(s.vy[1], s.vx[1]) == math.pi
    c.ok("v_y = 0 exactly, θ = atan2(0, v_x) = π exactly, one collision", exact)
    c.le("max relative error of the 1D final velocities", worst_v, 4 * EPS)
    return c.record()


def _contact_pairs(sign):
    """Equal disks (r = 0.05) at distance σ (exactly, ±1 ulp, and along oblique lines),
    moving along the line of centres towards (sign = −1) or away from (+1) each other."""
    out = []
    r = 0.05
    sig = 2 * r
    for d in (sig, np.nextafter(sig, 0.0), np.nextafter(sig, 1.0)):
        out.append(([0.3, 0.3 + d], [0.4, 0.4], 1.0, 0.0))
    for ang in (math.pi / 6, math.pi / 4, 1.0):
        ca, sa = math.cos(ang), math.sin(ang)
        out.append(([0.3, 0.3 + sig * ca], [0.4, 0.4 + sig * sa], ca, sa))
    states = []
    for xs, ys, ux, uy in out:
        # disk 0 moves at −sign·u, disk 1 at +sign·u along the unit vector u from 0 to 1
        states.append(
            make_state(
                xs, ys, [-sign * ux, sign * ux], [-sign * uy, sign * uy], r, 1.0, boundary="open"
            )
        )
    # the same across the periodic boundary (disk 1 seen through the image): straight across
    # x = 0 and diagonally across the corner
    ca = math.cos(math.pi / 4)
    for x0, y0, ux, uy in ((1.0 - r / 2, 0.4, 1.0, 0.0), (1.0 - 0.3 * r, 1.0 - 0.3 * r, ca, ca)):
        x1 = (x0 + sig * ux) % 1.0
        y1 = (y0 + sig * uy) % 1.0
        states.append(
            make_state(
                [x0, x1],
                [y0, y1],
                [-sign * ux, sign * ux],
                [-sign * uy, sign * uy],
                r,
                1.0,
                boundary="periodic",
            )
        )
    return states


def case_contact_approaching(quick=False):
    c = _Case(
        "contact_approaching",
        "pair starting in contact (d = σ ± 1 ulp; also across the periodic boundary) and "
        "approaching head-on: collides at t = 0, velocities exchange",
    )
    worst_t = 0.0
    worst_v = 0.0
    count_ok = True
    for st in _contact_pairs(-1):
        kw = dict(cell_factor=0.1) if st.periodic else {}
        first = c.run(st, max_events=1, **kw)
        worst_t = max(worst_t, first.state.time)
        count_ok &= first.pp_collisions == 1
        if st.periodic:  # they meet again across the box: stop before that (t ≈ 0.45)
            res = c.run(st, until_time=0.2, **kw)
            count_ok &= res.pp_collisions == 1
        else:
            res = c.run(st, max_events=100)
            count_ok &= res.pp_collisions == 1 and res.stop_reason == "no_events"
        s = res.state
        worst_v = max(
            worst_v,
            abs(s.vx[0] - st.vx[1]),
            abs(s.vy[0] - st.vy[1]),
            abs(s.vx[1] - st.vx[0]),
            abs(s.vy[1] - st.vy[0]),
        )
    c.ok("first event a pair collision, only one in all", count_ok)
    c.le("max time of the first collision", worst_t, 1e-15)
    c.le("max |v' - v_exchanged|", worst_v, 4 * EPS)
    return c.record()


def case_contact_receding(quick=False):
    c = _Case(
        "contact_receding",
        "pair starting in contact (d = σ ± 1 ulp; also across the periodic boundary) and "
        "receding: no collision",
    )
    none = True
    worst_x = 0.0
    for st in _contact_pairs(+1):
        if st.periodic:  # the far images touch at t = 0.4: look until 0.3
            res = c.run(st, until_time=0.3, cell_factor=0.1)
            none &= res.pp_collisions == 0
            s = res.state
            dx = np.mod(s.x - (st.x + 0.3 * st.vx) + 0.5, 1.0) - 0.5
            dy = np.mod(s.y - (st.y + 0.3 * st.vy) + 0.5, 1.0) - 0.5
            worst_x = max(worst_x, float(np.abs(dx).max()), float(np.abs(dy).max()))
            continue
        res = c.run(st, until_time=1.0)
        none &= res.pp_collisions == 0 and res.events == 0
        s = res.state
        worst_x = max(
            worst_x,
            float(np.abs(s.x - (st.x + st.vx)).max()),
            float(np.abs(s.y - (st.y + st.vy)).max()),
        )
    c.ok("no pair collision (no event at all in the open box)", none)
    c.le("max |x(1) - (x0 + v)|", worst_x, 4 * EPS)
    return c.record()


def _wall_touching(side, into):
    """A disk (r = 0.05) touching wall ``side`` (0 left, 1 right, 2 bottom, 3 top) of the unit
    box, with normal speed 1 into (or away from) it and tangential speed 0.3."""
    r = 0.05
    pos = {0: (r, 0.4), 1: (1.0 - r, 0.4), 2: (0.4, r), 3: (0.4, 1.0 - r)}[side]
    normal = {0: (-1.0, 0.0), 1: (1.0, 0.0), 2: (0.0, -1.0), 3: (0.0, 1.0)}[side]
    s = 1.0 if into else -1.0
    tang = (0.0, 0.3) if side < 2 else (0.3, 0.0)
    vx = s * normal[0] + tang[0]
    vy = s * normal[1] + tang[1]
    return make_state([pos[0]], [pos[1]], [vx], [vy], r, 1.0)


def case_wall_contact_into(quick=False):
    c = _Case(
        "wall_contact_into",
        "disk touching a wall and moving into it: bounces at t = 0 (normal reversed)",
    )
    worst_t = 0.0
    worst_v = 0.0
    worst_x = 0.0
    ok = True
    for side in range(4):
        st = _wall_touching(side, True)
        first = c.run(st, max_events=1)
        worst_t = max(worst_t, first.state.time)
        ok &= first.wall_collisions == 1
        res = c.run(st, until_time=0.1)
        s = res.state
        ok &= res.wall_collisions == 1
        ex_vx = -st.vx[0] if side < 2 else st.vx[0]
        ex_vy = st.vy[0] if side < 2 else -st.vy[0]
        worst_v = max(worst_v, abs(s.vx[0] - ex_vx), abs(s.vy[0] - ex_vy))
        worst_x = max(
            worst_x, abs(s.x[0] - (st.x[0] + 0.1 * ex_vx)), abs(s.y[0] - (st.y[0] + 0.1 * ex_vy))
        )
    c.ok("first event a wall hit, one hit by t = 0.1", ok)
    c.le("max time of the bounce", worst_t, 1e-15)
    c.le("max |v' - reflected v|", worst_v, 0.0 + 4 * EPS)
    c.le("max |x(0.1) - x0 - 0.1 v'|", worst_x, 4 * EPS)
    return c.record()


def case_wall_contact_away(quick=False):
    c = _Case("wall_contact_away", "disk touching a wall and moving away: no wall event")
    ok = True
    for side in range(4):
        st = _wall_touching(side, False)
        res = c.run(st, until_time=0.5)  # the far wall is 0.9 away at normal speed 1
        ok &= res.events == 0 and res.state.vx[0] == st.vx[0] and res.state.vy[0] == st.vy[0]
    c.ok("no event, velocity unchanged", ok)
    return c.record()


def case_corner_hit(quick=False):
    c = _Case(
        "corner_hit",
        "disk aimed exactly at a corner: two wall events at the same instant, both "
        "velocity components reversed",
    )
    r = 0.05
    worst_dt = 0.0
    worst_v = 0.0
    worst_x = 0.0
    ok = True
    # (x0, y0, vx, vy): symmetric diagonals into each corner, an oblique path into the
    # upper right corner (x and y reach 1 - r at the same time: t = 0.5 exactly), and disks
    # that start touching both walls of a corner, moving into it (both bounces at t = 0)
    paths = [
        (0.5, 0.5, 1.0, 1.0),
        (0.5, 0.5, -1.0, 1.0),
        (0.5, 0.5, -1.0, -1.0),
        (0.5, 0.5, 1.0, -1.0),
        (0.45, 0.2, 1.0, 1.5),
        (r, r, -1.0, -0.5),
        (1.0 - r, 1.0 - r, 0.7, 1.0),
    ]
    for x0, y0, vx, vy in paths:
        st = make_state([x0], [y0], [vx], [vy], r, 1.0)
        tx = ((1 - r - x0) / vx) if vx > 0 else ((x0 - r) / -vx)
        ty = ((1 - r - y0) / vy) if vy > 0 else ((y0 - r) / -vy)
        first = c.run(st, max_events=1)
        second = c.run(st, max_events=2)
        ok &= first.wall_collisions == 1 and second.wall_collisions == 2
        worst_dt = max(
            worst_dt,
            abs(second.state.time - first.state.time),
            abs(first.state.time - tx),
            abs(tx - ty),
        )
        res = c.run(st, until_time=tx + 0.1)
        s = res.state
        ok &= res.wall_collisions == 2
        worst_v = max(worst_v, abs(s.vx[0] + vx), abs(s.vy[0] + vy))
        cx = (1 - r) if vx > 0 else r
        cy = (1 - r) if vy > 0 else r
        worst_x = max(worst_x, abs(s.x[0] - (cx - 0.1 * vx)), abs(s.y[0] - (cy - 0.1 * vy)))
    c.ok("two wall events, both before the end", ok)
    c.le("max |t_2nd - t_1st|, |t_1st - t_exact|", worst_dt, 4 * EPS)
    c.le("max |v' + v|", worst_v, 4 * EPS)
    c.le("max position error 0.1 after the corner", worst_x, 8 * EPS)
    return c.record()


def _impulses(state, n_events, **kw):
    """Replay the first ``n_events`` events of a run one by one (each a fresh run from
    ``state`` with ``max_events = k``) and return, per collision, (time, kind, max |Δv|),
    kind "pair" or "wall"; stops early when the run runs out of events."""
    out = []
    prev = np.column_stack([state.vx, state.vy])
    pp = walls = 0
    for k in range(1, n_events + 1):
        res = run(state, max_events=k, progress=False, **kw)
        if res.events < k:
            break
        v = np.column_stack([res.state.vx, res.state.vy])
        # events that are neither (stale predictions, cell crossings) change nothing
        if res.pp_collisions > pp or res.wall_collisions > walls:
            out.append(
                (
                    res.state.time,
                    "pair" if res.pp_collisions > pp else "wall",
                    float(np.abs(v - prev).max()),
                )
            )
        prev = v
        pp = res.pp_collisions
        walls = res.wall_collisions
    return out


#: a velocity change below this (speeds are 1) is a round-off "touch", not a collision
ROUNDOFF_IMPULSE = 1e-14


def _real_collisions(trace):
    """Split a trace into collisions that change a velocity and round-off touches."""
    real = [e for e in trace if e[2] > 1e-12]
    tiny = [e for e in trace if e[2] <= ROUNDOFF_IMPULSE]
    return real, tiny, len(trace) - len(real) - len(tiny)


def case_simultaneous(quick=False):
    c = _Case(
        "simultaneous_collisions",
        "disk hit from both sides at once (1D) or from two perpendicular sides (2D): "
        "exact symmetric answer",
    )
    r = 0.05
    s2 = 2 * r
    d = 0.1
    T = 1.0
    worst = 0.0
    ok = True
    # 1D: A → B ← C, B at rest: A and C come back reversed, B stays at rest (in either order
    # of resolution: A–B, B–C, then B–A again at the same instant, 3 collisions in all)
    one_d = make_state(
        [-(s2 + d), 0.0, s2 + d],
        [0.0, 0.0, 0.0],
        [1.0, 0.0, -1.0],
        [0.0] * 3,
        r,
        1.0,
        boundary="open",
    )
    # 2D: A from the left along +x, C from below along +y, both reach B at t = d: their
    # impulses are perpendicular, so A and C stop and B leaves with (1, 1) in either order
    two_d = make_state(
        [-(s2 + d), 0.0, 0.0],
        [0.0, 0.0, -(s2 + d)],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        r,
        1.0,
        boundary="open",
    )
    ex = {
        "1D": (
            3,
            [-1.0, 0.0, 1.0],
            [0.0, 0.0, 0.0],
            [-s2 - (T - d), 0.0, s2 + (T - d)],
            [0.0, 0.0, 0.0],
        ),
        "2D": (2, [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [-s2, T - d, 0.0], [0.0, T - d, -s2]),
    }
    times = 0.0
    for (label, (n_real, evx, evy, ex_x, ex_y)), st in zip(ex.items(), (one_d, two_d)):
        res = c.run(st, until_time=T)
        s = res.state
        real, tiny, mid = _real_collisions(_impulses(st, res.events + 1, until_time=T))
        ok &= len(real) == n_real and mid == 0
        times = max(times, max(abs(e[0] - d) for e in real))
        worst = max(
            worst,
            float(np.abs(s.vx - evx).max()),
            float(np.abs(s.vy - evy).max()),
            float(np.abs(s.x - ex_x).max()),
            float(np.abs(s.y - ex_y).max()),
        )
        c.note(
            f"{label}: {len(real)} collisions with impulse, {len(tiny)} round-off touches "
            f"by t = {T}"
        )
    c.ok("3 collisions (1D) and 2 (2D) with an impulse, the rest at round-off", ok)
    c.le("max |t_collision - d|", times, 4 * EPS)
    c.le("max |v - exact|, |x(1) - exact|", worst, 8 * EPS)
    return c.record()


def case_dense_bed(quick=False):
    pairs = 300_000 if quick else 1_000_000
    c = _Case(
        "dense_bed_phi0.80",
        f"φ = 0.80 bed (1152 disks, periodic and walls), ξ = 1, {pairs:.0e} collisions "
        "each: no overlap beyond 1e-10 σ at 50 samples, energy drift < 1e-10",
    )
    worst = [0.0, 0]
    worst_e = 0.0
    ok = True
    for boundary in ("periodic", "walls"):
        st = triangular_bed(0.80, 32, 36, seed=1, boundary=boundary)
        rate = _collision_rate(st)
        t_end = pairs / rate
        res = c.run(
            st,
            until_pp_collisions=pairs,
            sample_times=np.linspace(0.0, 0.95 * t_end, 51)[1:],
            on_sample=_overlap_checker(worst),
        )
        worst[0] = max(worst[0], max_overlap(res.state))
        ok &= res.pp_collisions == pairs
        worst_e = max(worst_e, _rel_energy(res, st))
    c.ok(f"{pairs} collisions reached", ok)
    c.le("max overlap depth/σ (samples and end)", worst[0], OVERLAP_TOL)
    c.ok("grid.first_overlap agrees: no pair beyond 1e-10 σ", worst[1] == 0)
    c.le("|E - E0|/E0", worst_e, DRIFT_TOL)
    return c.record()


def _collapse_bed():
    return triangular_bed(0.80, 24, 28, seed=5)


def case_collapse_no_tc(quick=False):
    c = _Case(
        "collapse_no_tc",
        "φ = 0.80 bed at ξ = 0.5 and 0.1, t_c = 0: stops with inelastic_collapse, bounded events",
    )
    guard = 20_000_000
    ok = True
    worst_ev = 0
    for xi in (0.5, 0.1):
        st = _collapse_bed()
        res = c.run(st, xi=xi, max_events=guard, until_energy_fraction=1e-12)
        ok &= res.stop_reason == "inelastic_collapse"
        worst_ev = max(worst_ev, res.events)
        c.note(f"ξ={xi}: {res.stop_reason} after {res.events} events")
        c.le(f"overlap depth/σ at stop (ξ={xi})", max_overlap(res.state), OVERLAP_TOL)
    c.ok("stop reason inelastic_collapse", ok)
    c.le("max events before the stop", worst_ev, guard)
    return c.record()


def case_collapse_with_tc(quick=False):
    c = _Case(
        "collapse_with_tc",
        "same bed at ξ = 0.5 and 0.1 with t_c = 1e-4 mean free time: runs to "
        "E/E0 = 1e-3 (normal stop), no overlap",
    )
    st = _collapse_bed()
    rate = _collision_rate(st, pairs=20_000)
    t_free = st.n / (2.0 * rate)  # mean time between collisions of one disk
    tc = 1e-4 * t_free
    guard = 20_000_000
    ok = True
    for xi in (0.5, 0.1):
        res = c.run(st, xi=xi, tc=tc, until_energy_fraction=1e-3, max_events=guard)
        ok &= res.stop_reason == "energy_fraction"
        c.le(f"overlap depth/σ at the end (ξ={xi})", max_overlap(res.state), OVERLAP_TOL)
        c.le(f"events (ξ={xi})", res.events, guard - 1)
        c.note(
            f"ξ={xi}: {res.stop_reason} after {res.events} events, E/E0 = "
            f"{res.energy_final / res.energy_initial:.3g}"
        )
    c.ok("stop reason energy_fraction", ok)
    c.note(f"t_c = {tc:.3g}")
    return c.record()


def _row_exact(x, v, sigma, e, limit, t_end):
    """Equal disks on a line, in exact rational arithmetic (independent of the engine).

    Returns (number of collisions, their times, positions and velocities at ``t_end``, or
    after collision ``limit`` when that comes first).  For three disks the alternating
    sequence is infinite (inelastic collapse) when ξ < 7 − 4√3 ≈ 0.0718 (McNamara & Young
    1992); above, it ends after a few collisions.
    """
    x = [Fraction(a) for a in x]
    v = [Fraction(a) for a in v]
    e = Fraction(e)
    t = Fraction(0)
    times = []
    while len(times) < limit:
        best = None
        for i in range(len(x) - 1):
            dv = v[i] - v[i + 1]
            if dv > 0:
                dt = (x[i + 1] - x[i] - sigma) / dv
                if best is None or dt < best[0]:
                    best = (dt, i)
        if best is None or t + best[0] > t_end:
            x = [a + b * (t_end - t) for a, b in zip(x, v)]
            t = t_end
            break
        dt, i = best
        x = [a + b * dt for a, b in zip(x, v)]
        t += dt
        d = v[i + 1] - v[i]
        k = (1 + e) / 2
        v[i] += k * d
        v[i + 1] -= k * d
        times.append(t)
    return len(times), times, x, v


def _row_case(xi, name):
    def case(quick=False):
        c = _Case(
            name,
            f"three disks on a line, ξ = {xi}, t_c = 0, against exact rational "
            "arithmetic: the finite sequence, or the collapsed cluster; no hang",
        )
        r = Fraction(1, 20)
        x0 = [Fraction(0), Fraction(3, 10), Fraction(6, 10)]
        v0 = [1, 0, 0]
        limit = 300
        T = 10.0
        k, times, xk, vk = _row_exact(
            x0, v0, 2 * r, Fraction(xi).limit_denominator(1000), limit, Fraction(T)
        )
        tk = times[-1]
        if k >= limit:
            # a collapse: after collision 300 the remaining intervals sum to less than 1e-100,
            # and from then on the cluster moves freely
            xk = [a + b * (Fraction(T) - tk) for a, b in zip(xk, vk)]
        ex_x = np.array([float(a) for a in xk])
        ex_v = np.array([float(a) for a in vk])
        st = make_state(
            [float(a) for a in x0],
            [0.0] * 3,
            [float(a) for a in v0],
            [0.0] * 3,
            float(r),
            1.0,
            boundary="open",
        )
        guard = 1_000_000
        res = c.run(st, xi=xi, until_time=T, max_events=guard)
        s = res.state
        c.le("events (guard 1e6)", res.events, guard - 1)
        if k >= limit:
            ratio = float((times[-1] - times[-2]) / (times[-3] - times[-4]))
            c.note(
                f"exact: collapse at t* = {float(tk):.12g} (intervals shrink x{ratio:.3g} "
                f"per two collisions); engine: {res.pp_collisions} collisions, "
                f"stop {res.stop_reason}"
            )
            if res.stop_reason == "inelastic_collapse":
                c.le("|t_stop - t*|", abs(s.time - float(tk)), 1e-9)
            else:
                # the float sequence ends when the gaps reach round-off: the disks then must
                # move on as the collapsed cluster (all at the centre-of-mass velocity)
                c.ok("ran to until_time", res.stop_reason == "time")
                c.le("max |v - v_cluster|", float(np.abs(s.vx - ex_v).max()), 1e-12)
                c.le("max |x(T) - x_exact(T)|", float(np.abs(s.x - ex_x).max()), 1e-12)
        else:
            c.note(
                f"exact: {k} collisions, then the disks separate; engine: "
                f"{res.pp_collisions}, stop {res.stop_reason}"
            )
            c.ok(
                f"{k} collisions, run to until_time (exact answer)",
                res.pp_collisions == k and res.stop_reason == "time",
            )
            c.le("max |v - v_exact|", float(np.abs(s.vx - ex_v).max()), 1e-13)
            c.le("max |x(T) - x_exact(T)|", float(np.abs(s.x - ex_x).max()), 1e-13)
        c.le("max overlap depth/σ at T", max_overlap(s), OVERLAP_TOL)
        return c.record()

    case.__name__ = "case_" + name
    return case


def _small_gas(speed):
    st = triangular_bed(0.3, 8, 9, seed=31, boundary="walls")
    return st.replace(vx=st.vx * speed, vy=st.vy * speed)


def _speed_case(speed, name):
    def case(quick=False):
        c = _Case(
            name,
            f"72-disk gas at speed {speed:g} for T/v equals speed 1 for T "
            "(positions ~1e-9 rel.), with exact power-of-2 speeds bitwise",
        )
        ref_st = _small_gas(1.0)
        T = 0.3  # about 3 collisions per disk: chaos leaves round-off below 1e-12
        ref = c.run(ref_st, until_time=T)
        st = _small_gas(speed)
        res = c.run(st, until_time=T / speed)
        s = res.state
        dx = float(max(np.abs(s.x - ref.state.x).max(), np.abs(s.y - ref.state.y).max()))
        dv = float(
            max(
                np.abs(s.vx / speed - ref.state.vx).max(), np.abs(s.vy / speed - ref.state.vy).max()
            )
        )
        c.ok(
            "same collision counts",
            res.pp_collisions == ref.pp_collisions and res.wall_collisions == ref.wall_collisions,
        )
        c.le("max |x_v - x_1| / box", dx, 1e-9)
        c.le("max |v_v / v - v_1|", dv, 1e-9)
        c.le("|E - E0|/E0", _rel_energy(res, st), DRIFT_TOL)
        # a power of two scales every intermediate result exactly: the runs must agree bitwise
        p2 = 2.0 ** round(math.log2(speed))
        st2 = _small_gas(p2)
        res2 = c.run(st2, until_time=T / p2)
        s2 = res2.state
        c.le(
            f"bitwise check at speed 2^{round(math.log2(speed))}: max |x - x_1|",
            float(max(np.abs(s2.x - ref.state.x).max(), np.abs(s2.y - ref.state.y).max())),
            1e-300,
        )
        c.note(f"{ref.pp_collisions} pair, {ref.wall_collisions} wall collisions")
        return c.record()

    case.__name__ = "case_" + name
    return case


def case_xi_zero_pair(quick=False):
    c = _Case(
        "xi_zero_pair",
        "ξ = 0 oblique pair collisions (mass ratios 1, 3, 1e6): normal relative velocity "
        "0 after contact, p kept, no second collision, no overlap",
    )
    worst_vn = 0.0
    worst_p = 0.0
    worst_ov = 0.0
    ok = True
    for mh in (1.0, 3.0, 1e6):
        for bf in (0.0, 0.3, 0.8, 0.999):
            st, b, R = _scatter(bf, 1.0, mh)
            # run to the contact, then past it
            first = c.run(st, xi=0.0, max_events=1)
            s = first.state
            dx = np.array([s.x[1] - s.x[0], s.y[1] - s.y[0]])
            n = dx / np.linalg.norm(dx)
            dv = np.array([s.vx[1] - s.vx[0], s.vy[1] - s.vy[0]])
            worst_vn = max(worst_vn, abs(float(dv @ n)))
            p0 = _momentum(st)
            worst_p = max(worst_p, float(np.abs(_momentum(s) - p0).max() / np.abs(p0).max()))
            res = c.run(st, xi=0.0, until_time=2.0)
            ok &= res.pp_collisions == 1 and res.stop_reason == "time"
            worst_ov = max(worst_ov, max_overlap(res.state))
    c.ok("exactly one collision, run ends", ok)
    c.le("max |Δv·n| after contact (initial |Δv| = 1)", worst_vn, 4 * EPS)
    c.le("max |Δp|/|p|", worst_p, 1e-14)
    c.le("max overlap depth/σ at t = 2", worst_ov, OVERLAP_TOL)
    return c.record()


def case_xi_zero_wall(quick=False):
    c = _Case(
        "xi_zero_wall",
        "ξ_w = 0 (wall rule v → ξ_w(−v_n, v_t)): the disk stops at the wall, run ends",
    )
    ok = True
    worst = 0.0
    for side in range(4):
        st = _wall_touching(side, True)
        # start 0.2 away from the wall instead of touching it
        away = {0: (0.2, 0), 1: (-0.2, 0), 2: (0, 0.2), 3: (0, -0.2)}[side]
        st = st.replace(x=st.x + away[0], y=st.y + away[1])
        res = c.run(st, xi=1.0, xi_wall=0.0, until_time=5.0, max_events=1000)
        s = res.state
        ok &= res.wall_collisions == 1 and res.stop_reason == "time"
        ok &= s.vx[0] == 0.0 and s.vy[0] == 0.0
        # stopped where it first touched the wall, after 0.2 time units
        exp_x = st.x[0] + 0.2 * st.vx[0]
        exp_y = st.y[0] + 0.2 * st.vy[0]
        worst = max(worst, abs(s.x[0] - exp_x), abs(s.y[0] - exp_y))
    c.ok("one wall hit, velocity exactly 0, stop at until_time", ok)
    c.le("max position error of the stopped disk", worst, 8 * EPS)
    return c.record()


def case_xi_zero_bed(quick=False):
    c = _Case(
        "xi_zero_bed",
        "ξ = ξ_w = 0 bed (φ = 0.5, walls, 300 disks): the run ends (no hang), no overlap",
    )
    st = triangular_bed(0.5, 15, 20, seed=41, boundary="walls")
    guard = 5_000_000
    res = c.run(st, xi=0.0, until_time=10.0, max_events=guard)
    c.ok(
        "stopped by time, collapse or no events (not the guard)",
        res.stop_reason in ("time", "inelastic_collapse", "no_events"),
    )
    c.le("overlap depth/σ at the end", max_overlap(res.state), OVERLAP_TOL)
    c.note(
        f"{res.stop_reason} at t = {res.state.time:.4g} after {res.events} events, "
        f"E/E0 = {res.energy_final / res.energy_initial:.3g}"
    )
    return c.record()


def case_cue_row(quick=False):
    c = _Case(
        "cue_row",
        "cue disk into a row of 10 resting equal disks (touching, or spaced), ξ = 1: the "
        "velocity passes down the row, only the last disk moves",
    )
    r = 0.01
    n = 11
    worst = 0.0
    ok = True
    for gap in (0.0, 0.003):
        for ang in (0.0, 0.7):
            ux, uy = math.cos(ang), math.sin(ang)
            k = np.arange(n)
            s = np.where(k == 0, 0.0, 0.05 + (k - 1) * (2 * r + gap))
            x = 0.1 + s * ux
            y = 0.1 + s * uy
            vx = np.where(k == 0, ux, 0.0)
            vy = np.where(k == 0, uy, 0.0)
            st = make_state(x, y, vx, vy, r, 1.0, boundary="open")
            res = c.run(st, max_events=10_000)
            f = res.state
            # the disks left at rest keep velocities of one ulp: touching neighbours may then
            # meet again with a round-off impulse, which is not a collision of the exact answer
            real, tiny, mid = _real_collisions(_impulses(st, res.events + 1))
            ok &= len(real) == n - 1 and mid == 0 and res.stop_reason == "no_events"
            ex_vx = np.where(k == n - 1, ux, 0.0)
            ex_vy = np.where(k == n - 1, uy, 0.0)
            worst = max(worst, float(np.abs(f.vx - ex_vx).max()), float(np.abs(f.vy - ex_vy).max()))
            c.note(f"gap {gap}, angle {ang}: {len(real)} collisions, {len(tiny)} round-off touches")
    c.ok("n - 1 collisions with an impulse (the rest at round-off), then no events", ok)
    c.le("max |v - exact|", worst, 16 * EPS)
    return c.record()


def case_energy_drift(quick=False):
    pairs = 1_000_000 if quick else 10_000_000
    c = _Case(
        "energy_drift_1e7",
        f"N = 1020 periodic φ = 0.3, ξ = 1, {pairs:.0e} collisions: |ΔE|/E < 1e-10",
    )
    st = triangular_bed(0.3, 30, 34, seed=2)
    res = c.run(st, until_pp_collisions=pairs)
    c.ok(f"{pairs} collisions reached", res.pp_collisions == pairs)
    c.le("|E - E0|/E0", _rel_energy(res, st), DRIFT_TOL)
    c.le("overlap depth/σ at the end", max_overlap(res.state), OVERLAP_TOL)
    return c.record()


#: the suite, in order: name → case function (the record takes its name from here)
CASES = {
    "mass_ratio_1e6_scatter": case_mass_ratio_scatter(1e6),
    "mass_ratio_1e9_scatter": case_mass_ratio_scatter(1e9),
    "mass_ratio_1e12_scatter": case_mass_ratio_scatter(1e12),
    "mass_ratio_1e6_plough": case_heavy_plough(1e6),
    "mass_ratio_1e9_plough": case_heavy_plough(1e9),
    "mass_ratio_1e12_plough": case_heavy_plough(1e12),
    "mass_ratio_piston": case_piston,
    "radius_ratio_1000": case_radius_ratio_1000,
    "grazing_1-1e-12": case_grazing_1e12,
    "grazing_exact": case_grazing_exact,
    "head_on": case_head_on,
    "contact_approaching": case_contact_approaching,
    "contact_receding": case_contact_receding,
    "wall_contact_into": case_wall_contact_into,
    "wall_contact_away": case_wall_contact_away,
    "corner_hit": case_corner_hit,
    "simultaneous_collisions": case_simultaneous,
    "dense_bed_phi0.80": case_dense_bed,
    "collapse_no_tc": case_collapse_no_tc,
    "collapse_with_tc": case_collapse_with_tc,
    "collapse_three_in_row_xi0.1": _row_case(0.1, "collapse_three_in_row_xi0.1"),
    "collapse_three_in_row_xi0.05": _row_case(0.05, "collapse_three_in_row_xi0.05"),
    "speed_1e-8": _speed_case(1e-8, "speed_1e-8"),
    "speed_1e8": _speed_case(1e8, "speed_1e8"),
    "xi_zero_pair": case_xi_zero_pair,
    "xi_zero_wall": case_xi_zero_wall,
    "xi_zero_bed": case_xi_zero_bed,
    "cue_row": case_cue_row,
    "energy_drift_1e7": case_energy_drift,
}

"""Error against run time: a work-precision report of the seed's experiments.

For every experiment an error is measured against an answer that does not come from the
engine (a closed form, a law of kinetic theory, exact conservation, or the experiment's own
converged limit), and plotted against the wall-clock seconds it cost while the knob that buys
accuracy varies, as numerical libraries publish work-precision diagrams.

    python -m engine worktime --out-nc results/reports/error_vs_runtime.nc \
        --out-md results/reports/error_vs_runtime.md \
        --out-png results/reports/error_vs_runtime.png [--quick] [--sizes JSON] [--seed S]

=================  ======================================  ==========================  ========
experiment         error                                   against                     knob
=================  ======================================  ==========================  ========
scattering         max, RMS over b of |θ − θ_two_body|;    two-body law; m1 → ∞ law    number
                   of |θ − θ_exact|; RMS error of the                                  of b
                   θ(b) curve drawn through the samples
gas                KS distance of the speeds to the 2D     2D Maxwell–Boltzmann law    K; M
                   Maxwell–Boltzmann law                   at kT = E/N
mixture            KS distance of each species;            Maxwell–Boltzmann;          K; M
                   |⟨E⟩_light/⟨E⟩_heavy − 1|               equipartition
energy             |E/E0 − 1| at ξ = 1                     conservation                collisions
haff               |T/T_Haff − 1| at t_few τ, T = E/N and    Haff's law, Enskog τ and    N; φ
                   relative to the local flow              its Sonine correction
hcs                |γ/γ_GD − 1|, γ = T_heavy/T_light       Garzó–Dufty, Maxwellian     N
crater             standard error of the crater size;      its own ensemble; its       M; t_c
                   |size(t_c) − size(t_c,ref)|             t_c → 0 value
=================  ======================================  ==========================  ========

K is the number of pair collisions per disk (2 × pair collisions / N), M the number of
ensemble members, N the number of disks.

Wall seconds are ``time.perf_counter`` around the engine calls (``engine.run``; for the
scattering and crater points around ``engine.scenes.run_scene``, which builds the two-disk or
bed start and runs it), JIT compilation excluded (the kernels are compiled, or loaded from
the on-disk kernel cache, before any timing).  Building random starts is not counted (it is
recorded in the attributes ``<experiment>_setup_seconds``).  The CPU may be shared: the load
average at the start is recorded (``load_average``) and the scattering sweep, whose points
take milliseconds, is timed ``repeats`` times (median).  Where a knob value reuses a longer
run (collisions K along one trajectory, continued from checkpoint to checkpoint), its seconds
are those spent up to it.

Haff's law (experiment ``haff``) and the mixture's homogeneous cooling (``hcs``) are derived in
:mod:`engine.theory.kinetic` and :mod:`engine.theory.garzo_dufty`, with what the runs measured.

Seeds
-----
One base seed (``--seed``, default ``SEED`` = 6000); experiment e uses seed + offset(e)
(attributes ``seed_<experiment>``) and its member k the generator seed
``engine.scenes.member_seed(seed_e, k)`` = SeedSequence([seed_e, k]).generate_state(1)[0],
as the scenes do (the crater beds are the cached packings of those seeds).

Output
------
One netCDF file; each experiment's variables carry its prefix (``scat_``, ``gas_``, ``mix_``,
``energy_``, ``haff_``, ``hcs_``, ``crater_``), their own dimensions, CF ``units`` and
``long_name`` and an ``experiment`` attribute; global attributes hold the provenance (engine
version and source hash, git commit, seeds, sizes as JSON, quick flag, load average, created).
The markdown table lists experiment, knob, knob value, error measure, error, its standard
error where there is one, and wall seconds; the figure is a grid of log–log panels of error
against wall seconds with the knob values written at the points.
"""

from __future__ import annotations

import copy
import datetime as _dt
import json
import math
import os
import platform
import time as _time

import numpy as np

from .. import cf
from ..scenes.provenance import U_TIME, member_seed, meta, var
from ..theory import (
    KS_MEAN,
    enskog_frequency,
    flow_cells,
    haff_tau,
    haff_temperature,
    hcs_temperature_ratio,
    ks_uniform,
    local_temperature,
    sonine_a2,
)
from .tables import cell, fmt

SEED = 6000
#: offsets of the experiments' seeds from the base seed
SEED_OFFSETS = {"gas": 1, "mixture": 2, "energy": 3, "haff": 4, "hcs": 5, "crater": 6}
FULL = {
    "scattering": {"n_b": [4, 8, 16, 32, 64, 128, 256, 512], "repeats": 3},
    "gas": {
        "n": 1000,
        "radius": 0.001,
        "members": 16,
        "K": [0.5, 1, 2, 3, 5, 10, 20, 50],
        "ensemble": [1, 2, 4, 8, 16],
    },
    "mixture": {
        "n": 1000,
        "radius": 0.001,
        "mass_ratio": 4.0,
        "members": 16,
        "K": [0.5, 1, 2, 3, 5, 10, 20, 50],
        "ensemble": [1, 2, 4, 8, 16],
    },
    "energy": {"n": 1000, "phi": 0.2, "mass_ratio": 4.0, "collisions": [1e3, 1e4, 1e5, 1e6, 1e7]},
    "haff": {
        "xi": [0.9, 0.8],
        "N": [300, 600, 1000, 2000, 8000],
        "members": 16,
        "disks": 150000,
        "flow_cell_mfp": 6.5,
        "phi": 0.1,
        "t_max": 10.0,
        "t_few": 3.0,
        "samples": 51,
        "equilibrate": 3.0,
        "phi_scan": [0.02, 0.05, 0.1, 0.2],
        "phi_scan_N": 3000,
        "phi_scan_xi": 0.9,
        "phi_scan_members": 4,
        "omega_collisions": 20.0,
    },
    "hcs": {
        "xi": [0.9, 0.8],
        "N": [100, 300, 1000, 3000, 10000],
        "members": 8,
        "phi": 0.1,
        "mass_ratio": 4.0,
        "K_relax": 5.0,
        "K_end": 15.0,
        "equilibrate": 3.0,
    },
    "crater": {
        "members": 32,
        "ensemble": [2, 4, 8, 16, 32],
        "tc": [0.0, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3],
        "tc_members": 16,
        "tc_point": 1e-6,
    },
}
QUICK = {
    "scattering": {"n_b": [4, 16, 64], "repeats": 1},
    "gas": {"members": 4, "K": [0.5, 2, 5, 20], "ensemble": [1, 2, 4]},
    "mixture": {"members": 4, "K": [0.5, 2, 5, 20], "ensemble": [1, 2, 4]},
    "energy": {"n": 300, "collisions": [1e3, 1e4, 1e5, 1e6]},
    "haff": {
        "N": [300, 1000],
        "members": 4,
        "disks": 2000,
        "t_max": 5.0,
        "samples": 26,
        "phi_scan": [0.05, 0.2],
        "phi_scan_N": 1000,
        "phi_scan_members": 2,
    },
    "hcs": {"xi": [0.8], "N": [100, 300], "members": 4},
    "crater": {"members": 4, "ensemble": [2, 4], "tc": [0.0, 1e-7, 1e-6, 1e-4], "tc_members": 4},
}
EXPERIMENTS = tuple(FULL)


def resolve_sizes(quick=False, overrides=None) -> dict:
    s = copy.deepcopy(FULL)
    if quick:
        for k, v in QUICK.items():
            s[k].update(copy.deepcopy(v))
    for k, v in (overrides or {}).items():
        if k not in s:
            raise ValueError(f"unknown experiment {k!r} in sizes; known: {', '.join(s)}")
        if not isinstance(v, dict):
            raise ValueError(f"sizes of {k} must be a mapping")
        for kk in v:
            if kk not in s[k]:
                raise ValueError(f"unknown size {k}.{kk}; known: {', '.join(s[k])}")
        s[k].update(v)
    return s


class _Clock:
    """Sums perf_counter seconds of the engine calls made through it."""

    def __init__(self):
        self.seconds = 0.0
        self.setup = 0.0

    def run(self, state, **kw):
        from .. import run

        t0 = _time.perf_counter()
        res = run(state, progress=False, **kw)
        self.seconds += _time.perf_counter() - t0
        return res


def _coord(dim, data, units, long_name):
    return (dim, np.asarray(data), meta(units, long_name))


def _zero_momentum_scale(st, T0=1.0):
    """The state with the mean (mass-weighted) velocity removed and E/N scaled to T0."""
    m = st.mass
    vx = st.vx - np.sum(m * st.vx) / m.sum()
    vy = st.vy - np.sum(m * st.vy) / m.sum()
    T = float(np.mean(0.5 * m * (vx * vx + vy * vy)))
    f = math.sqrt(T0 / T)
    return st.replace(vx=vx * f, vy=vy * f, time=0.0)


def _row(experiment, knob, value, measure, error, wall, sem=float("nan")):
    return {
        "experiment": experiment,
        "knob": knob,
        "value": value,
        "measure": measure,
        "error": float(error),
        "sem": float(sem),
        "wall": float(wall),
    }


def exp_scattering(sz, seed):
    """θ(b) of the seed's §3.1 (r1 = 0.1, m1 = 1e6 at rest; r2 = 0.001, m2 = 1 at v = (1, 0))
    for n_b impact parameters b_k = 1.2 R12 (k + ½)/n_b (never exactly R12 for n_b a power of
    two); errors against the two-body law and the m1 → ∞ law, and the RMS error of the
    piecewise-linear θ(b) through the samples on a fine grid (the figure's curve; its max is
    set by where the samples fall about the grazing kink at b = R12, so RMS is reported)."""
    from .. import scenes
    from .. import theory as A

    n_bs = [int(v) for v in sz["n_b"]]
    rep = int(sz["repeats"])
    r1, r2, m1, m2 = 0.1, 0.001, 1e6, 1.0
    R12 = r1 + r2
    out = {
        k: np.full(len(n_bs), np.nan)
        for k in ("max2", "rms2", "maxe", "rmse", "curve", "wall", "events")
    }
    rows = []
    for i, nb in enumerate(n_bs):
        b = 1.2 * R12 * (np.arange(nb) + 0.5) / nb
        walls = []
        for _ in range(rep):
            t0 = _time.perf_counter()
            ds = scenes.run_scene("scattering", b=tuple(b))
            walls.append(_time.perf_counter() - t0)
        th = ds.theta.values
        e2 = np.abs(th - A.theta_two_body(b, R12, m1, m2))
        ee = np.abs(th - A.theta_exact(b, R12))
        bf = np.linspace(b[0], b[-1], 20001)
        curve = np.abs(np.interp(bf, b, th) - A.theta_two_body(bf, R12, m1, m2))
        out["max2"][i], out["rms2"][i] = e2.max(), math.sqrt(np.mean(e2**2))
        out["maxe"][i], out["rmse"][i] = ee.max(), math.sqrt(np.mean(ee**2))
        out["curve"][i] = math.sqrt(np.mean(curve**2))
        out["wall"][i] = float(np.median(walls))
        out["events"][i] = ds.attrs["events"]
        rows += [
            _row("scattering", "n_b", nb, "max |θ − θ_two_body| (rad)", e2.max(), out["wall"][i]),
            _row("scattering", "n_b", nb, "max |θ − θ_exact| (rad)", ee.max(), out["wall"][i]),
            _row(
                "scattering",
                "n_b",
                nb,
                "RMS error of the θ(b) curve (rad)",
                out["curve"][i],
                out["wall"][i],
            ),
        ]
    E = "scattering"
    data = {
        "scat_max_error_two_body": var(
            "scat_n_b", out["max2"], "rad", "max over b of |theta - theta_two_body|", experiment=E
        ),
        "scat_rms_error_two_body": var(
            "scat_n_b", out["rms2"], "rad", "RMS over b of |theta - theta_two_body|", experiment=E
        ),
        "scat_max_error_exact": var(
            "scat_n_b", out["maxe"], "rad", "max over b of |theta - 2 arccos(b/R12)|", experiment=E
        ),
        "scat_rms_error_exact": var(
            "scat_n_b", out["rmse"], "rad", "RMS over b of |theta - 2 arccos(b/R12)|", experiment=E
        ),
        "scat_curve_error": var(
            "scat_n_b",
            out["curve"],
            "rad",
            "RMS error of the piecewise-linear theta(b) through the "
            "samples, against the two-body law on a fine grid",
            experiment=E,
        ),
        "scat_wall_seconds": var(
            "scat_n_b",
            out["wall"],
            "s",
            f"wall seconds of the sweep (median of {rep})",
            experiment=E,
        ),
        "scat_events": var("scat_n_b", out["events"], "1", "events of the sweep", experiment=E),
    }
    coords = {"scat_n_b": _coord("scat_n_b", n_bs, "1", "number of impact parameters")}
    return data, coords, rows, {"scat_mass_ratio_floor": m2 / m1}


def _speed_members(sz, seed, mass_ratio, clock):
    """Members of the seed's gas (§3.2) or mixture (§3.3) start, each run along one trajectory
    through the checkpoints K; returns per checkpoint and member the speeds (with the CDF
    values u = F(v; m, kT)), species, and the cumulative seconds."""
    from ..scenes import speed_start

    n, r = int(sz["n"]), float(sz["radius"])
    Ks = [float(k) for k in sz["K"]]
    M = int(sz["members"])
    u = np.empty((len(Ks), M, n))
    e = np.empty((len(Ks), M, n))
    sec = np.zeros((len(Ks), M))
    species = np.zeros((M, n), np.int8)
    kTs = np.empty(M)
    reasons = set()
    for k in range(M):
        t0 = _time.perf_counter()
        st = speed_start(
            {"n": n, "radius": r, "mass": 1.0, "v0": 1.0, "seed": seed, "member": k},
            mass_ratio,
            0.5,
        )
        clock.setup += _time.perf_counter() - t0
        if st.species is not None and mass_ratio != 1.0:
            species[k] = st.species
        kT = float(np.mean(0.5 * st.mass * (st.vx**2 + st.vy**2)))
        kTs[k] = kT
        done = 0
        s0 = clock.seconds
        for i, K in enumerate(Ks):
            target = int(math.ceil(K * n / 2.0 - 1e-9))
            res = clock.run(st, until_pp_collisions=max(target - done, 0))
            reasons.add(res.stop_reason)
            done += res.pp_collisions
            st = res.state
            v2 = st.vx**2 + st.vy**2
            u[i, k] = -np.expm1(-0.5 * st.mass * v2 / kT)
            e[i, k] = 0.5 * st.mass * v2
            sec[i, k] = clock.seconds - s0
    return Ks, u, e, sec, species, kTs, reasons


def exp_gas(sz, seed):
    """KS distance of the speeds of the seed's gas (1000 equal disks, r = 0.001, speed 1 in
    random directions, walls, ξ = 1) to the 2D Maxwell–Boltzmann law at kT = E/N, pooled over
    the members, against K; and at the last K against the ensemble size M (the mean KS
    distance over the disjoint groups of M members)."""
    clock = _Clock()
    Ks, u, _, sec, _, _, reasons = _speed_members(sz, seed, 1.0, clock)
    M, n = u.shape[1], u.shape[2]
    ks = np.array([ks_uniform(u[i]) for i in range(len(Ks))])
    ks_floor = np.full(len(Ks), KS_MEAN / math.sqrt(M * n))
    wall = sec.sum(axis=1)
    ens = [int(m) for m in sz["ensemble"] if int(m) <= M]
    ks_m, wall_m, floor_m = [], [], []
    for m in ens:
        groups = [u[-1, g * m : (g + 1) * m] for g in range(M // m)]
        ks_m.append(float(np.mean([ks_uniform(gr) for gr in groups])))
        wall_m.append(m * float(np.mean(sec[-1])))
        floor_m.append(KS_MEAN / math.sqrt(m * n))
    rows = [
        _row("gas", "K", K, "KS distance to 2D Maxwell-Boltzmann", ks[i], wall[i])
        for i, K in enumerate(Ks)
    ]
    rows += [
        _row(
            "gas",
            f"members (K={Ks[-1]:g})",
            m,
            "KS distance (mean over groups)",
            ks_m[j],
            wall_m[j],
        )
        for j, m in enumerate(ens)
    ]
    E = "gas"
    data = {
        "gas_ks": var(
            "gas_K",
            ks,
            "1",
            f"KS distance of the {M}x{n} pooled speeds to the 2D Maxwell-Boltzmann law at kT = E/N",
            experiment=E,
        ),
        "gas_ks_floor": var(
            "gas_K",
            ks_floor,
            "1",
            "mean KS distance of a sample of the law itself, 0.8687/sqrt(n)",
            experiment=E,
        ),
        "gas_wall_seconds": var(
            "gas_K", wall, "s", "wall seconds of all members up to K", experiment=E
        ),
        "gas_ks_ensemble": var(
            "gas_members",
            ks_m,
            "1",
            f"mean KS distance over disjoint groups of M members at K = {Ks[-1]:g}",
            experiment=E,
        ),
        "gas_ks_ensemble_floor": var(
            "gas_members", floor_m, "1", "0.8687/sqrt(M n), the sampling floor", experiment=E
        ),
        "gas_wall_seconds_ensemble": var(
            "gas_members", wall_m, "s", f"wall seconds of M members to K = {Ks[-1]:g}", experiment=E
        ),
    }
    coords = {
        "gas_K": _coord("gas_K", Ks, "1", "pair collisions per disk"),
        "gas_members": _coord("gas_members", ens, "1", "ensemble members"),
    }
    attrs = {"gas_stop_reasons": ",".join(sorted(reasons)), "gas_setup_seconds": clock.setup}
    return data, coords, rows, attrs


def exp_mixture(sz, seed):
    """The seed's mixture (half the disks of mass 4): the KS distance of each species' speeds
    to its Maxwell–Boltzmann law at the common kT = E/N, and |⟨E⟩_light/⟨E⟩_heavy − 1|
    (equipartition), pooled over members, against K (run time) and, at the last K, against
    the ensemble size."""
    clock = _Clock()
    Ks, u, e, sec, species, _, reasons = _speed_members(sz, seed, float(sz["mass_ratio"]), clock)
    nK, M, n = u.shape
    light = species == 0
    ks = np.empty((nK, 2))
    ratio_err = np.empty(nK)
    ratio_sem = np.empty(nK)
    for i in range(nK):
        for s, mask in enumerate((light, ~light)):
            ks[i, s] = ks_uniform(u[i][mask])
        el, eh = e[i][light].mean(), e[i][~light].mean()
        ratio_err[i] = abs(el / eh - 1.0)
        per = np.array([e[i, k][light[k]].mean() / e[i, k][~light[k]].mean() for k in range(M)])
        ratio_sem[i] = per.std(ddof=1) / math.sqrt(M) if M > 1 else np.nan
    floor = np.array([KS_MEAN / math.sqrt(light.sum()), KS_MEAN / math.sqrt((~light).sum())])
    wall = sec.sum(axis=1)
    ens = [int(m) for m in sz["ensemble"] if int(m) <= M]
    ks_m = np.empty((len(ens), 2))
    wall_m = []
    for j, m in enumerate(ens):
        for s in range(2):
            vals = []
            for g in range(M // m):
                sl = slice(g * m, (g + 1) * m)
                mask = light[sl] if s == 0 else ~light[sl]
                vals.append(ks_uniform(u[-1, sl][mask]))
            ks_m[j, s] = float(np.mean(vals))
        wall_m.append(m * float(np.mean(sec[-1])))
    rows = []
    for i, K in enumerate(Ks):
        rows.append(
            _row("mixture", "K", K, "KS distance, light / heavy (max)", ks[i].max(), wall[i])
        )
        rows.append(
            _row(
                "mixture", "K", K, "|<E>_light/<E>_heavy - 1|", ratio_err[i], wall[i], ratio_sem[i]
            )
        )
    rows += [
        _row(
            "mixture",
            f"members (K={Ks[-1]:g})",
            m,
            "KS distance (max of species)",
            ks_m[j].max(),
            wall_m[j],
        )
        for j, m in enumerate(ens)
    ]
    E = "mixture"
    from ..scenes.provenance import species_coord

    data = {
        "mix_ks": var(
            ("mix_K", "species"),
            ks,
            "1",
            "KS distance of the species' pooled speeds to its 2D Maxwell-Boltzmann law at kT = E/N",
            experiment=E,
        ),
        "mix_ks_floor": var(
            "species", floor, "1", "0.8687/sqrt(n_s), the sampling floor", experiment=E
        ),
        "mix_energy_ratio_error": var(
            "mix_K", ratio_err, "1", "|<E>_light/<E>_heavy - 1| (equipartition)", experiment=E
        ),
        "mix_energy_ratio_sem": var(
            "mix_K",
            ratio_sem,
            "1",
            "standard error of <E>_light/<E>_heavy over members",
            experiment=E,
        ),
        "mix_wall_seconds": var(
            "mix_K", wall, "s", "wall seconds of all members up to K", experiment=E
        ),
        "mix_ks_ensemble": var(
            ("mix_members", "species"),
            ks_m,
            "1",
            f"mean KS distance over disjoint groups of M members at K = {Ks[-1]:g}",
            experiment=E,
        ),
        "mix_wall_seconds_ensemble": var(
            "mix_members", wall_m, "s", f"wall seconds of M members to K = {Ks[-1]:g}", experiment=E
        ),
    }
    coords = {
        "mix_K": _coord("mix_K", Ks, "1", "pair collisions per disk"),
        "mix_members": _coord("mix_members", ens, "1", "ensemble members"),
        "species": species_coord(),
    }
    attrs = {"mix_stop_reasons": ",".join(sorted(reasons)), "mix_setup_seconds": clock.setup}
    return data, coords, rows, attrs


def exp_energy(sz, seed):
    """|E/E0 − 1| at ξ = 1 along one trajectory of a 1:4 mixture (half heavy, speed 1 in random
    directions, walls, φ = ``phi``: denser than the seed's gas so that 10⁷ collisions fit in
    the budget), at cumulative pair-collision counts ``collisions``."""
    from .. import packing

    clock = _Clock()
    n = int(sz["n"])
    t0 = _time.perf_counter()
    st, _ = packing.make_packing(
        n,
        float(sz["phi"]),
        None,
        "rsa",
        member_seed(seed, 0),
        mass_ratio=float(sz["mass_ratio"]),
        fraction_heavy=0.5,
        velocities="speed",
        v0=1.0,
    )
    clock.setup += _time.perf_counter() - t0
    e0 = st.kinetic_energy()
    cols = [int(c) for c in sz["collisions"]]
    err = np.empty(len(cols))
    wall = np.empty(len(cols))
    done = 0
    reasons = set()
    for i, c in enumerate(cols):
        res = clock.run(st, until_pp_collisions=max(c - done, 0))
        done += res.pp_collisions
        reasons.add(res.stop_reason)
        st = res.state
        err[i] = abs(st.kinetic_energy() / e0 - 1.0)
        wall[i] = clock.seconds
    rows = [
        _row("energy", "collisions", c, "|E/E0 - 1| at xi = 1", err[i], wall[i])
        for i, c in enumerate(cols)
    ]
    E = "energy"
    data = {
        "energy_rel_error": var(
            "energy_collisions",
            err,
            "1",
            "relative kinetic energy error |E/E0 - 1| at xi = 1",
            experiment=E,
        ),
        "energy_wall_seconds": var(
            "energy_collisions", wall, "s", "wall seconds up to this many collisions", experiment=E
        ),
    }
    coords = {
        "energy_collisions": _coord("energy_collisions", cols, "1", "pair collisions (cumulative)")
    }
    attrs = {
        "energy_n": n,
        "energy_phi": float(sz["phi"]),
        "energy_stop_reasons": ",".join(sorted(reasons)),
        "energy_setup_seconds": clock.setup,
    }
    return data, coords, rows, attrs


def _cooling_start(N, phi, seed_used, clock, equilibrate, mass_ratio=1.0):
    """N disks (RSA at φ, periodic unit box, Maxwellian), relaxed elastically for
    ``equilibrate`` collisions per disk, mean velocity removed, E/N = 1."""
    from .. import packing

    t0 = _time.perf_counter()
    st, _ = packing.make_packing(
        N,
        phi,
        None,
        "rsa",
        seed_used,
        velocities="maxwell",
        kT=1.0,
        mass_ratio=mass_ratio,
        fraction_heavy=0.5,
    )
    clock.setup += _time.perf_counter() - t0
    st = st.replace(boundary="periodic")
    if equilibrate > 0:
        st = clock.run(st, until_mean_collisions=equilibrate).state
    return _zero_momentum_scale(st, 1.0)


def _haff_point(xi, N, phi, M, ttau, equilibrate, seed, index, clock, reasons, cells):
    """``M`` cooling runs of N equal disks at φ and ξ sampled at t/τ = ``ttau`` (τ Enskog's,
    without the Sonine correction).  Returns a dict: ``E`` and ``local`` (M, t) arrays of
    T(t)/T_Haff(t) with T = E/N and T relative to the local flow on a ``cells`` × ``cells``
    grid (engine.theory.kinetic.local_temperature), ``flow`` (M, t) the flow energy over E,
    τ, the Sonine τ, the TC contact time and the mean final K."""
    r = math.sqrt(phi / (math.pi * N))
    sigma, n = 2.0 * r, float(N)
    tau = haff_tau(xi, n, sigma, phi, 1.0, 1.0)
    tau_s = haff_tau(xi, n, sigma, phi, 1.0, 1.0, sonine=True)
    tc = 1e-6 / float(enskog_frequency(n, sigma, phi, 1.0))
    times = ttau * tau
    TE, TL, FL = (np.full((M, ttau.size), np.nan) for _ in range(3))
    Kf = np.full(M, np.nan)
    for k in range(M):
        st = _cooling_start(N, phi, member_seed(seed, 1000 * index + k), clock, equilibrate)
        idx = [0]

        def on_sample(t, s, c, k=k, idx=idx):
            e = s.kinetic_energy()
            TE[k, idx[0]] = e / N
            TL[k, idx[0]], ef = local_temperature(
                s.x, s.y, s.vx, s.vy, s.mass, (s.box_width, s.box_height), cells
            )
            FL[k, idx[0]] = ef / e
            idx[0] += 1

        res = clock.run(
            st, xi=xi, tc=tc, until_time=float(times[-1]), sample_times=times, on_sample=on_sample
        )
        reasons.add(res.stop_reason)
        Kf[k] = 2.0 * res.pp_collisions / N
    h = haff_temperature(times, 1.0, tau)[None, :]
    return {
        "E": TE / h,
        "local": TL / h,
        "flow": FL,
        "tau": tau,
        "tau_sonine": tau_s,
        "tc": tc,
        "K": float(np.nanmean(Kf)),
    }


def _sem(q):
    M = q.shape[0]
    return np.nanstd(q, axis=0, ddof=1) / math.sqrt(M) if M > 1 else np.full(q.shape[1:], np.nan)


def _members(sz, N):
    """Members at N: at least ``members``, else ``disks`` // N (a fixed number of disks per
    point, so the standard error is about the same at every N)."""
    return max(int(sz["members"]), int(sz["disks"]) // int(N))


def exp_haff(sz, seed):
    """Homogeneous cooling of equal disks in a periodic box against Haff's law (module doc of
    :mod:`engine.theory.kinetic`): for each ξ and N, ``members`` runs or ``disks`` // N if
    more; ⟨T⟩(t)/T_Haff(t) on t/τ ∈ [0, t_max] for T = E/N and for T relative to the local
    flow (cells of ``flow_cell_mfp`` mean free paths), against τ without and with the first
    Sonine correction.  Then a scan of the area fraction (``phi_scan`` at ``phi_scan_N``
    disks, ξ = ``phi_scan_xi``, t ≤ t_few τ) and the elastic control of the collision
    frequency."""
    xis = [float(v) for v in sz["xi"]]
    Ns = [int(v) for v in sz["N"]]
    phi = float(sz["phi"])
    eq = float(sz["equilibrate"])
    cmfp = float(sz["flow_cell_mfp"])
    ttau = np.linspace(0.0, float(sz["t_max"]), int(sz["samples"]))
    few = ttau <= float(sz["t_few"]) + 1e-12
    i_few = int(np.nonzero(few)[0][-1])
    tf = float(ttau[i_few])
    shape = (len(xis), len(Ns))
    ratio, ratio_sem, ratio_l, ratio_l_sem = (np.full(shape + (ttau.size,), np.nan) for _ in "1234")
    dev_few, dev_all, noise, wall, taus, taus_s, tcs, kend = (
        np.full(shape, np.nan) for _ in range(8)
    )
    at = {k: np.full(shape, np.nan) for k in ("E", "local", "E_s", "local_s", "flow")}
    at_sem = {k: np.full(shape, np.nan) for k in at}
    members = np.array([_members(sz, N) for N in Ns])
    cells = np.array([flow_cells(N, phi, 1.0, cmfp) for N in Ns])
    reasons = set()
    clock = _Clock()
    rows = []
    for a, xi in enumerate(xis):
        for b, N in enumerate(Ns):
            s0 = clock.seconds
            pt = _haff_point(
                xi, N, phi, int(members[b]), ttau, eq, seed, b, clock, reasons, int(cells[b])
            )
            wall[a, b] = clock.seconds - s0
            taus[a, b], taus_s[a, b], tcs[a, b], kend[a, b] = (
                pt["tau"],
                pt["tau_sonine"],
                pt["tc"],
                pt["K"],
            )
            q, ql = pt["E"], pt["local"]
            ratio[a, b], ratio_sem[a, b] = np.nanmean(q, axis=0), _sem(q)
            ratio_l[a, b], ratio_l_sem[a, b] = np.nanmean(ql, axis=0), _sem(ql)
            d = np.abs(ratio[a, b] - 1.0)
            dev_few[a, b] = np.nanmax(d[few])
            dev_all[a, b] = np.nanmax(d)
            noise[a, b] = np.nanmax(ratio_sem[a, b])
            # T_Haff(t; τ) / T_Haff(t; τ_Sonine) turns a ratio against τ into one against τ_S
            t_abs = tf * pt["tau"]
            conv = float(
                haff_temperature(t_abs, 1.0, pt["tau"])
                / haff_temperature(t_abs, 1.0, pt["tau_sonine"])
            )
            for key, arr in (
                ("E", q[:, i_few]),
                ("local", ql[:, i_few]),
                ("E_s", q[:, i_few] * conv),
                ("local_s", ql[:, i_few] * conv),
                ("flow", pt["flow"][:, i_few]),
            ):
                at[key][a, b] = np.nanmean(arr)
                at_sem[key][a, b] = _sem(arr[:, None])[0]
            lab = f"haff xi={xi:g}"
            for key, what in (
                ("E", "E/N, Enskog tau"),
                ("local", f"local flow removed ({cells[b]}x{cells[b]}), Enskog tau"),
                ("E_s", "E/N, Sonine tau"),
                ("local_s", f"local flow removed ({cells[b]}x{cells[b]}), Sonine tau"),
            ):
                rows.append(
                    _row(
                        lab,
                        "N",
                        N,
                        f"|T/T_Haff - 1| at t = {tf:g} tau, {what}",
                        abs(at[key][a, b] - 1.0),
                        wall[a, b],
                        at_sem[key][a, b],
                    )
                )
            rows.append(
                _row(
                    lab,
                    "N",
                    N,
                    f"max |T/T_Haff - 1|, t <= {float(sz['t_max']):g} tau, E/N, Enskog tau",
                    dev_all[a, b],
                    wall[a, b],
                    noise[a, b],
                )
            )
    phis = [float(v) for v in sz["phi_scan"]]
    xs, Nsc = float(sz["phi_scan_xi"]), int(sz["phi_scan_N"])
    Ms = max(int(sz["phi_scan_members"]), int(sz["disks"]) // Nsc)
    tt = ttau[few]
    ps = {
        k: np.full(len(phis), np.nan)
        for k in ("dev", "sem", "wall", "omega", "omega_sem", "few_E_s", "few_local_s")
    }
    ps_sem = {k: np.full(len(phis), np.nan) for k in ("few_E_s", "few_local_s")}
    ps_ratio = np.full((len(phis), tt.size), np.nan)
    ps_ratio_l = np.full((len(phis), tt.size), np.nan)
    ps_cells = np.array([flow_cells(Nsc, ph, 1.0, cmfp) for ph in phis])
    for c, ph in enumerate(phis):
        s0 = clock.seconds
        pt = _haff_point(xs, Nsc, ph, Ms, tt, eq, seed, 100 + c, clock, reasons, int(ps_cells[c]))
        ps["wall"][c] = clock.seconds - s0
        ps_ratio[c] = np.nanmean(pt["E"], axis=0)
        ps_ratio_l[c] = np.nanmean(pt["local"], axis=0)
        ps["dev"][c] = np.nanmax(np.abs(ps_ratio[c] - 1.0))
        ps["sem"][c] = np.nanmax(_sem(pt["E"]))
        t_abs = tt[-1] * pt["tau"]
        conv = float(
            haff_temperature(t_abs, 1.0, pt["tau"]) / haff_temperature(t_abs, 1.0, pt["tau_sonine"])
        )
        for key, arr in (("few_E_s", pt["E"][:, -1]), ("few_local_s", pt["local"][:, -1])):
            ps[key][c] = np.nanmean(arr * conv)
            ps_sem[key][c] = _sem((arr * conv)[:, None])[0]
        rows.append(
            _row(
                f"haff xi={xs:g}, N={Nsc}",
                "phi",
                ph,
                f"|T/T_Haff - 1| at t = {tt[-1]:g} tau, local flow removed, Sonine tau",
                abs(ps["few_local_s"][c] - 1.0),
                ps["wall"][c],
                ps_sem["few_local_s"][c],
            )
        )
        # control: the elastic collision frequency of the same starts against Enskog's ω
        r = math.sqrt(ph / (math.pi * Nsc))
        om = float(enskog_frequency(float(Nsc), 2.0 * r, ph, 1.0))
        rates = []
        s0 = clock.seconds
        for k in range(int(sz["phi_scan_members"])):
            st = _cooling_start(Nsc, ph, member_seed(seed, 1000 * (100 + c) + k), clock, eq)
            res = clock.run(st, until_mean_collisions=float(sz["omega_collisions"]))
            rates.append(2.0 * res.pp_collisions / Nsc / res.state.time / om)
        ps["omega"][c] = float(np.mean(rates))
        ps["omega_sem"][c] = (
            float(np.std(rates, ddof=1) / math.sqrt(len(rates))) if len(rates) > 1 else np.nan
        )
        rows.append(
            _row(
                f"haff xi=1 control, N={Nsc}",
                "phi",
                ph,
                "|omega/omega_Enskog - 1| (elastic collision frequency)",
                abs(ps["omega"][c] - 1.0),
                clock.seconds - s0,
                ps["omega_sem"][c],
            )
        )
    E = "haff"
    dims2 = ("haff_xi", "haff_N")
    dims3 = dims2 + ("haff_t",)
    ttl = f"t = {tf:g} tau"
    data = {
        "haff_T_ratio": var(
            dims3, ratio, "1", "ensemble mean of T(t)/T_Haff(t), T = E/N, Enskog tau", experiment=E
        ),
        "haff_T_ratio_sem": var(
            dims3, ratio_sem, "1", "standard error of T(t)/T_Haff(t) over members", experiment=E
        ),
        "haff_T_ratio_local": var(
            dims3,
            ratio_l,
            "1",
            "ensemble mean of T_local(t)/T_Haff(t), T_local relative to the local flow",
            experiment=E,
        ),
        "haff_T_ratio_local_sem": var(
            dims3, ratio_l_sem, "1", "standard error of T_local/T_Haff", experiment=E
        ),
        "haff_deviation_few": var(
            dims2,
            dev_few,
            "1",
            f"max over t <= {float(sz['t_few']):g} tau of |<T>/T_Haff - 1| (E/N, Enskog tau)",
            experiment=E,
        ),
        "haff_deviation_all": var(
            dims2,
            dev_all,
            "1",
            f"max over t <= {float(sz['t_max']):g} tau of |<T>/T_Haff - 1| (E/N, Enskog tau)",
            experiment=E,
        ),
        "haff_noise": var(
            dims2, noise, "1", "max over t of the standard error of <T>/T_Haff", experiment=E
        ),
        "haff_wall_seconds": var(
            dims2, wall, "s", "wall seconds of the members (equilibration included)", experiment=E
        ),
        "haff_tau": var(
            dims2, taus, U_TIME, "Haff time tau = 2/(B sqrt(T0)), T0 = 1 (Enskog)", experiment=E
        ),
        "haff_tau_sonine": var(
            dims2,
            taus_s,
            U_TIME,
            "Haff time with the first Sonine correction, tau/(1 + 3 a2/16)",
            experiment=E,
        ),
        "haff_tc": var(
            dims2,
            tcs,
            U_TIME,
            "TC model contact time (1e-6 of the initial mean free time)",
            experiment=E,
        ),
        "haff_mean_collisions_final": var(
            dims2, kend, "1", "pair collisions per disk at the end", experiment=E
        ),
        "haff_members": var("haff_N", members, "1", "ensemble members at each N", experiment=E),
        "haff_flow_cells": var(
            "haff_N", cells, "1", "cells per side of the local-flow grid", experiment=E
        ),
    }
    for key, what in (
        ("E", "T/T_Haff, T = E/N, Enskog tau"),
        ("local", "T_local/T_Haff, Enskog tau"),
        ("E_s", "T/T_Haff, T = E/N, Sonine tau"),
        ("local_s", "T_local/T_Haff, Sonine tau"),
        ("flow", "flow energy over E (cell-averaged velocities)"),
    ):
        data[f"haff_few_{key}"] = var(dims2, at[key], "1", f"{what} at {ttl}", experiment=E)
        data[f"haff_few_{key}_sem"] = var(
            dims2, at_sem[key], "1", "standard error of it over members", experiment=E
        )
    data.update(
        {
            "haff_phi_scan_T_ratio": var(
                ("haff_phi", "haff_t_few"),
                ps_ratio,
                "1",
                f"ensemble mean of T/T_Haff at N = {Nsc}, xi = {xs:g} (E/N, Enskog tau)",
                experiment=E,
            ),
            "haff_phi_scan_T_ratio_local": var(
                ("haff_phi", "haff_t_few"),
                ps_ratio_l,
                "1",
                f"ensemble mean of T_local/T_Haff at N = {Nsc}, xi = {xs:g} (Enskog tau)",
                experiment=E,
            ),
            "haff_phi_scan_deviation": var(
                "haff_phi",
                ps["dev"],
                "1",
                f"max over t <= {float(sz['t_few']):g} tau of "
                f"|<T>/T_Haff - 1| at N = {Nsc}, xi = {xs:g}",
                experiment=E,
            ),
            "haff_phi_scan_noise": var(
                "haff_phi",
                ps["sem"],
                "1",
                "max over t of the standard error of <T>/T_Haff",
                experiment=E,
            ),
            "haff_phi_scan_few_E_s": var(
                "haff_phi", ps["few_E_s"], "1", f"T/T_Haff at {ttl}, E/N, Sonine tau", experiment=E
            ),
            "haff_phi_scan_few_E_s_sem": var(
                "haff_phi", ps_sem["few_E_s"], "1", "standard error of it", experiment=E
            ),
            "haff_phi_scan_few_local_s": var(
                "haff_phi",
                ps["few_local_s"],
                "1",
                f"T_local/T_Haff at {ttl}, Sonine tau",
                experiment=E,
            ),
            "haff_phi_scan_few_local_s_sem": var(
                "haff_phi", ps_sem["few_local_s"], "1", "standard error of it", experiment=E
            ),
            "haff_phi_scan_flow_cells": var(
                "haff_phi", ps_cells, "1", "cells per side of the local-flow grid", experiment=E
            ),
            "haff_phi_scan_wall_seconds": var(
                "haff_phi", ps["wall"], "s", "wall seconds of the members", experiment=E
            ),
            "haff_omega_ratio": var(
                "haff_phi",
                ps["omega"],
                "1",
                "elastic collision frequency over Enskog's "
                "2 sigma n g(sigma) sqrt(pi T/m) (control)",
                experiment=E,
            ),
            "haff_omega_ratio_sem": var(
                "haff_phi", ps["omega_sem"], "1", "standard error of it over members", experiment=E
            ),
        }
    )
    coords = {
        "haff_xi": _coord("haff_xi", xis, "1", "restitution coefficient"),
        "haff_N": _coord("haff_N", Ns, "1", "number of disks"),
        "haff_t": _coord("haff_t", ttau, "1", "time in units of tau"),
        "haff_phi": _coord("haff_phi", phis, "1", "area fraction (scan)"),
        "haff_t_few": _coord("haff_t_few", tt, "1", "time in units of tau (scan)"),
    }
    attrs = {
        "haff_area_fraction": phi,
        "haff_t_few_value": tf,
        "haff_flow_cell_mfp": cmfp,
        "haff_sonine_a2": ",".join(f"{float(sonine_a2(x)):.5f}" for x in xis),
        "haff_phi_scan_N": Nsc,
        "haff_phi_scan_xi": xs,
        "haff_phi_scan_members": Ms,
        "haff_equilibrate": float(sz["equilibrate"]),
        "haff_stop_reasons": ",".join(sorted(reasons)),
        "haff_setup_seconds": clock.setup,
    }
    return data, coords, rows, attrs


def exp_hcs(sz, seed):
    """Temperature ratio γ = T_heavy/T_light of the cooling 1:4 mixture (half heavy, equal
    radii, periodic, φ) against Garzó–Dufty's homogeneous cooling state (module doc): γ of a
    run is its mean over the samples with K_relax ≤ K ≤ K_end collisions per disk."""
    xis = [float(v) for v in sz["xi"]]
    Ns = [int(v) for v in sz["N"]]
    M = int(sz["members"])
    phi = float(sz["phi"])
    mr = float(sz["mass_ratio"])
    shape = (len(xis), len(Ns))
    gam, sem, err, wall = (np.full(shape, np.nan) for _ in range(4))
    theory = np.array([hcs_temperature_ratio(1.0, mr, 0.5, xi) for xi in xis])
    clock = _Clock()
    reasons = set()
    rows = []
    for a, xi in enumerate(xis):
        for b, N in enumerate(Ns):
            r = math.sqrt(phi / (math.pi * N))
            # time grid from Haff's τ of a one-mass gas of the mean mass (only the spacing)
            tau = haff_tau(xi, float(N), 2 * r, phi, 1.0, 0.5 * (1.0 + mr))
            omega0 = float(enskog_frequency(float(N), 2 * r, phi, 1.0, 0.5 * (1.0 + mr)))
            kmax = float(sz["K_end"])
            t_end = 4.0 * tau * (math.exp(kmax * (1 - xi * xi) / 4.0) - 1.0)
            times = np.linspace(0.0, t_end, 801)
            g_members = np.full(M, np.nan)
            s0 = clock.seconds
            for k in range(M):
                st = _cooling_start(
                    N,
                    phi,
                    member_seed(seed, 1000 * b + k),
                    clock,
                    float(sz["equilibrate"]),
                    mass_ratio=mr,
                )
                heavy = st.species == 1
                vals = []

                def on_sample(t, s, c, heavy=heavy, vals=vals):
                    if c["mean_collisions"] < float(sz["K_relax"]):
                        return
                    e = 0.5 * s.mass * (s.vx**2 + s.vy**2)
                    vals.append(e[heavy].mean() / e[~heavy].mean())

                res = clock.run(
                    st,
                    xi=xi,
                    tc=1e-6 / omega0,
                    until_mean_collisions=kmax,
                    until_time=float(times[-1]),
                    sample_times=times,
                    on_sample=on_sample,
                )
                reasons.add(res.stop_reason)
                if vals:
                    g_members[k] = float(np.mean(vals))
            wall[a, b] = clock.seconds - s0
            gam[a, b] = np.nanmean(g_members)
            sem[a, b] = np.nanstd(g_members, ddof=1) / math.sqrt(M) if M > 1 else np.nan
            err[a, b] = abs(gam[a, b] / theory[a] - 1.0)
            rows.append(
                _row(
                    f"hcs xi={xi:g}",
                    "N",
                    N,
                    "|gamma/gamma_GD - 1|",
                    err[a, b],
                    wall[a, b],
                    sem[a, b] / theory[a],
                )
            )
    E = "hcs"
    dims2 = ("hcs_xi", "hcs_N")
    data = {
        "hcs_gamma": var(
            dims2, gam, "1", "measured T_heavy/T_light (mean over members)", experiment=E
        ),
        "hcs_gamma_sem": var(dims2, sem, "1", "standard error of T_heavy/T_light", experiment=E),
        "hcs_gamma_theory": var(
            "hcs_xi",
            theory,
            "1",
            "Garzo-Dufty homogeneous cooling state T_heavy/T_light "
            "(Maxwellian approximation, d = 2)",
            experiment=E,
        ),
        "hcs_rel_error": var(dims2, err, "1", "|gamma/gamma_GD - 1|", experiment=E),
        "hcs_wall_seconds": var(dims2, wall, "s", "wall seconds of the members", experiment=E),
    }
    coords = {
        "hcs_xi": _coord("hcs_xi", xis, "1", "restitution coefficient"),
        "hcs_N": _coord("hcs_N", Ns, "1", "number of disks"),
    }
    attrs = {
        "hcs_phi": phi,
        "hcs_members": M,
        "hcs_mass_ratio": mr,
        "hcs_K_relax": float(sz["K_relax"]),
        "hcs_K_end": float(sz["K_end"]),
        "hcs_stop_reasons": ",".join(sorted(reasons)),
        "hcs_setup_seconds": clock.setup,
    }
    return data, coords, rows, attrs


def exp_crater(sz, seed, bed_cache):
    """The seed's crater (§3.5: 1000 bed disks, M/m = 25, R/r = 5, v0 = 5, ξ = 0.5, until 10 %
    of the energy is left): the standard error of the mean crater size against the number of
    members (at t_c = ``tc_point``), and the crater size against t_c (paired with the same
    beds; the shift is against the smallest positive t_c)."""
    from .. import packing, scenes

    M = int(sz["members"])
    Mt = min(int(sz["tc_members"]), M)
    tcs = [float(v) for v in sz["tc"]]
    tpoint = float(sz["tc_point"])
    if tpoint not in tcs:
        tcs = sorted(set(tcs) | {tpoint})
    t0 = _time.perf_counter()
    for k in range(M):
        packing.crater_bed(1000, scenes.member_seed(seed, k), root=bed_cache)
    setup = _time.perf_counter() - t0

    def point(tc, k):
        t = _time.perf_counter()
        ds = scenes.run_scene("crater", seed=seed, member=k, tc=tc, bed_cache=bed_cache)
        return (
            float(ds.crater_size),
            _time.perf_counter() - t,
            ds.attrs["stop_reason"],
            int(ds.attrs["events"]),
        )

    size = np.full((len(tcs), M), np.nan)
    sec = np.full((len(tcs), M), np.nan)
    events = np.full((len(tcs), M), np.nan)
    reasons = [dict() for _ in tcs]
    for i, tc in enumerate(tcs):
        for k in range(M if tc == tpoint else Mt):
            size[i, k], sec[i, k], why, events[i, k] = point(tc, k)
            reasons[i][why] = reasons[i].get(why, 0) + 1
    ip = tcs.index(tpoint)
    ens = [int(m) for m in sz["ensemble"] if 2 <= int(m) <= M]
    sem_m = np.array([size[ip, :m].std(ddof=1) / math.sqrt(m) for m in ens])
    mean_m = np.array([size[ip, :m].mean() for m in ens])
    wall_m = np.array([np.sum(sec[ip, :m]) for m in ens])
    pos = [t for t in tcs if t > 0]
    iref = tcs.index(min(pos))
    sz_tc = np.nanmean(size[:, :Mt], axis=1)
    sz_sem = np.nanstd(size[:, :Mt], axis=1, ddof=1) / math.sqrt(Mt)
    diff = size[:, :Mt] - size[iref, :Mt][None, :]
    shift = np.abs(np.mean(diff, axis=1))
    shift_sem = np.std(diff, axis=1, ddof=1) / math.sqrt(Mt)
    shift[iref] = np.nan
    shift_sem[iref] = np.nan
    wall_tc = np.nansum(sec[:, :Mt], axis=1)
    ev_tc = np.nanmean(events[:, :Mt], axis=1)
    why = [",".join(f"{k}:{v}" for k, v in sorted(r.items())) for r in reasons]
    rows = [
        _row(
            "crater",
            f"members (tc={tpoint:g})",
            m,
            "standard error of crater size",
            sem_m[j],
            wall_m[j],
        )
        for j, m in enumerate(ens)
    ]
    for i, tc in enumerate(tcs):
        rows.append(
            _row(
                "crater",
                f"tc ({Mt} members)",
                tc,
                f"|size - size(tc={tcs[iref]:g})| (size {sz_tc[i]:.3f}; {why[i]})",
                shift[i] if i != iref else 0.0,
                wall_tc[i],
                shift_sem[i],
            )
        )
    E = "crater"
    data = {
        "crater_sem": var(
            "crater_members",
            sem_m,
            "1",
            "standard error of the mean crater size over M members",
            experiment=E,
        ),
        "crater_mean": var(
            "crater_members", mean_m, "1", "mean crater size of M members", experiment=E
        ),
        "crater_wall_seconds": var(
            "crater_members", wall_m, "s", "wall seconds of M members", experiment=E
        ),
        "crater_size_tc": var("crater_tc", sz_tc, "1", "mean crater size", experiment=E),
        "crater_size_tc_sem": var("crater_tc", sz_sem, "1", "standard error of it", experiment=E),
        "crater_tc_shift": var(
            "crater_tc",
            shift,
            "1",
            "|mean paired difference of the crater size from the smallest positive tc|",
            experiment=E,
        ),
        "crater_tc_shift_sem": var(
            "crater_tc", shift_sem, "1", "standard error of the paired difference", experiment=E
        ),
        "crater_tc_wall_seconds": var(
            "crater_tc", wall_tc, "s", f"wall seconds of {Mt} members", experiment=E
        ),
        "crater_tc_events": var("crater_tc", ev_tc, "1", "mean events per run", experiment=E),
        "crater_tc_stop_reasons": var(
            "crater_tc",
            np.array(why, dtype=object),
            "1",
            "stop reasons (reason:count)",
            experiment=E,
        ),
    }
    coords = {
        "crater_members": _coord("crater_members", ens, "1", "ensemble members"),
        "crater_tc": _coord("crater_tc", tcs, U_TIME, "TC model contact time"),
    }
    attrs = {
        "crater_tc_reference": tcs[iref],
        "crater_tc_point": tpoint,
        "crater_bed_cache": str(bed_cache),
        "crater_setup_seconds": setup,
    }
    return data, coords, rows, attrs


def _warm():
    """Compile (or load) every kernel the report uses, so no timing includes compilation."""
    from .. import make_state, packing, run

    st, _ = packing.make_packing(60, 0.3, None, "rsa", 0, velocities="speed", v0=1.0)
    run(st, until_mean_collisions=2, progress=False)
    run(st, xi=0.5, tc=1e-4, until_mean_collisions=2, progress=False)
    run(
        st.replace(boundary="periodic"),
        xi=0.9,
        tc=1e-6,
        until_mean_collisions=2,
        sample_times=[0.01],
        on_sample=lambda *a: None,
        progress=False,
    )
    pair = make_state(
        [0.0, -0.5], [0.0, 0.05], [0.0, 1.0], [0.0, 0.0], [0.1, 0.001], [1e6, 1.0], boundary="open"
    )
    run(pair, progress=False)


def build(
    quick=False, sizes=None, seed=SEED, bed_cache="results/packings", experiments=None, log=None
):
    """Run the experiments; return (Dataset, rows of the table)."""
    import xarray as xr

    from .. import __version__, source_hash
    from ..scenes import git_commit

    sz = resolve_sizes(quick, sizes)
    todo = list(EXPERIMENTS if experiments is None else experiments)
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    t_all = _time.perf_counter()
    _warm()
    seeds = {e: int(seed) + SEED_OFFSETS.get(e, 0) for e in EXPERIMENTS}
    data, coords, rows = {}, {}, []
    attrs = {
        **cf.global_attrs(
            "error against run time (work-precision) of the hard-disk experiments",
            "engine.reports.worktime",
            refs=("scattering", "maxwell", "haff", "mixture", "packing"),
        ),
        "quick": int(bool(quick)),
        "sizes": json.dumps({e: sz[e] for e in todo}),
        "experiments": ",".join(todo),
        "seed": int(seed),
        "engine_version": __version__,
        "engine_source_hash": source_hash(),
        "git_commit": git_commit(),
        "load_average": np.array(load, np.float64),
        "cpu_count": os.cpu_count() or 0,
        "python_version": platform.python_version(),
        "numpy_version": np.__version__,
        "platform": platform.platform(),
        "wall_seconds_definition": "perf_counter around the engine calls, compilation "
        "and random starts excluded (see engine/reports/worktime.py)",
    }
    for e in EXPERIMENTS:
        attrs[f"seed_{e}"] = seeds[e]
    for e in todo:
        t0 = _time.perf_counter()
        if e == "scattering":
            out = exp_scattering(sz[e], seeds[e])
        elif e == "gas":
            out = exp_gas(sz[e], seeds[e])
        elif e == "mixture":
            out = exp_mixture(sz[e], seeds[e])
        elif e == "energy":
            out = exp_energy(sz[e], seeds[e])
        elif e == "haff":
            out = exp_haff(sz[e], seeds[e])
        elif e == "hcs":
            out = exp_hcs(sz[e], seeds[e])
        elif e == "crater":
            out = exp_crater(sz[e], seeds[e], bed_cache)
        else:
            raise ValueError(f"unknown experiment {e!r}")
        d, c, r, a = out
        data.update(d)
        coords.update(c)
        rows += r
        attrs.update(a)
        attrs[f"{e}_total_seconds"] = _time.perf_counter() - t0
        if log is not None:
            log(f"{e}: {_time.perf_counter() - t0:.1f} s")
    attrs["total_seconds"] = _time.perf_counter() - t_all
    attrs["created"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    ds = xr.Dataset(data_vars=data, coords=coords, attrs=attrs)
    return ds, rows


def markdown(ds, rows) -> str:
    a = ds.attrs
    lines = [
        "# Error against run time",
        "",
        f"engine {a['engine_version']} (source {a['engine_source_hash']}, git "
        f"{a['git_commit']}), created {a['created']}, "
        f"{'quick' if a['quick'] else 'full'} sizes, base seed {a['seed']} "
        f"(experiment seeds: "
        + ", ".join(f"{e} {a['seed_' + e]}" for e in EXPERIMENTS)
        + f"); load average at start {', '.join(f'{x:.2f}' for x in a['load_average'])} "
        f"on {a['cpu_count']} CPUs; whole report {a['total_seconds']:.0f} s.",
        "",
        "Wall seconds: perf_counter around the engine calls (compilation and random "
        "starts excluded); where a knob value continues a trajectory (K, collisions) the "
        "seconds are those spent up to it.  ± is the standard error over members where "
        "there is one.  See engine/reports/worktime.py for every definition.",
        "",
        "| experiment | knob | value | error measure | error | ± | wall s |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['experiment']} | {r['knob']} | {fmt(r['value'])} | "
            f"{cell(r['measure'])} | {fmt(r['error'])} | {fmt(r['sem'])} | "
            f"{r['wall']:.3g} |"
        )
    notes = []
    if "scat_mass_ratio_floor" in a:
        notes.append(
            f"scattering: |θ − θ_exact| has the floor of the finite mass ratio "
            f"m2/m1 = {a['scat_mass_ratio_floor']:g} (physics, not error)."
        )
    if "gas_ks_floor" in ds:
        notes.append(
            f"gas: the KS floor of the pooled sample is "
            f"{float(ds.gas_ks_floor[0]):.3g} (0.8687/√n)."
        )
    if "energy_rel_error" in ds:
        c = ds.energy_collisions.values.astype(float)
        er = ds.energy_rel_error.values
        ok = er > 0
        if ok.sum() >= 2:
            slope = np.polyfit(np.log(c[ok]), np.log(er[ok]), 1)[0]
            notes.append(
                f"energy: |E/E0 − 1| grows like collisions^{slope:.2f} "
                f"(a random walk of round-off would give 0.5); "
                f"{er[-1]:.3g} after {c[-1]:.0e} collisions, "
                f"{er[-1] / c[-1]:.2g} per collision."
            )
    if "hcs_gamma_theory" in ds:
        notes.append(
            "hcs: γ_GD = "
            + ", ".join(
                f"{float(g):.4f} (ξ = {float(x):g})"
                for x, g in zip(ds.hcs_xi.values, ds.hcs_gamma_theory.values)
            )
            + "; measured γ = "
            + ", ".join(
                f"{float(g):.4f} ± {float(s):.4f} (ξ = {float(x):g}, N = {int(nn)})"
                for x, gg, ss in zip(ds.hcs_xi.values, ds.hcs_gamma.values, ds.hcs_gamma_sem.values)
                for nn, g, s in zip(ds.hcs_N.values, gg, ss)
            )
            + "."
        )
    for k in ("gas", "mix", "energy", "haff", "hcs"):
        if f"{k}_stop_reasons" in a:
            notes.append(f"{k} stop reasons: {a[k + '_stop_reasons']}.")
    if notes:
        lines += ["", "Notes:", ""] + [f"- {s}" for s in notes]
    return "\n".join(lines) + "\n"


def write(ds, rows, out_nc=None, out_md=None, out_png=None):
    from ..io import to_netcdf, write_text

    if out_nc:
        to_netcdf(ds, out_nc)
    if out_md:
        write_text(out_md, markdown(ds, rows))
    if out_png:
        from .figures import worktime_figure

        worktime_figure(ds, out_png)

"""The seed paper's five experiments as scenes: build the start, run, write one netCDF file.

A scene is one point of an experiment (one ensemble member, one sweep point): it builds its
start (with :mod:`engine.configs`), runs :func:`engine.run` with only the features it needs,
and returns an :class:`xarray.Dataset` holding what its figure needs plus provenance.  Files
of many members or sweep points are merged by :mod:`engine.merge`.

    from engine import scenes
    ds = scenes.run_scene("gas", n=400, member=3)        # or scenes.gas(n=400, member=3)
    scenes.write_scene("crater", "out.nc", mass_ratio=50)

    python -m engine scene gas --set n=400 --set member=3 --out gas_3.nc
    python -m engine scene crater --params               # list parameters and defaults
    python -m engine show gas_3.nc

========================  =====================================================  ==========
scene                     seed experiment                                        ensemble
========================  =====================================================  ==========
``scattering``            §3.1, fig. 1: θ(b) of a light disk off a heavy one     --
``gas``                   §3.2, fig. 2: speed distribution of 1000 equal disks   15 members
``mixture``               §3.3, fig. 3: speeds of a 1:4 mass mixture             5 members
``energy_decay``          §3.4, fig. 4: ⟨E⟩(t) of the mixture at ξ = 1, 0.9, 0.8  per ξ
``crater``                §3.5, figs. 5–6: crater of a projectile in a bed       sweeps
========================  =====================================================  ==========

Parameters
----------
Every parameter has the paper's default and is overridden by keyword (Python) or
``--set key=value`` (command line); an unknown key or a bad value raises
:class:`engine.errors.InputError` before anything runs (exit status 2, nothing written).
Lists (``b``) are comma-separated numbers or ``start:stop:count`` (numpy.linspace).  Every
scene takes ``seed`` and ``member``; the random generator's seed is
``seed_used = SeedSequence([seed, member]).generate_state(1)[0]`` (:func:`member_seed`), so
members are independent streams and a (seed, member) pair always gives the same start
(the gas, mixture and energy-decay scenes of one pair share positions and directions; the
crater's bed is the cached packing of that seed).

Provenance
----------
Global attributes: ``scene``, every parameter under its own name (``xi_wall`` resolved to
the value used), ``seed``, ``member``, ``seed_used``, ``engine_version``,
``engine_source_hash``, ``git_commit`` (``git rev-parse HEAD`` of the source tree,
``-dirty`` when engine/ differs from it, ``unknown`` outside git), ``wall_seconds`` (event
loops, compilation excluded), ``events``, ``pp_collisions``, ``wall_collisions``,
``energy_error`` = |E_final/E_initial − 1| where no collision dissipates (else
``energy_fraction_final`` = E_final/E_initial), ``stop_reason``, ``created`` (UTC).
Variables carry ``units`` and ``long_name``.  Units are the simulation's reduced units: box
side 1, light-disk mass 1, time such that speeds are box lengths per time unit.

Files are described variable by variable in README.md (section "Scenes").
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import functools
import math
import subprocess
from pathlib import Path

import numpy as np

from . import __version__, source_hash
from . import analysis as A
from .errors import InputError

#: default impact parameters of the scattering scene: 0 to 0.12 in steps of 0.001 (R12 = 0.101)
B_DEFAULT = tuple(float(v) for v in np.round(np.linspace(0.0, 0.12, 121), 12))

U_LEN = "box length"
U_VEL = "box length / time unit"
U_MASS = "mass unit"
U_EN = "mass unit * (box length / time unit)^2"
U_TIME = "time unit"


# ============================================================================= parameters

@dataclasses.dataclass(frozen=True)
class Param:
    """One scene parameter: name, paper default, kind (int, float, floats, float_or_none,
    str), a check on the value (a predicate and the phrase saying what it must be), help."""

    name: str
    default: object
    kind: str
    help: str
    ok: object = None
    must: str = ""

    def convert(self, value, scene):
        """The value as this parameter's type, from a string (``--set``) or a Python value."""
        where = f"scene {scene}: parameter {self.name}"
        text = value if isinstance(value, str) else None
        try:
            if self.kind == "int":
                if isinstance(value, bool):
                    raise ValueError
                f = float(value)
                if not (math.isfinite(f) and f.is_integer()):
                    raise ValueError
                v = int(f)
            elif self.kind == "float":
                if isinstance(value, bool):
                    raise ValueError
                v = float(value)
                if not math.isfinite(v):
                    raise ValueError
            elif self.kind == "float_or_none":
                if value is None or (text is not None and text.strip().lower() in ("", "none")):
                    v = None
                else:
                    v = float(value)
                    if not math.isfinite(v):
                        raise ValueError
            elif self.kind == "floats":
                v = _floats(value)
            elif self.kind == "str":
                if not isinstance(value, str) or not value:
                    raise ValueError
                v = value
            else:  # pragma: no cover - a programming error in the tables below
                raise AssertionError(self.kind)
        except (TypeError, ValueError):
            what = {"int": "an integer", "float": "a finite number",
                    "float_or_none": "a finite number or 'none'",
                    "floats": "comma-separated finite numbers or start:stop:count",
                    "str": "a non-empty string"}[self.kind]
            raise InputError(f"{where} must be {what}, got {value!r}") from None
        if self.ok is not None and v is not None and not self.ok(v):
            raise InputError(f"{where} must be {self.must}, got {_fmt(v)}")
        return v


def _floats(value) -> tuple:
    if isinstance(value, str):
        parts = value.split(":")
        if len(parts) == 3:
            a, b, k = float(parts[0]), float(parts[1]), float(parts[2])
            if not (k.is_integer() and k >= 1):
                raise ValueError
            vals = np.linspace(a, b, int(k))
        else:
            vals = np.array([float(s) for s in value.split(",")])
    else:
        vals = np.atleast_1d(np.asarray(value, dtype=np.float64))
    if vals.ndim != 1 or vals.size == 0 or not np.all(np.isfinite(vals)):
        raise ValueError
    return tuple(float(v) for v in vals)


def _fmt(v) -> str:
    if isinstance(v, tuple):
        return ",".join(f"{x:g}" for x in v) if len(v) <= 8 else \
            f"{len(v)} values {v[0]:g}..{v[-1]:g}"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


_pos = (lambda v: v > 0, "positive")
_nonneg = (lambda v: v >= 0, ">= 0")
_unit = (lambda v: 0.0 <= v <= 1.0, "in [0, 1]")
_open_unit = (lambda v: 0.0 < v < 1.0, "in (0, 1)")
_count0 = (lambda v: v >= 0, "an integer >= 0")


def _P(name, default, kind, help, check=None):
    ok, must = check if check is not None else (None, "")
    return Param(name, default, kind, help, ok, must)


def _common():
    return [_P("seed", 0, "int", "base seed of the experiment", _count0),
            _P("member", 0, "int", "ensemble member (its own random stream)", _count0)]


def _gas_params(mass_ratio):
    ps = [_P("n", 1000, "int", "number of disks", (lambda v: v >= 2, "an integer >= 2")),
          _P("radius", 0.001, "float", "disk radius r", _pos),
          _P("mass", 1.0, "float", "mass m (of the light disks, m0)", _pos)]
    if mass_ratio is not None:
        ps += [_P("mass_ratio", mass_ratio, "float", "heavy/light mass",
                  (lambda v: v >= 1, ">= 1")),
               _P("fraction_heavy", 0.5, "float", "fraction of heavy disks", _open_unit)]
    ps += [_P("v0", 1.0, "float", "initial speed of every disk (random directions)", _pos)]
    return ps


# ============================================================================= small helpers

def member_seed(seed: int, member: int) -> int:
    """The seed a member's generators use: SeedSequence([seed, member]).generate_state(1)[0]
    (a uint32; numpy's SeedSequence mixes the pair so neighbouring members are independent)."""
    return int(np.random.SeedSequence([int(seed), int(member)]).generate_state(1)[0])


def crater_bed_file(n=1000, seed=0, member=0, root="results/packings") -> Path:
    """The cached bed file a crater scene point of (n, seed, member) reads or makes: for a
    workflow rule's input (see engine.configs.crater_bed_path)."""
    from . import configs
    return configs.crater_bed_path(int(n), member_seed(seed, member), root)


@functools.lru_cache(maxsize=1)
def git_commit() -> str:
    """``git rev-parse HEAD`` of the tree this engine lives in, with ``-dirty`` appended when
    engine/ has changes not in HEAD; ``unknown`` when git or the repository is missing."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True,
                              text=True, timeout=10)
        if head.returncode != 0:
            return "unknown"
        commit = head.stdout.strip()
        diff = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--", "."],
                              capture_output=True, text=True, timeout=10)
        if diff.returncode == 0 and diff.stdout.strip():
            commit += "-dirty"
        return commit
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _var(dims, data, units, long_name, **extra):
    attrs = {"units": units, "long_name": long_name}
    attrs.update(extra)
    return (dims, np.asarray(data), attrs)


_SPECIES_ATTRS = {"long_name": "species", "units": "1", "flag_values": np.array([0, 1], np.int8),
                  "flag_meanings": "light heavy"}


def _species_coord():
    return ("species", np.array([0, 1], np.int8), dict(_SPECIES_ATTRS))


def _provenance(name, p, runs, xi_all_one, extra=None) -> dict:
    """Global attributes: scene, parameters, seeds, engine and run records (module doc)."""
    attrs = {"title": f"hard-disk scene {name}", "scene": name,
             "source": "engine.scenes (event-driven hard disks; Lauten's five experiments)",
             "Conventions": "CF-1.8"}
    for k, v in p.items():
        if v is None:  # netCDF has no null attribute; the scenes resolve their Nones first
            v = "none"
        attrs[k] = np.array(v, np.float64) if isinstance(v, tuple) else v
    attrs["seed_used"] = member_seed(p["seed"], p["member"])
    attrs["engine_version"] = __version__
    attrs["engine_source_hash"] = source_hash()
    attrs["git_commit"] = git_commit()
    attrs["wall_seconds"] = float(sum(r.wall_seconds for r in runs))
    attrs["compile_seconds"] = float(sum(r.compile_seconds for r in runs))
    attrs["events"] = int(sum(r.events for r in runs))
    attrs["pp_collisions"] = int(sum(r.pp_collisions for r in runs))
    attrs["wall_collisions"] = int(sum(r.wall_collisions for r in runs))
    e0 = np.array([r.energy_initial for r in runs])
    e1 = np.array([r.energy_final for r in runs])
    if xi_all_one:
        attrs["energy_error"] = float(np.max(np.abs(e1 / e0 - 1.0)))
    else:
        attrs["energy_fraction_final"] = float(e1.sum() / e0.sum())
    reasons = sorted({r.stop_reason for r in runs})
    attrs["stop_reason"] = ",".join(reasons)
    attrs.update(extra or {})
    attrs["created"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    return attrs


def _dataset(data_vars, coords, attrs):
    import xarray as xr
    return xr.Dataset(data_vars=data_vars, coords=coords, attrs=attrs)


def _speed_start(p, mass_ratio=1.0, fraction_heavy=0.5):
    """The seed's start for §3.2–3.4: n disks of radius r at uniform random non-overlapping
    positions in the unit box (random sequential addition, engine.configs), each with speed
    v0 in a uniformly random direction; a fraction ``fraction_heavy`` has mass
    ``mass_ratio`` × m (species 1)."""
    from . import configs
    st, _ = configs.make_packing(p["n"], None, None, "rsa", member_seed(p["seed"], p["member"]),
                                 radii=np.full(p["n"], p["radius"]), mass=p["mass"],
                                 mass_ratio=mass_ratio, fraction_heavy=fraction_heavy,
                                 velocities="speed", v0=p["v0"])
    return st


# ============================================================================= scenes

def _scattering(p):
    """Scattering angle θ(b) of a light disk off a heavy one at rest (seed §3.1, figure 1).

    Start: disk 1 (radius r1 = 0.1, mass m1 = 1e6) at rest at the origin; disk 2 (r2 = 0.001,
    m2 = 1) at (−(R12 + gap), b) moving at (v, 0), R12 = r1 + r2, for each b of the list
    ``b`` (dimension ``b``).  Run: ξ = 1 in an open system (no walls, no grid; the engine
    ends the run by itself, ``no_events``, once the disks separate for good).

    Records θ, the measured angle between disk 2's initial and final velocities
    (atan2(|v0 × v|, v0 · v), in [0, π]), the infinite-mass law θ_exact = 2 arccos(b/R12)
    (0 for b ≥ R12; b = R12 cos(θ/2), the seed's "exact relationship") and the finite-mass
    two-body law θ_two_body = atan2(sin χ, cos χ + m2/m1), χ = 2 arccos(b/R12) (Landau &
    Lifshitz, Mechanics eq. 16.5).  The engine matches θ_two_body to round-off: measured
    ≤ 1e-15 for b ≤ 0.99 R12, 3e-13 at b = R12(1 − 1e-9), 8e-11 at R12(1 − 1e-12) (near
    grazing the error grows with the slope |dθ/db| = 2/√(R12² − b²)).  θ_exact differs from
    both by ≈ (m2/m1) sin χ, up to 1e-6 at m1 = 1e6, which is the physics of a finite mass
    ratio, not an error (with m1 = 1e12 the difference drops below 1e-12).

    Leaves out: walls (they would only add events after the scattering), the cell grid
    (two disks), the TC model (ξ = 1) and any time sampling (the figure needs only the final
    velocity).  One engine run per b; the per-run counters are summed in the attributes,
    ``energy_error`` is the largest over b.
    """
    from . import make_state, run

    r1, m1, r2, m2, v = p["r1"], p["m1"], p["r2"], p["m2"], p["v"]
    R12 = r1 + r2
    b = np.asarray(p["b"], dtype=np.float64)
    theta = np.empty(b.size)
    runs = []
    for k, bk in enumerate(b):
        st = make_state([0.0, -(R12 + p["gap"])], [0.0, bk], [0.0, v], [0.0, 0.0], [r1, r2],
                        [m1, m2], boundary="open")
        res = run(st, xi=1.0)
        runs.append(res)
        f = res.state
        theta[k] = A.scattering_angle(v, 0.0, f.vx[1], f.vy[1])
    data = {
        "theta": _var("b", theta, "rad", "measured scattering angle of the light disk"),
        "theta_exact": _var("b", A.theta_exact(b, R12), "rad",
                            "infinite-mass law 2 arccos(b/R12)"),
        "theta_two_body": _var("b", A.theta_two_body(b, R12, m1, m2), "rad",
                               "two-body law atan2(sin chi, cos chi + m2/m1)"),
    }
    coords = {"b": ("b", b, {"units": U_LEN, "long_name": "impact parameter"})}
    attrs = _provenance("scattering", p, runs, True, {"R12": R12})
    return _dataset(data, coords, attrs)


def _gas(p):
    """Speed distribution of a gas of equal disks (seed §3.2, figure 2).

    Start: n = 1000 disks (m = 1, r = 0.001) at random positions in the unit box, speed
    v0 = 1 in random directions (:func:`_speed_start`).  Run: walls, ξ = 1, until the mean
    number of pair collisions per disk reaches ``mean_collisions`` K = 50.

    Choice of K, measured (15 members of 1000 disks, speeds pooled, 15000 in all, KS
    distance to the 2D Maxwell–Boltzmann law at kT = E/N = 0.5; the sampling floor is
    ≈ 0.87/√15000 = 0.007): K = 0: 0.632 (all speeds at v0), 1: 0.300, 2: 0.163,
    3: 0.094, 5: 0.038, 10: 0.0089 (p = 0.18), 20: 0.0063 (p = 0.58), 50: 0.0055 (p = 0.76),
    100: 0.0058 (p = 0.69).  The law is reached, within sampling noise, after ~10 collisions
    per disk; K = 50 is five times that, at a cost of ~0.15 s of event loop per member.

    Records the initial and final speeds (dimension ``particle``) and kT = E/N, the
    temperature of the theory curve f(v) = (m v/kT) exp(−m v²/2kT).

    Leaves out: time sampling and energy records (the figure is two histograms), the TC
    model (ξ = 1), positions (nothing plots them).
    """
    from . import run

    st = _speed_start(p)
    res = run(st, xi=1.0, until_mean_collisions=p["mean_collisions"])
    f = res.state
    kT = A.temperature(st.mass, st.vx, st.vy)
    data = {
        "speed_initial": _var("particle", np.hypot(st.vx, st.vy), U_VEL, "initial speed"),
        "speed": _var("particle", np.hypot(f.vx, f.vy), U_VEL, "final speed"),
        "kT": _var((), kT, U_EN, "temperature kT = E/N (2D: mean kinetic energy per disk)"),
    }
    attrs = _provenance("gas", p, [res], True,
                        {"time_final": f.time,
                         "mean_collisions_final": 2.0 * res.pp_collisions / st.n})
    return _dataset(data, {}, attrs)


def _mixture(p):
    """Speed distributions of a two-mass mixture (seed §3.3, figure 3).

    Start: as ``gas``, with a random half (``fraction_heavy``) of the disks of mass
    ``mass_ratio`` × m0 = 4 (species 1, heavy) and the rest of mass m0 = 1 (species 0,
    light).  Run: walls, ξ = 1, until K = ``mean_collisions`` = 50 collisions per disk.

    Choice of K, measured on 15 members of 1000 disks: the gap
    (⟨E⟩_heavy − ⟨E⟩_light)/kT is 1.20 at K = 0, 0.67 at 1, 0.39 at 2, 0.22 at 3,
    0.064 ± 0.013 at 5, 0.024 ± 0.014 at 10, 0.013 ± 0.012 at 20, 0.005 ± 0.018 at 50; the
    pooled KS distances of each species to its Maxwell–Boltzmann law at kT = 1.25 reach the
    sampling floor (p > 0.2) from K = 10.  Equipartition between unequal masses is slower
    than the relaxation of one gas (a 1:4 collision passes on at most 16/25 of the energy),
    and K = 50 is well past it.

    Theory: kT = ⟨½ m v0²⟩ = (0.5 + 2)/2 = 1.25 (⟨E⟩ = kT per disk in 2D), so
    ⟨E⟩_light = ⟨E⟩_heavy = 1.25 and ⟨v⟩ = √(π kT/2m) = 1.4012 (m = 1), 0.7006 (m = 4); the
    seed measured 1.275, 1.225 and 1.404, 0.697.

    Records initial and final speeds and the species of each disk (dimension ``particle``),
    the mass, ⟨v⟩ and ⟨E⟩ of each species (dimension ``species``: 0 light, 1 heavy) and kT.

    Leaves out: time sampling (figure 3 is histograms at the end; ⟨E⟩(t) is the
    energy_decay scene), the TC model (ξ = 1), positions.
    """
    from . import run

    st = _speed_start(p, p["mass_ratio"], p["fraction_heavy"])
    res = run(st, xi=1.0, until_mean_collisions=p["mean_collisions"])
    f = res.state
    sp = st.species.astype(np.int8)
    mv, me, _, _, _ = A.species_means(f.mass, f.vx, f.vy, sp, 2)
    kT = A.temperature(st.mass, st.vx, st.vy)
    data = {
        "speed_initial": _var("particle", np.hypot(st.vx, st.vy), U_VEL, "initial speed"),
        "speed": _var("particle", np.hypot(f.vx, f.vy), U_VEL, "final speed"),
        "particle_species": _var("particle", sp, "1", "species of the disk",
                                 flag_values=np.array([0, 1], np.int8),
                                 flag_meanings="light heavy"),
        "species_mass": _var("species", [p["mass"], p["mass"] * p["mass_ratio"]], U_MASS,
                             "mass of the species"),
        "mean_speed": _var("species", mv, U_VEL, "final mean speed of the species"),
        "mean_energy": _var("species", me, U_EN, "final mean kinetic energy of the species"),
        "kT": _var((), kT, U_EN, "temperature kT = E/N (2D: mean kinetic energy per disk)"),
    }
    attrs = _provenance("mixture", p, [res], True,
                        {"time_final": f.time,
                         "mean_collisions_final": 2.0 * res.pp_collisions / st.n})
    return _dataset(data, {"species": _species_coord()}, attrs)


def _energy_decay(p):
    """Mean kinetic energy of the mixture over time, elastic or not (seed §3.4, figure 4).

    Start: the mixture's (same (seed, member), same start).  Run: walls, restitution ξ
    (pair collisions; ``xi_wall``, default ξ, for the walls as in the engine), until time
    ``t_end`` = 20, sampled at ``samples`` = 201 evenly spaced times from 0 (dimension
    ``time``).  Where ξ < 1 (or ξ_wall < 1) the TC model runs with contact time
    ``tc`` = 1e-8: a collision of a disk within tc of its previous one is elastic, which
    prevents inelastic collapse.  tc is 1e-8 of the mean free time (~0.2 here: K grows by
    ~6 per time unit at the start), so it changes nothing in a dilute gas but the rare
    collapse; at ξ = 1 no TC model runs (the attribute ``tc_used`` says which).

    t_end = 20: at ξ = 1 the two species share their energy by t ≈ 2 (K ≈ 12) and the run
    reaches K ≈ 120; at ξ = 0.9 the mean energy falls to ~1 % of its start by t = 20 and at
    ξ = 0.8 to ~0.3 %, the collisions per disk slowing as the gas cools (K ≈ 31 and 20).

    Records per sample time: the mean collisions per disk and the mean kinetic energy of the
    light disks, the heavy ones (dimension ``species``) and of all disks.

    Leaves out: speeds and positions (figure 4 plots energies only), the TC model at ξ = 1.
    """
    from . import run

    xi = p["xi"]
    xi_wall = xi if p["xi_wall"] is None else p["xi_wall"]
    p = dict(p, xi_wall=xi_wall)
    elastic = xi == 1.0 and xi_wall == 1.0
    tc = 0.0 if elastic else p["tc"]
    st = _speed_start(p, p["mass_ratio"], p["fraction_heavy"])
    times = np.linspace(0.0, p["t_end"], p["samples"])
    sp = st.species
    e_species = np.full((times.size, 2), np.nan)
    e_all = np.full(times.size, np.nan)
    kcoll = np.full(times.size, np.nan)
    k = [0]

    def on_sample(t, s, c):
        e = 0.5 * s.mass * (s.vx ** 2 + s.vy ** 2)
        i = k[0]
        e_species[i] = [e[sp == 0].mean(), e[sp == 1].mean()]
        e_all[i] = e.mean()
        kcoll[i] = c["mean_collisions"]
        k[0] += 1

    res = run(st, xi=xi, xi_wall=xi_wall, tc=tc, until_time=p["t_end"], sample_times=times,
              on_sample=on_sample)
    data = {
        "mean_collisions": _var("time", kcoll, "1", "mean pair collisions per disk"),
        "mean_energy": _var(("time", "species"), e_species, U_EN,
                            "mean kinetic energy of the species"),
        "mean_energy_all": _var("time", e_all, U_EN, "mean kinetic energy of all disks"),
        "species_mass": _var("species", [p["mass"], p["mass"] * p["mass_ratio"]], U_MASS,
                             "mass of the species"),
    }
    coords = {"time": ("time", times, {"units": U_TIME, "long_name": "time"}),
              "species": _species_coord()}
    attrs = _provenance("energy_decay", p, [res], elastic,
                        {"tc_used": tc, "samples_recorded": int(k[0])})
    return _dataset(data, coords, attrs)


def _crater(p):
    """Crater of a projectile falling into a bed of disks (seed §3.5, figures 5 and 6).

    Start: the bed of ``n`` = 1000 disks at rest, mass m = 1, radius r = (4πN)^-1/2 (φ = 1/2 in
    the lower half of the unit box), made by random sequential addition with seed
    ``seed_used`` and cached under ``bed_cache`` (engine.configs.crater_bed); the projectile
    (mass M = ``mass_ratio`` × m = 25, radius R = ``radius_ratio`` × r = 5 r) at
    (0.5, 0.75) moving at (0, −v0), v0 = 5 (a negative v0 moves it up).  Run: walls,
    restitution ξ = 0.5 (walls: ``xi_wall``, default ξ), TC model with tc = 1e-6, until
    ``energy_fraction`` = 10 % of the initial kinetic energy is left, with a guard of
    ``max_events`` = 1e8 events.

    Choice of tc, measured (5 beds of 1000 disks, mean ± standard error of the crater size):
    without the TC model every run ends in inelastic collapse (at M/m = 25, R/r = 5:
    crater 0.41 ± 0.05, stopped early); with it, at M/m = 25, R/r = 5, ξ = 0.5, tc = 1e-8,
    1e-7, 1e-6, 1e-5 give 0.582, 0.580, 0.585, 0.589 (± 0.012); at M/m = 100: 0.654,
    0.660, 0.656, 0.673; at R/r = 25: 0.549, 0.547, 0.548, 0.569 (± 0.003).  tc = 1e-6
    (≈ 6e-4 of the time r/v0 the projectile takes to cross a bed radius) is the largest
    value whose result agrees with tc → 0; it cuts the events by half compared with 1e-8
    (~3.5e4 events, 0.05 s at the defaults).

    Records the initial and final positions and the radius of every disk (dimension
    ``particle``, the projectile last and flagged), the crater size (fraction of bed disks
    displaced by more than 0.1 r, seed §3.5) and the stop reason.  With ``snapshots`` = K
    > 0 it also records K frames of positions (dimension ``frame``) for an animation: a
    first run finds the time t1 the energy takes to fall to the threshold, a second run
    samples K evenly spaced times in [0, t1] (sampling moves every disk to the sample time,
    which changes round-off, so the second run is another, equally valid, realisation; its
    final state is what the file records).  Frames the second run did not reach (it may end
    before t1) repeat its final state, and ``frame_time`` says the time shown.

    Leaves out: velocities and energy records (figures 5 and 6 need positions only), frames
    unless asked for.
    """
    from . import configs, run

    xi = p["xi"]
    xi_wall = xi if p["xi_wall"] is None else p["xi_wall"]
    p = dict(p, xi_wall=xi_wall)
    if min(xi, xi_wall) >= 1.0:
        raise InputError("scene crater: the run ends when the energy falls to energy_fraction, "
                         "which needs xi < 1 or xi_wall < 1")
    bed = configs.crater_bed(p["n"], member_seed(p["seed"], p["member"]), root=p["bed_cache"])
    st = configs.add_projectile(bed, mass=p["mass_ratio"] * float(bed.mass[0]), v0=p["v0"],
                                radius_ratio=p["radius_ratio"])
    kw = dict(xi=xi, xi_wall=xi_wall, tc=p["tc"], until_energy_fraction=p["energy_fraction"],
              max_events=p["max_events"])
    res = run(st, **kw)
    runs = [res]
    frames = None
    if p["snapshots"] > 0:
        times = np.linspace(0.0, res.state.time, p["snapshots"])
        fx, fy, ft = [], [], []

        def on_sample(t, s, c):
            fx.append(s.x.copy())
            fy.append(s.y.copy())
            ft.append(t)

        res = run(st, sample_times=times, on_sample=on_sample, **kw)
        runs.append(res)
        while len(ft) < p["snapshots"]:
            fx.append(res.state.x.copy())
            fy.append(res.state.y.copy())
            ft.append(res.state.time)
        frames = (np.array(fx), np.array(fy), np.array(ft))
    f = res.state
    nb = bed.n
    r_bed = float(bed.radius[0])
    size = A.crater_size(st.x[:nb], st.y[:nb], f.x[:nb], f.y[:nb], r_bed)
    proj = np.zeros(st.n, np.int8)
    proj[-1] = 1
    data = {
        "x0": _var("particle", st.x, U_LEN, "initial x"),
        "y0": _var("particle", st.y, U_LEN, "initial y"),
        "x": _var("particle", f.x, U_LEN, "final x"),
        "y": _var("particle", f.y, U_LEN, "final y"),
        "radius": _var("particle", st.radius, U_LEN, "disk radius"),
        "is_projectile": _var("particle", proj, "1", "disk is the projectile",
                              flag_values=np.array([0, 1], np.int8),
                              flag_meanings="bed projectile"),
        "crater_size": _var((), size, "1",
                            "fraction of bed disks displaced by more than 0.1 r"),
    }
    coords = {}
    if frames is not None:
        data["frame_x"] = _var(("frame", "particle"), frames[0], U_LEN, "x in the frame")
        data["frame_y"] = _var(("frame", "particle"), frames[1], U_LEN, "y in the frame")
        coords["frame_time"] = ("frame", frames[2], {"units": U_TIME,
                                                     "long_name": "time of the frame"})
    # the attributes describe the run whose final state is recorded (the second, with frames)
    attrs = _provenance("crater", p, [res], False,
                        {"bed_file": str(configs.crater_bed_path(
                            p["n"], member_seed(p["seed"], p["member"]), p["bed_cache"])),
                         "bed_radius": r_bed, "projectile_mass": float(st.mass[-1]),
                         "projectile_radius": float(st.radius[-1]), "time_final": f.time,
                         "runs": len(runs)})
    return _dataset(data, coords, attrs)


@dataclasses.dataclass(frozen=True)
class Scene:
    name: str
    func: object
    params: tuple
    summary: str

    def param(self, key) -> Param:
        for q in self.params:
            if q.name == key:
                return q
        raise InputError(f"scene {self.name} has no parameter {key!r}; its parameters are "
                         + ", ".join(q.name for q in self.params))


SCENES = {
    "scattering": Scene("scattering", _scattering, tuple([
        _P("b", B_DEFAULT, "floats", "impact parameters (list)", (
            lambda v: all(x >= 0 for x in v), "impact parameters >= 0")),
        _P("r1", 0.1, "float", "radius of the heavy disk", _pos),
        _P("m1", 1e6, "float", "mass of the heavy disk", _pos),
        _P("r2", 0.001, "float", "radius of the light disk", _pos),
        _P("m2", 1.0, "float", "mass of the light disk", _pos),
        _P("v", 1.0, "float", "speed of the light disk (along +x)", _pos),
        _P("gap", 0.1, "float", "initial distance between the disks' surfaces along x", _pos),
    ] + _common()), "seed §3.1, figure 1: scattering angle against impact parameter"),
    "gas": Scene("gas", _gas, tuple(_gas_params(None) + [
        _P("mean_collisions", 50.0, "float", "run until this many collisions per disk", _pos),
    ] + _common()), "seed §3.2, figure 2: speed distribution of a gas"),
    "mixture": Scene("mixture", _mixture, tuple(_gas_params(4.0) + [
        _P("mean_collisions", 50.0, "float", "run until this many collisions per disk", _pos),
    ] + _common()), "seed §3.3, figure 3: speed distributions of a two-mass mixture"),
    "energy_decay": Scene("energy_decay", _energy_decay, tuple(_gas_params(4.0) + [
        _P("xi", 1.0, "float", "restitution of pair collisions", _unit),
        _P("xi_wall", None, "float_or_none", "restitution of the walls (none: same as xi)",
           _unit),
        _P("tc", 1e-8, "float", "TC model contact time where xi < 1", _nonneg),
        _P("t_end", 20.0, "float", "end time", _pos),
        _P("samples", 201, "int", "number of sample times in [0, t_end]",
           (lambda v: v >= 2, "an integer >= 2")),
    ] + _common()), "seed §3.4, figure 4: mean kinetic energies over time"),
    "crater": Scene("crater", _crater, tuple([
        _P("n", 1000, "int", "number of bed disks", (lambda v: v >= 1, "an integer >= 1")),
        _P("mass_ratio", 25.0, "float", "projectile mass M / bed disk mass m", _pos),
        _P("radius_ratio", 5.0, "float", "projectile radius R / bed disk radius r", _pos),
        _P("v0", 5.0, "float", "projectile speed, downward (negative: upward)",
           (lambda v: v != 0, "non-zero")),
        _P("xi", 0.5, "float", "restitution of pair collisions", _unit),
        _P("xi_wall", None, "float_or_none", "restitution of the walls (none: same as xi)",
           _unit),
        _P("tc", 1e-6, "float", "TC model contact time", _nonneg),
        _P("energy_fraction", 0.1, "float", "stop when this fraction of the energy is left",
           _open_unit),
        _P("max_events", 100_000_000, "int", "guard: stop after this many events",
           (lambda v: v >= 1, "an integer >= 1")),
        _P("snapshots", 0, "int", "frames of positions to record (0: none)", _count0),
        _P("bed_cache", "results/packings", "str", "folder of the cached beds"),
    ] + _common()), "seed §3.5, figures 5-6: crater size of a projectile impact"),
}

def resolve(name, overrides=None) -> dict:
    """The full, checked parameter dict of scene ``name``: defaults with ``overrides`` (a dict
    of name → value, values as Python objects or ``--set`` strings) applied."""
    if name not in SCENES:
        raise InputError(f"no scene {name!r}; the scenes are {', '.join(SCENES)}")
    sc = SCENES[name]
    p = {q.name: q.default for q in sc.params}
    for key, value in (overrides or {}).items():
        p[key] = sc.param(key).convert(value, name)
    return p


def parse_sets(name, sets) -> dict:
    """``["key=value", ...]`` (the ``--set`` options) to a checked parameter dict."""
    over = {}
    for item in sets or []:
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or not key:
            raise InputError(f"--set wants key=value, got {item!r}")
        over[key] = value.strip()
    return resolve(name, over)


def run_scene(name, **overrides):
    """Run scene ``name`` with its defaults and ``overrides``; return its Dataset."""
    p = resolve(name, overrides)
    return SCENES[name].func(p)


def write_scene(name, out, **overrides):
    """Run scene ``name`` and write its Dataset to ``out`` atomically; return the Dataset."""
    from .io import to_netcdf
    ds = run_scene(name, **overrides)
    to_netcdf(ds, out)
    return ds


def scattering(**kw):
    return run_scene("scattering", **kw)


def gas(**kw):
    return run_scene("gas", **kw)


def mixture(**kw):
    return run_scene("mixture", **kw)


def energy_decay(**kw):
    return run_scene("energy_decay", **kw)


def crater(**kw):
    return run_scene("crater", **kw)


for _name in SCENES:
    globals()[_name].__doc__ = SCENES[_name].func.__doc__


# ============================================================================= show

def _flat(da):
    return np.asarray(da.values, dtype=np.float64).reshape(-1)


def _stat(values):
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return "nan"
    if v.size == 1:
        return f"{v[0]:.6g}"
    return f"{v.mean():.6g} ± {v.std(ddof=1) / math.sqrt(v.size):.2g} (mean ± s.e. of {v.size})"


def _par(ds, name) -> str:
    """A parameter's value: its attribute, or the range of a merge coordinate."""
    if name in ds.attrs:
        return _fmt(ds.attrs[name])
    if name in ds.coords:
        v = ds[name].values
        return f"{_fmt(float(v.min()))}..{_fmt(float(v.max()))}" if v.size > 1 else _fmt(v[0])
    return "?"


def _results(ds) -> list[str]:
    scene = ds.attrs.get("scene", "")
    out = []
    if scene == "scattering":
        th, tb, te = _flat(ds.theta), _flat(ds.theta_two_body), _flat(ds.theta_exact)
        out.append(f"{th.size} impact parameters, b in [{float(ds.b.min()):g}, "
                   f"{float(ds.b.max()):g}], R12 = {ds.attrs.get('R12', float('nan')):g}")
        out.append(f"max |theta - theta_two_body| = {np.nanmax(np.abs(th - tb)):.3g} rad")
        out.append(f"max |theta - theta_exact|    = {np.nanmax(np.abs(th - te)):.3g} rad "
                   "(finite mass ratio: ~ m2/m1)")
    elif scene in ("gas", "mixture"):
        kT = _flat(ds.kT)
        out.append(f"kT = {_stat(kT)}")
        if scene == "gas":
            m = float(ds.attrs.get("mass", 1.0))
            v = ds.speed.values.reshape(-1, ds.sizes["particle"])
            ks = [A.ks_distance(row[np.isfinite(row)], m, t) for row, t in zip(v, kT)]
            out.append(f"<v> = {_stat(v.mean(axis=-1))}, theory sqrt(pi kT/2m) = "
                       f"{float(np.mean(A.mb_mean_speed(m, kT))):.6g}")
            out.append(f"KS distance to 2D Maxwell-Boltzmann = {_stat(ks)} (noise floor "
                       f"~{0.87 / math.sqrt(ds.sizes['particle']):.3g})")
        else:
            masses = _flat(ds.species_mass)[:2]
            for s, label in enumerate(("light", "heavy")):
                mv = ds.mean_speed.isel(species=s).values
                me = ds.mean_energy.isel(species=s).values
                theory = float(np.mean(A.mb_mean_speed(masses[s], kT)))
                out.append(f"{label} (m = {masses[s]:g}): <v> = {_stat(mv)} (theory "
                           f"{theory:.4f}), <E> = {_stat(me)} (theory {float(np.mean(kT)):.4f})")
    elif scene == "energy_decay":
        e = ds.mean_energy
        ea = ds.mean_energy_all
        t = ds.time.values
        # a run that stopped early (collapse) leaves its later samples NaN
        finite = np.isfinite(ea.transpose("time", ...).values.reshape(t.size, -1)).any(axis=1)
        last = int(np.flatnonzero(finite).max()) if finite.any() else 0
        out.append(f"xi = {_par(ds, 'xi')}, xi_wall = {_par(ds, 'xi_wall')}, "
                   f"tc used = {_par(ds, 'tc_used')}, {t.size} samples in "
                   f"[{t[0]:g}, {t[-1]:g}]")
        for i, what in ((0, "start"), (last, "end")):
            el = e.isel(time=i, species=0).values
            eh = e.isel(time=i, species=1).values
            out.append(f"t = {t[i]:g} ({what}): <E>_light = {_stat(el)}, <E>_heavy = "
                       f"{_stat(eh)}, <E> = {_stat(ea.isel(time=i).values)}, collisions/disk = "
                       f"{_stat(ds.mean_collisions.isel(time=i).values)}")
    elif scene == "crater":
        out.append(f"M/m = {_par(ds, 'mass_ratio')}, R/r = {_par(ds, 'radius_ratio')}, "
                   f"xi = {_par(ds, 'xi')}, tc = {_par(ds, 'tc')}")
        out.append(f"crater size = {_stat(ds.crater_size.values)}")
        if "frame" in ds.dims:
            out.append(f"{ds.sizes['frame']} frames up to t = "
                       f"{float(np.nanmax(ds.frame_time.values)):.4g}")
    return out


def show(path) -> str:
    """A short human-readable summary of a scene file (or of a merged file)."""
    import xarray as xr

    path = Path(path)
    if not path.exists():
        raise InputError(f"no such file: {path}")
    try:
        ds = xr.load_dataset(path)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read {path} as netCDF: {exc}") from None
    a = ds.attrs
    scene = a.get("scene")
    if scene not in SCENES:
        raise InputError(f"{path} is not a scene file (no known 'scene' attribute)")
    lines = [f"{path}: scene {scene} ({SCENES[scene].summary})"]
    merged = [d for d in ds.dims if d in ("member",) or d in a.get("merge_dims", "").split(",")]
    if merged:
        lines.append("merged over " + ", ".join(f"{d} ({ds.sizes[d]})" for d in merged
                                                  if d in ds.sizes))
    lines.append(f"made by engine {a.get('engine_version', '?')} (source "
                 f"{a.get('engine_source_hash', '?')}, git {a.get('git_commit', '?')}), "
                 f"created {a.get('created', _summ(ds, 'created'))}")
    pars = []
    for q in SCENES[scene].params:
        if q.name in a:
            v = a[q.name]
            pars.append(f"{q.name}={_fmt(tuple(np.atleast_1d(v))) if np.ndim(v) else _fmt(v)}")
        elif q.name in ds.coords or q.name in ds.data_vars:
            pars.append(f"{q.name}=<{ds[q.name].size} values>")
    lines.append("parameters: " + " ".join(pars))
    if "seed_used" in a:
        lines.append(f"seed {a.get('seed')}, member {a.get('member')} -> seed_used "
                     f"{a['seed_used']}")
    run = []
    for k in ("events", "pp_collisions", "wall_collisions", "wall_seconds", "stop_reason",
              "energy_error", "energy_fraction_final"):
        if k in a:
            v = a[k]
            run.append(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}")
        elif k in ds.data_vars:
            run.append(f"{k} = {_summ(ds, k)}")
    lines.append("run: " + ", ".join(run))
    lines += ["  " + s for s in _results(ds)]
    return "\n".join(lines)


def _summ(ds, k) -> str:
    if k not in ds.data_vars:
        return "?"
    v = ds[k].values.reshape(-1)
    if v.dtype.kind in "OUS":
        u = sorted({str(x) for x in v})
        return ",".join(u) if len(u) <= 3 else f"{len(u)} values"
    v = v.astype(np.float64)
    return f"{np.nanmin(v):.3g}..{np.nanmax(v):.3g}" if v.size > 1 else f"{v[0]:.3g}"


# ============================================================================= command line

def _params_table(name) -> str:
    sc = SCENES[name]
    rows = [f"scene {name}: {sc.summary}"]
    for q in sc.params:
        d = "same as xi" if q.default is None else _fmt(q.default)
        rows.append(f"  {q.name:16s} {d:24s} {q.help}")
    return "\n".join(rows)


def _cmd_scene(args) -> int:
    if args.params:
        print(_params_table(args.name))
        return 0
    if not args.out:
        raise InputError("scene: give --out FILE.nc")
    p = parse_sets(args.name, args.set)
    from .io import to_netcdf
    ds = SCENES[args.name].func(p)
    to_netcdf(ds, args.out)
    print(f"wrote {args.out}: scene {args.name}, {ds.attrs['events']} events, "
          f"{ds.attrs['wall_seconds']:.2f} s, stop {ds.attrs['stop_reason']}")
    return 0


def _cmd_show(args) -> int:
    print(show(args.file))
    return 0


def _cmd_merge(args) -> int:
    from .merge import write_merged
    dims = None if args.dims is None else [d for d in args.dims.split(",") if d]
    ds = write_merged(args.inputs, args.out, dims=dims)
    print(f"wrote {args.out}: {len(args.inputs)} files, dims "
          + ", ".join(f"{d}={n}" for d, n in ds.sizes.items()))
    return 0


def register(subparsers) -> None:
    """Add the ``scene``, ``show`` and ``merge`` subcommands to the engine's command line."""
    epilog = "scenes and their parameters (--set key=value):\n\n" + "\n\n".join(
        _params_table(n) for n in SCENES)
    p = subparsers.add_parser(
        "scene", help="run one point of one of the seed's five experiments",
        description="Run a scene (one ensemble member or sweep point) and write its netCDF "
        "file.", epilog=epilog, formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("name", choices=list(SCENES), help="scene")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a parameter (repeatable)")
    p.add_argument("--out", default=None, metavar="FILE.nc", help="output file")
    p.add_argument("--params", action="store_true", help="list the scene's parameters, exit")
    p.set_defaults(func=_cmd_scene)

    s = subparsers.add_parser("show", help="summarise a scene file",
                              description="Print what made a scene file and its key results.")
    s.add_argument("file", metavar="FILE.nc")
    s.set_defaults(func=_cmd_show)

    m = subparsers.add_parser("merge", help="merge scene files (members or sweep points)",
                              description="Merge scene files into one: along member (default) "
                              "or along the parameters named by --dims (see engine/merge.py).")
    m.add_argument("inputs", nargs="+", metavar="IN.nc")
    m.add_argument("--out", required=True, metavar="OUT.nc")
    m.add_argument("--dims", default=None, metavar="P1,P2,...",
                   help="parameters to merge along (default: member; empty: along the "
                   "coordinates the files already have)")
    m.set_defaults(func=_cmd_merge)


__all__ = ["SCENES", "Param", "Scene", "resolve", "parse_sets", "run_scene", "write_scene",
           "member_seed", "crater_bed_file", "git_commit", "show", "register", "scattering",
           "gas", "mixture", "energy_decay", "crater"]

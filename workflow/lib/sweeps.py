"""The sweep tables of the pipeline: the crater sweeps and their point folders, the crater
beds they read, the scattering's impact parameters and the gravity energy sweep."""

from __future__ import annotations

import posixpath

from engine import scenes
from engine.errors import InputError
from engine.filenames import num_text as num
from engine.scenes import gravity_crater

#: the paper's three scans, config ``crater.sweeps.<param>: [values]`` around crater.point
CRATER_PARAMS = ("mass_ratio", "radius_ratio", "xi")
#: merged file of each of them: OUT/crater/{mass,radius,xi}_sweep.nc; a named sweep's is
#: OUT/crater/{name}_sweep.nc
SWEEP_FILES = {"mass_ratio": "mass", "radius_ratio": "radius", "xi": "xi"}


def crater_sweep_table(c) -> dict:
    """Every crater sweep of config section ``c`` (crater): {name: {"vary", "members",
    "file", "points"}}, each point a dict of every crater parameter the config sets (the
    crater params, the sweep's params, the point, the value), sorted by the varied value.

    Two forms (config/README.md): ``PARAM: [values]`` (one of CRATER_PARAMS, varied around
    crater.point, which joins the sweep), or ``NAME: {vary, values, point, params, members}``
    (its values only; a value may be a mapping that sets several parameters at once, one of
    them ``vary``).  Raises InputError((text, config key)) on a sweep that makes no sense.
    """
    table = {}
    for name, s in c["sweeps"].items():
        key = f"crater.sweeps.{name}"
        if isinstance(s, list):
            if name not in CRATER_PARAMS:
                raise InputError(
                    f"a list sweeps one of {', '.join(CRATER_PARAMS)} around crater.point; "
                    f"give {name} as {{vary: PARAM, values: [...]}}",
                    key,
                )
            s = {"vary": name, "values": list(s) + [c["point"][name]]}
        vary = s["vary"]
        base = dict(c["params"], **c["point"], **s.get("params", {}), **s.get("point", {}))
        points = {}
        for v in s["values"]:
            v = dict(v) if isinstance(v, dict) else {vary: v}
            if vary not in v:
                raise InputError(f"the value {v} does not set {vary}, the varied parameter", key)
            point = dict(base, **{k: float(x) for k, x in v.items()})
            ident = tuple(sorted((k, num(x)) for k, x in point.items()))
            points.setdefault(ident, point)
        table[name] = {
            "vary": vary,
            "members": int(s.get("members", c["members"])),
            "file": SWEEP_FILES.get(name, name),
            "points": sorted(points.values(), key=lambda p: float(p[vary])),
        }
    return table


def crater_point_dir(c, point, members) -> str:
    """OUT-relative folder of one crater point of config section ``c``: mass_ratio~/
    radius_ratio~/xi~ (always), then key~value for every parameter that differs from
    crater.params (and members~K when the point's member count is not crater.members), keys
    sorted."""
    base = dict(c["params"], members=c["members"])
    parts = [f"{k}~{num(point[k])}" for k in CRATER_PARAMS]
    extra = dict(point, members=members)
    for k in sorted(extra):
        if k not in CRATER_PARAMS and (k not in base or num(base[k]) != num(extra[k])):
            parts.append(f"{k}~{num(extra[k])}")
    return posixpath.join("crater", *parts)


def crater_point_of(c, wildcards) -> tuple[dict, int]:
    """(point params, members) of the point whose folder the wildcards name (the inverse of
    :func:`crater_point_dir`)."""
    point = dict(c["params"], **{k: float(wildcards[k]) for k in CRATER_PARAMS})
    members = int(c["members"])
    for part in wildcards["extra"].split(posixpath.sep)[1:]:
        k, _, v = part.partition("~")
        if k == "members":
            members = int(v)
        else:
            point[k] = float(v)
    return point, members


def crater_bed_of(c, member, n=None) -> str:
    """Cached bed of crater member ``member`` (at n bed disks, default crater.params.n).
    Member k of every sweep point at that n falls into the same bed."""
    n = scenes.resolve("crater", c["params"])["n"] if n is None else int(n)
    return str(scenes.crater_bed_file(n, c["seed"], int(member)))


def crater_beds_all(c, table) -> list[str]:
    """Every bed any crater job of config section ``c`` and sweep table ``table`` reads."""
    beds = {crater_bed_of(c, c["animation"]["member"])}
    for sw in table.values():
        for n in {scenes.resolve("crater", p)["n"] for p in sw["points"]}:
            beds |= {crater_bed_of(c, m, n) for m in range(sw["members"])}
    return sorted(beds)


def impact_parameters(c) -> list[float]:
    """b of config section ``c`` (scattering): ``b_inside`` values evenly over [0, R12]
    (ends included), then ``b_beyond`` x R12."""
    p = scenes.resolve("scattering", c["params"])  # the scene's defaults where unset
    R12 = p["r1"] + p["r2"]
    k = c["b_inside"]
    b = [R12 * i / (k - 1) for i in range(k)] + [R12 * q for q in c["b_beyond"]]
    return [float(f"{x:.12g}") for x in b]  # 0.002525, not 0.0025250000000000003


def gravity_plan(cfg, bed_root="results/packings") -> dict:
    """What a gravity config section (``gravity_crater``, ``gravity_study``: members, seed,
    energies, params, optional radius_ratios, independent_beds and leave_out) asks for, every
    point checked by the scene's own rules (engine.scenes.resolve) and its beds by
    engine.packing.settle.settle_spec; the points of ``leave_out`` are not in the plan.

    Point (E_j, R) has the scene seed ``seed + j`` when ``independent_beds`` (member k at
    energy j falls into its own bed, member_seed(seed + j, k); the projectile sizes at one
    energy share those beds), else ``seed`` (member k of every point on bed k).  Returns
    {"energies": sorted E, "radius_ratios": sorted R, "members": K, "points": {(E, R):
    {"seed", "beds"}}, "beds": every bed file}.  Raises InputError on a value a job would
    refuse."""
    energies = sorted(float(e) for e in cfg["energies"])
    default_R = scenes.resolve("gravity_crater", dict(cfg["params"]))["radius_ratio"]
    radii = sorted(float(x) for x in cfg.get("radius_ratios", [default_R]))
    members = int(cfg["members"])
    left_out = {(float(p["energy"]), float(p["radius_ratio"])) for p in cfg.get("leave_out", [])}
    stray = sorted(left_out - {(e, R) for e in energies for R in radii})
    if stray:
        raise InputError(
            f"leave_out: ({stray[0][0]:g}, {stray[0][1]:g}) is not a point (energy, "
            "radius_ratio) of the grid energies x radius_ratios"
        )
    points = {}
    for j, e in enumerate(energies):
        seed = int(cfg["seed"]) + (j if cfg.get("independent_beds", False) else 0)
        for R in (R for R in radii if (e, R) not in left_out):
            base = dict(cfg["params"], seed=seed, energy=e, radius_ratio=R, bed_cache=bed_root)
            beds = [
                str(gravity_crater.bed_file(scenes.resolve("gravity_crater", dict(base, member=m))))
                for m in range(members)
            ]
            points[(e, R)] = {"seed": seed, "beds": beds}
    beds = sorted({b for p in points.values() for b in p["beds"]})
    return {
        "energies": energies,
        "radius_ratios": radii,
        "members": members,
        "points": points,
        "beds": beds,
    }

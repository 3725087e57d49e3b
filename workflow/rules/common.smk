"""Helpers shared by the rule files (the output tree, file lists built from the config, and
the engine's sources, declared as inputs so that an edit to the engine reruns what used it).

Output tree (OUT = config["outdir"], default results)::

    OUT/numba.flag                                            numba compiled once (warm_numba)
    OUT/scattering/scattering.nc                              figure 1 (one job, every b)
    OUT/gas/member_{member}.nc          -> OUT/gas/gas.nc     figure 2
    OUT/mixture/member_{member}.nc      -> OUT/mixture/mixture.nc               figure 3
    OUT/energy_decay/xi~{xi}/member_{member}.nc -> OUT/energy_decay/energy_decay.nc  figure 4
    OUT/crater/mass_ratio~{M}/radius_ratio~{R}/xi~{xi}/member_{member}.nc
                                        -> OUT/crater/{mass,radius,xi}_sweep.nc  figures 5, 6
    OUT/crater/animation.nc             -> OUT/figures/crater_impact.gif
    OUT/figures/fig{1..6}_*.{png,pdf}
    OUT/logs/...                                              one log per job
"""

import ast
import math
import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

import engine
from engine import packing as _packing
from engine import make_state as _make_state
from engine import scenes as _scenes
from engine.errors import InputError

SCHEMA = "workflow/schemas/config.schema.yaml"


# ------------------------------------------------------------------------- the config's checks


def refuse(key, text):
    """Stop before any job: one line on stderr naming the config key, exit status 2."""
    print(f"config error: {key}: {text}", file=sys.stderr)
    sys.exit(2)


def value_checks(config):
    """(config key, check) pairs: each check calls the engine's own code on what a job would
    ask of it, so a value the job would refuse is refused now, by the same rule.

    The scenes' parameter checks (engine.scenes.resolve); the start of gas, mixture and
    energy_decay (n disks of the given radius in the unit box, an area fraction n π r² that
    random sequential addition reaches: engine.packing.packing_spec, up to RSA_PHI_MAX); the
    crater bed (engine.packing.packing_spec of crater_bed) and its projectile at every radius
    ratio (engine.packing.add_projectile).  No bed disk lies above the bed region, so the
    projectile is checked against the nearest bed any packing can make: one disk touching the
    region's top right below the projectile.
    """
    for exp in ("gas", "mixture", "energy_decay"):
        c = config[exp]
        over = dict(c["params"], seed=c["seed"])
        yield f"{exp}.params", lambda over=over, exp=exp: _fits_box(_scenes.resolve(exp, over))
    for xi in config["energy_decay"]["xi"]:
        over = dict(config["energy_decay"]["params"], xi=xi)
        yield "energy_decay.xi", lambda over=over: _scenes.resolve("energy_decay", over)
    over = config["scattering"]["params"]
    yield "scattering.params", lambda: _scenes.resolve("scattering", over)

    c = config["crater"]
    params = dict(c["params"], seed=c["seed"])
    points = [("crater.point", dict(c["point"]))] + [
        (f"crater.sweeps.{k}", {k: v}) for k, values in c["sweeps"].items() for v in values
    ]
    for key, point in points:
        yield key, lambda point=point: _scenes.resolve("crater", dict(params, **point))
    yield "crater.params.n", lambda: _packing.packing_spec(
        _scenes.resolve("crater", params)["n"], _packing.CRATER_PHI, _packing.CRATER_REGION,
        "rsa"
    )
    for key, point in points:
        if "radius_ratio" in point:
            yield f"{key}.radius_ratio" if key == "crater.point" else key, (
                lambda point=point: _fits_bed(_scenes.resolve("crater", dict(params, **point)))
            )


def _fits_box(p):
    """The packing check of the scenes' start (engine.scenes._speed_start): n disks of radius
    r by random sequential addition in the unit box."""
    phi = p["n"] * math.pi * p["radius"] ** 2
    try:
        _packing.packing_spec(p["n"], phi, None, "rsa")
    except InputError as e:
        what = f"n = {p['n']} disks of radius {p['radius']:g}"
        if phi > _packing.RSA_PHI_MAX:  # the engine's advice (another method) is not the scenes'
            raise InputError(f"{what} cover phi = n π r² = {phi:.4g} of the box, more than the "
                             f"{_packing.RSA_PHI_MAX:g} that the start's random sequential "
                             "addition reaches: lower n or radius") from None
        raise InputError(f"{what}: {e}") from None


def _fits_bed(p):
    """The projectile check of scene crater on the nearest bed a packing can make."""
    y1 = _packing.CRATER_REGION[3]
    r = _packing.bidisperse_radii(p["n"], _packing.CRATER_PHI, _packing.CRATER_REGION)[0]
    px = _packing.CRATER_POSITION[0]
    bed = _make_state([px], [y1 - r], [0.0], [0.0], [r], [1.0], boundary="walls")
    try:
        _packing.add_projectile(bed, mass=p["mass_ratio"], v0=p["v0"],
                                radius_ratio=p["radius_ratio"])
    except InputError as e:
        raise InputError(f"{p['radius_ratio']:g} with a bed of n = {p['n']} (its disks, of "
                         f"radius {r:.4g}, reach up to y = {y1:g}): {e}") from None


def check_config(config):
    """The config against SCHEMA (its defaults filled in), then value_checks: the first
    problem stops the workflow before any job, with one line and exit status 2."""
    try:
        validate(config, str(Path(workflow.basedir, SCHEMA)))
    except WorkflowError as e:
        err = e.__context__  # jsonschema's ValidationError, which validate() wraps
        if not hasattr(err, "absolute_path"):
            raise
        key = "".join(f"[{k}]" if isinstance(k, int) else f".{k}" for k in err.absolute_path)
        key = key.lstrip(".") or "(top level)"
        refuse(key, f"{err.message} (validation against {SCHEMA})")
    for key, check in value_checks(config):
        try:
            check()
        except InputError as e:
            refuse(key, str(e))


check_config(config)

OUT = config["outdir"].rstrip("/")
FIGURES = f"{OUT}/figures"
LOGS = f"{OUT}/logs"
SCRIPTS = Path(workflow.basedir, "workflow", "scripts")
#: the figure scripts' shared module: an input of every figure rule, so an edit redraws them
PLOTTING = str(SCRIPTS / "plotting.py")



def engine_sources(
    roots=("engine.__main__", "engine.cli", "engine.scenes", "engine.packing"),
    exclude=("engine.reports", "engine.cli.worktime", "engine.cli.stability"),
):
    """The engine modules a job of this pipeline can run: the package's __init__, the
    ``roots`` (the command line, the scenes and their merges, the packings) and every engine
    module they import, anywhere in their code (imports inside functions too), transitively,
    through the subpackages, leaving out ``exclude`` (the report subcommands, which the
    command line registers but only the report jobs run).

    Files of the installed package, wherever it lives.  Modules that no job imports are left
    out, so editing them reruns nothing here.
    """
    pkg = Path(engine.__file__).parent

    def file_of(mod):
        """engine.a.b -> engine/a/b.py or engine/a/b/__init__.py, None if neither exists."""
        base = pkg.joinpath(*mod.split(".")[1:])
        for p in (base.with_suffix(".py"), base / "__init__.py"):
            if p.exists():
                return p
        return None

    def excluded(mod):
        return any(mod == e or mod.startswith(f"{e}.") for e in exclude)

    todo, seen = ["engine", *roots], {}
    while todo:
        mod = todo.pop()
        p = file_of(mod) if mod != "engine" else pkg / "__init__.py"
        if mod in seen or p is None or excluded(mod):
            continue  # already seen, a name imported from a module rather than a module
        seen[mod] = p
        parts = mod.split(".")
        todo += [".".join(parts[:k]) for k in range(1, len(parts))]  # its parent packages
        here = parts if p.name == "__init__.py" else parts[:-1]  # where "from ." starts
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.ImportFrom):
                base = node.module.split(".") if node.level == 0 and node.module else []
                if node.level:
                    base = here[: len(here) - node.level + 1] + (
                        node.module.split(".") if node.module else [])
                if base[:1] == ["engine"]:
                    target = ".".join(base)
                    todo += [target] + [f"{target}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                todo += [a.name for a in node.names if a.name.split(".")[0] == "engine"]
    return sorted(str(p) for p in seen.values())


#: Every job that runs the engine takes its modules as inputs, so an edit to the engine reruns
#: those jobs and what depends on them (rerun trigger "mtime").  SIMULATION_SOURCES, the
#: modules the scenes and the merges can reach, for the simulation jobs; ENGINE_SOURCES, every
#: module of the package, for jobs that run other parts of it (reports).
SIMULATION_SOURCES = engine_sources()
ENGINE_SOURCES = sorted(str(p) for p in Path(engine.__file__).parent.rglob("*.py"))
NUMBA_FLAG = f"{OUT}/numba.flag"

# A number in a file name: digits, a point, an exponent (as num() writes it).
NUMBER = r"[0-9]+(\.[0-9]+)?(e-?[0-9]+)?"

CRATER_PARAMS = ("mass_ratio", "radius_ratio", "xi")
#: merged file of each crater sweep: OUT/crater/{name}_sweep.nc
SWEEP_FILES = {"mass_ratio": "mass", "radius_ratio": "radius", "xi": "xi"}
SWEEP_PARAM = {v: k for k, v in SWEEP_FILES.items()}
CRATER_POINT = "crater/mass_ratio~{mass_ratio}/radius_ratio~{radius_ratio}/xi~{xi}"


wildcard_constraints:
    member=r"[0-9]+",
    mass_ratio=NUMBER,
    radius_ratio=NUMBER,
    xi=NUMBER,


def out(path):
    """A path below the output folder (config outdir)."""
    return f"{OUT}/{path}"


def logfile(path):
    """A log file below OUT/logs."""
    return f"{LOGS}/{path}"


def figure(name):
    """The files of one figure, one per config format."""
    return [f"{FIGURES}/{name}.{ext}" for ext in config["formats"]]


def num(v):
    """A number as it appears in file names and on the scenes' command line: the shortest
    decimal that reads back as the same float, without a trailing ".0" (25, 0.5, 1e-05)."""
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"not a finite number: {v}")
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def scene_sets(**values):
    """``--set key=value`` arguments of ``python -m engine scene``: lists comma-separated,
    numbers through num()."""
    parts = []
    for k, v in values.items():
        if isinstance(v, (list, tuple)):
            v = ",".join(num(x) for x in v)
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            v = num(v)
        parts.append(f"--set {k}={v}")
    return " ".join(parts)


def members(experiment):
    return range(config[experiment]["members"])


def experiment_sets(experiment, member, **values):
    """The ``--set`` arguments of one member of an experiment: its config params, the
    experiment's seed, the member index and ``values`` (sweep parameters)."""
    c = config[experiment]
    return scene_sets(**c["params"], **values, seed=c["seed"], member=int(member))


# ------------------------------------------------------------------------- scattering


def impact_parameters():
    """b: ``b_inside`` values evenly over [0, R12] (ends included), then ``b_beyond`` x R12."""
    c = config["scattering"]
    p = _scenes.resolve("scattering", c["params"])  # the scene's defaults where unset
    R12 = p["r1"] + p["r2"]
    k = c["b_inside"]
    b = [R12 * i / (k - 1) for i in range(k)] + [R12 * q for q in c["b_beyond"]]
    return [float(f"{x:.12g}") for x in b]  # 0.002525, not 0.0025250000000000003


# ------------------------------------------------------------------------- the crater sweeps


def crater_sweep_values(sweep):
    """The values of one crater sweep: the config's list and the paper's point, sorted."""
    c = config["crater"]
    return sorted({float(v) for v in c["sweeps"][sweep]} | {float(c["point"][sweep])})


def crater_sweep_points(sweep):
    """The sweep points of one crater sweep: the paper's point with one parameter varied, as
    dicts {mass_ratio, radius_ratio, xi} of file-name strings."""
    point = {k: num(v) for k, v in config["crater"]["point"].items()}
    return [dict(point, **{sweep: num(v)}) for v in crater_sweep_values(sweep)]


def crater_member_files(sweep):
    return [
        out(f"{CRATER_POINT}/member_{{member}}.nc").format(member=m, **p)
        for p in crater_sweep_points(sweep)
        for m in members("crater")
    ]


def crater_bed_of(member):
    """Cached bed of crater member ``member``, made by packings.smk.  Every sweep point of a
    member falls into the same bed."""
    c = config["crater"]
    n = _scenes.resolve("crater", c["params"])["n"]
    return str(_scenes.crater_bed_file(n, c["seed"], int(member)))


def crater_bed(wildcards):
    return crater_bed_of(wildcards.member)


# ------------------------------------------------------------------------- targets


def crater_sweeps():
    return [s for s in CRATER_PARAMS if s in config["crater"]["sweeps"]]


def merged_datasets():
    return [
        f"{OUT}/scattering/scattering.nc",
        f"{OUT}/gas/gas.nc",
        f"{OUT}/mixture/mixture.nc",
        f"{OUT}/energy_decay/energy_decay.nc",
    ] + [f"{OUT}/crater/{SWEEP_FILES[s]}_sweep.nc" for s in crater_sweeps()]


FIGURE_NAMES = [
    "fig1_scattering",
    "fig2_gas_speeds",
    "fig3_mixture_speeds",
    "fig4_energy_decay",
    "fig5_crater_bed",
    "fig6_crater_size",
]


def figure_files():
    return [f for name in FIGURE_NAMES for f in figure(name)] + [f"{FIGURES}/crater_impact.gif"]


def reports_enabled():
    """config ``reports``: true/false, or a mapping of the reports' own settings (with an
    optional ``enabled``, default true)."""
    rep = config.get("reports", True)
    return rep.get("enabled", True) if isinstance(rep, dict) else bool(rep)


def report_targets():
    """What rule ``reports`` asks for, if the config enables the reports."""
    return list(rules.reports.input) if reports_enabled() else []


def all_targets():
    return merged_datasets() + figure_files() + report_targets()

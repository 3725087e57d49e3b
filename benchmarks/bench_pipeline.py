"""Where the pipeline's time goes: a config run from an empty results/ in a temporary copy.

    python benchmarks/bench_pipeline.py                          # config/config.yaml, 3 runs
    python benchmarks/bench_pipeline.py --config config/quick.yaml --runs 3
    python benchmarks/bench_pipeline.py --cold                   # an empty numba cache too

Each run copies the pipeline's files (Snakefile, workflow/, config/, profiles/) into a new
temporary folder and runs ``snakemake --cores N --config benchmarks=true`` there (with
``--configfile CONFIG`` unless CONFIG is the default), so every job writes a Snakemake
benchmark file (its seconds).  The engine is the installed one (this tree with
``pip install -e .``) or, with ``--engine DIR``, the package in DIR (a fixed snapshot, say
``git archive HEAD engine | tar -x -C DIR``, while others edit the tree); with ``--cold`` its
numba cache is an empty folder (NUMBA_CACHE_DIR),
else the user's warm cache.

Printed: for each run the wall time, the jobs and the load average before and after; then,
for the median run (by wall time), a table per rule family (crater, gas and mixture, energy
decay, reports, figures, other): jobs, job seconds (the sum of its jobs' benchmark seconds),
event-loop seconds (summed from the outputs: the ``wall_seconds`` of every member in the point
files, of the animation and the scattering file; the reports' ``*wall_seconds`` variables) and
the overhead factor = job seconds / event-loop seconds; and for the whole run the overhead
factor = cores × wall time / event-loop seconds.  On a loaded machine the figures are wall
times under that load (the load average is printed with them).
"""

from __future__ import annotations

import argparse
import csv
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
COPY = ("Snakefile", "workflow", "config", "profiles")

#: rule -> family (rules not named here are "other")
FAMILIES = {
    "crater": (
        "crater_beds",
        "crater_point",
        "crater_member",
        "merge_crater_sweep",
        "crater_animation",
        "packing",
    ),
    "gas and mixture": ("ensemble",),
    "energy decay": ("energy_decay_point", "merge_energy_decay"),
    "reports": ("report_error_vs_runtime", "report_stability"),
    "figures": ("crater_gif",),  # and every rule named fig*
}
ORDER = ["crater", "gas and mixture", "energy decay", "reports", "figures", "other"]


def family_of(rule: str) -> str:
    for fam, rules in FAMILIES.items():
        if rule in rules or (fam == "figures" and rule.startswith("fig")):
            return fam
    return "other"


def loop_seconds(out: Path) -> dict:
    """Event-loop seconds per family, summed from the output files."""
    import numpy as np
    import xarray as xr

    def total(path, names=None):
        with xr.open_dataset(path) as ds:
            s = 0.0
            for v in ds.data_vars if names is None else names:
                if v.endswith("wall_seconds") or (names is None and "wall_seconds" in v):
                    s += float(np.nansum(ds[v].values))
            if "wall_seconds" in ds.attrs:
                s += float(ds.attrs["wall_seconds"])
            return s

    fam = dict.fromkeys(ORDER, 0.0)
    for p in out.glob("crater/**/members.nc"):
        fam["crater"] += total(p, ["wall_seconds"])
    if (out / "crater/animation.nc").exists():
        fam["crater"] += total(out / "crater/animation.nc", [])
    for name in ("gas", "mixture"):
        if (out / name / f"{name}.nc").exists():
            fam["gas and mixture"] += total(out / name / f"{name}.nc", ["wall_seconds"])
    for p in out.glob("energy_decay/xi~*/members.nc"):
        fam["energy decay"] += total(p, ["wall_seconds"])
    for p in (out / "reports/stability.nc", out / "reports/error_vs_runtime.nc"):
        if p.exists():
            fam["reports"] += total(p)
    if (out / "scattering/scattering.nc").exists():
        fam["other"] += total(out / "scattering/scattering.nc", [])
    return fam


def job_seconds(out: Path) -> dict:
    """{family: (jobs, seconds)} from the benchmark files under OUT/logs/benchmarks."""
    fam = {f: [0, 0.0] for f in ORDER}
    for tsv in (out / "logs" / "benchmarks").rglob("*.tsv"):
        rule = tsv.relative_to(out / "logs" / "benchmarks").parts[0]
        rule = rule.removesuffix(".tsv")
        with tsv.open() as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        f = family_of(rule)
        fam[f][0] += 1
        fam[f][1] += float(rows[-1]["s"])
    return fam


def one_run(config: Path, cores: int, cold: bool, keep: Path | None, engine=None) -> dict:
    d = Path(tempfile.mkdtemp(prefix="bench_pipeline_"))
    skip = shutil.ignore_patterns("__pycache__")
    for src in (ROOT / name for name in COPY if (ROOT / name).exists()):
        shutil.copytree(src, d / src.name, ignore=skip) if src.is_dir() else shutil.copy2(src, d)
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env.pop("SNAKEMAKE_PROFILE", None)
    if cold:
        env["NUMBA_CACHE_DIR"] = str(d / "numba_cache")
    if engine is not None:  # this engine instead of the installed one (a fixed snapshot)
        env["PYTHONPATH"] = str(engine.resolve()) + os.pathsep + env.get("PYTHONPATH", "")
    cmd = [sys.executable, "-m", "snakemake", "--cores", str(cores), "--config", "benchmarks=True"]
    rel = config.resolve().relative_to(ROOT) if config.resolve().is_relative_to(ROOT) else config
    if str(rel) != "config/config.yaml":
        cmd += ["--configfile", str(rel)]
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    load1 = os.getloadavg()
    if p.returncode != 0:
        raise SystemExit(f"snakemake failed in {d}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    if str(rel) != "config/config.yaml":
        cfg.update(yaml.safe_load((d / rel).read_text()))
    out = d / cfg["outdir"]
    res = {
        "wall": wall,
        "load": (load0, load1),
        "jobs": job_seconds(out),
        "loop": loop_seconds(out),
        "dir": d,
    }
    res["n_jobs"] = sum(n for n, _ in res["jobs"].values())
    if keep:
        shutil.copytree(out, keep / f"run_{int(t0)}", dirs_exist_ok=True)
    shutil.rmtree(d, ignore_errors=True)
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=Path("config/config.yaml"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--cold", action="store_true", help="an empty numba cache in every run")
    ap.add_argument("--keep", type=Path, default=None, help="copy each run's results here")
    ap.add_argument(
        "--engine",
        type=Path,
        default=None,
        help="folder holding the engine package to run (e.g. `git archive HEAD engine` "
        "unpacked), put first on PYTHONPATH; default: the installed engine",
    )
    a = ap.parse_args(argv)
    print(
        f"config {a.config}, --cores {a.cores}, numba cache {'cold' if a.cold else 'warm'}, "
        f"{a.runs} runs; {os.cpu_count()} CPUs"
    )
    runs = []
    for k in range(a.runs):
        r = one_run(a.config, a.cores, a.cold, a.keep, a.engine)
        runs.append(r)
        print(
            f"run {k + 1}: {r['wall']:.1f} s, {r['n_jobs']} jobs, load average "
            f"{r['load'][0][0]:.2f} before, {r['load'][1][0]:.2f} after",
            flush=True,
        )
    walls = [r["wall"] for r in runs]
    med = sorted(runs, key=lambda r: r["wall"])[len(runs) // 2]
    loop_total = sum(med["loop"].values())
    print(
        f"\nwall time: median {statistics.median(walls):.1f} s "
        f"(runs: {', '.join(f'{w:.1f}' for w in walls)}); measured under load: load average "
        + ", ".join(f"{r['load'][0][0]:.1f}-{r['load'][1][0]:.1f}" for r in runs)
    )
    print(f"\nmedian run ({med['wall']:.1f} s), by rule family:\n")
    print("| family | jobs | job seconds | event-loop seconds | overhead factor |")
    print("|---|---|---|---|---|")
    for f in ORDER:
        n, s = med["jobs"][f]
        loop = med["loop"][f]
        factor = f"{s / loop:.1f}" if loop > 0 else "–"
        print(f"| {f} | {n} | {s:.1f} | {loop:.1f} | {factor} |")
    total_jobs = sum(s for _, s in med["jobs"].values())
    print(
        f"| **all** ({a.cores} cores × {med['wall']:.1f} s wall) | {med['n_jobs']} | "
        f"{total_jobs:.1f} | {loop_total:.1f} | "
        f"{a.cores * med['wall'] / loop_total:.1f} |"
    )
    print(
        "\noverhead factor: job seconds / event-loop seconds per family; for all, cores × "
        "wall time / event-loop seconds (1 = every core always in the event loop)"
    )


if __name__ == "__main__":
    main()

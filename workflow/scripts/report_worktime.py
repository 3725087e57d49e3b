"""Rule report_error_vs_runtime: run ``python -m engine worktime`` with the config's sizes.

Config (optional; ``worktime:`` at the top level, or under ``reports:`` if that is a mapping):
``quick`` (bool), ``seed`` (int), ``sizes`` (overrides of engine.reports.worktime.FULL).
"""

import json

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    import engine_report

    sec = engine_report.section(snakemake.config, "worktime")
    out = snakemake.output
    args = [
        "--out-nc",
        out.nc,
        "--out-md",
        out.md,
        "--out-png",
        out.png,
        "--bed-cache",
        snakemake.params.bed_cache,
    ]
    if sec.get("quick", False):
        args.append("--quick")
    if "seed" in sec:
        args += ["--seed", str(int(sec["seed"]))]
    if sec.get("sizes"):
        args += ["--sizes", json.dumps(sec["sizes"], sort_keys=True)]
    engine_report.run("worktime", args)

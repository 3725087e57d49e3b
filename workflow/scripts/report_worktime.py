"""Rule report_error_vs_runtime: run ``python -m engine.worktime`` with the config's sizes.

Config (optional; ``worktime:`` at the top level, or under ``reports:`` if that is a mapping):
``quick`` (bool), ``seed`` (int), ``sizes`` (overrides of engine.worktime.FULL).
"""

import contextlib
import json

from engine import worktime

cfg = snakemake.config  # noqa: F821
sec = cfg.get("worktime")
if sec is None and isinstance(cfg.get("reports"), dict):
    sec = cfg["reports"].get("worktime")
sec = sec or {}

out = snakemake.output  # noqa: F821
args = ["--out-nc", out.nc, "--out-md", out.md, "--out-png", out.png,
        "--bed-cache", snakemake.params.bed_cache]  # noqa: F821
if sec.get("quick", False):
    args.append("--quick")
if "seed" in sec:
    args += ["--seed", str(int(sec["seed"]))]
if sec.get("sizes"):
    args += ["--sizes", json.dumps(sec["sizes"], sort_keys=True)]

with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):  # noqa: F821
    print("python -m engine.worktime " + " ".join(args), flush=True)
    rc = worktime.main(args)
if rc != 0:
    log_file = snakemake.log[0]  # noqa: F821
    raise SystemExit(f"engine.worktime exited with status {rc} (see {log_file})")

"""Rule report_stability: run ``python -m engine.stability`` (the engine's stiff and extreme
cases), quick if the config says ``stability: {quick: true}`` (or under ``reports:``)."""

import contextlib

from engine import stability

cfg = snakemake.config  # noqa: F821
sec = cfg.get("stability")
if sec is None and isinstance(cfg.get("reports"), dict):
    sec = cfg["reports"].get("stability")
sec = sec or {}

out = snakemake.output  # noqa: F821
args = ["--out-md", out.md, "--out-nc", out.nc]
if sec.get("quick", False):
    args.append("--quick")

with open(snakemake.log[0], "w") as log, contextlib.redirect_stdout(log), \
        contextlib.redirect_stderr(log):  # noqa: F821
    print("python -m engine.stability " + " ".join(args), flush=True)
    rc = stability.main(args)
if rc not in (0, None):
    log_file = snakemake.log[0]  # noqa: F821
    raise SystemExit(f"engine.stability exited with status {rc} (see {log_file})")

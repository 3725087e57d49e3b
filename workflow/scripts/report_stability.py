"""Rule report_stability: run ``python -m engine stability`` (the engine's stiff and extreme
cases), quick if the config says ``stability: {quick: true}`` (or under ``reports:``)."""

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    import engine_report

    sec = engine_report.section(snakemake.config, "stability")
    args = ["--out-md", snakemake.output.md, "--out-nc", snakemake.output.nc]
    if sec.get("quick", False):
        args.append("--quick")
    engine_report.run("stability", args)

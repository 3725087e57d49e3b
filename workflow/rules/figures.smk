"""The paper's figures 1-6 and the crater animation; the scripts read merged datasets only.

Each is in the HTML report (``snakemake --report results/report.html``, after a run) with
its caption from workflow/report/, under the category FIGURES_CATEGORY; the report's front
page is workflow/report/workflow.rst.
"""

FIGURES_CATEGORY = "Figures of the paper"


report: "../report/workflow.rst"


#: The files of figure ``name`` (one per config format, as figure() lists them), the PNG
#: flagged for the report with the caption workflow/report/<caption>.rst (the report shows
#: PNG files; other formats are left out of it).
report_figure = lambda name, caption, subcategory: [
    (report(f, caption=f"../report/{caption}.rst", category=FIGURES_CATEGORY,
            subcategory=subcategory) if f.endswith(".png") else f)
    for f in figure(name)
]


rule fig1_scattering:
    input:
        f"{OUT}/scattering/scattering.nc",
        plotting=PLOTTING,
    output:
        report_figure("fig1_scattering", "fig1", "Fig. 1: scattering angle"),
    log:
        f"{LOGS}/figures/fig1_scattering.log",
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/fig1_scattering.py"


rule fig2_gas_speeds:
    input:
        f"{OUT}/gas/gas.nc",
        plotting=PLOTTING,
    output:
        report_figure("fig2_gas_speeds", "fig2", "Fig. 2: gas speeds"),
    log:
        f"{LOGS}/figures/fig2_gas_speeds.log",
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/fig2_gas_speeds.py"


rule fig3_mixture_speeds:
    input:
        f"{OUT}/mixture/mixture.nc",
        plotting=PLOTTING,
    output:
        report_figure("fig3_mixture_speeds", "fig3", "Fig. 3: mixture speeds"),
    log:
        f"{LOGS}/figures/fig3_mixture_speeds.log",
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/fig3_mixture_speeds.py"


rule fig4_energy_decay:
    input:
        f"{OUT}/energy_decay/energy_decay.nc",
        plotting=PLOTTING,
    output:
        report_figure("fig4_energy_decay", "fig4", "Fig. 4: energy decay"),
    log:
        f"{LOGS}/figures/fig4_energy_decay.log",
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/fig4_energy_decay.py"


rule fig5_crater_bed:
    input:
        f"{OUT}/crater/{SWEEP_FILES[crater_sweeps()[0]]}_sweep.nc",
        plotting=PLOTTING,
    output:
        report_figure("fig5_crater_bed", "fig5", "Fig. 5: crater bed"),
    log:
        f"{LOGS}/figures/fig5_crater_bed.log",
    params:
        point=config["crater"]["point"],
        member=config["crater"]["animation"]["member"],
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/fig5_crater_bed.py"


rule fig6_crater_size:
    input:
        **{s: f"{OUT}/crater/{SWEEP_FILES[s]}_sweep.nc" for s in crater_sweeps()},
        plotting=PLOTTING,
    output:
        report_figure("fig6_crater_size", "fig6", "Fig. 6: crater size"),
    log:
        f"{LOGS}/figures/fig6_crater_size.log",
    params:
        point=config["crater"]["point"],
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/fig6_crater_size.py"


rule crater_gif:
    input:
        f"{OUT}/crater/animation.nc",
        plotting=PLOTTING,
    output:
        report(
            f"{FIGURES}/crater_impact.gif",
            caption="../report/crater_gif.rst",
            category=FIGURES_CATEGORY,
            subcategory="Crater animation",
        ),
    log:
        f"{LOGS}/figures/crater_impact.log",
    params:
        fps=config["crater"]["animation"].get("fps", 20),
    resources:
        runtime=10,
        mem_mb=2000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/crater_gif.py"

"""The paper's figures 1-6 and the crater animation; the scripts read merged datasets only."""


rule fig1_scattering:
    input:
        f"{OUT}/scattering/scattering.nc",
        plotting=PLOTTING,
    output:
        figure("fig1_scattering"),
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
        figure("fig2_gas_speeds"),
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
        figure("fig3_mixture_speeds"),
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
        figure("fig4_energy_decay"),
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
        figure("fig5_crater_bed"),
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
        figure("fig6_crater_size"),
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
        f"{FIGURES}/crater_impact.gif",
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

"""Figures 5 and 6: one job per crater sweep point and member, each on its member's cached bed
(rule packing); one merged dataset per sweep; one extra run with snapshots for the animation."""


rule crater_member:
    input:
        flag=NUMBA_FLAG,
        engine=SIMULATION_SOURCES,
        bed=crater_bed,
    output:
        out(f"{CRATER_POINT}/member_{{member}}.nc"),
    log:
        logfile(f"{CRATER_POINT}/member_{{member}}.log"),
    params:
        sets=lambda wildcards, input: experiment_sets(
            "crater",
            wildcards.member,
            mass_ratio=float(wildcards.mass_ratio),
            radius_ratio=float(wildcards.radius_ratio),
            xi=float(wildcards.xi),
            bed_cache=str(Path(input.bed).parent),
        ),
    group:
        "crater"
    resources:
        runtime=5,
        mem_mb=500,
    conda:
        "../envs/hardisks.yaml"
    shell:
        "python -m engine scene crater {params.sets} --out {output} > {log} 2>&1"


rule merge_crater_sweep:
    input:
        lambda wildcards: crater_member_files(SWEEP_PARAM[wildcards.sweep]),
    output:
        out("crater/{sweep}_sweep.nc"),
    log:
        logfile("crater/merge_{sweep}.log"),
    wildcard_constraints:
        sweep="|".join(SWEEP_FILES.values()),
    params:
        dims=lambda wildcards: [SWEEP_PARAM[wildcards.sweep], "member"],
    resources:
        runtime=5,
        mem_mb=2000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/merge.py"


rule crater_animation:
    input:
        flag=NUMBA_FLAG,
        engine=SIMULATION_SOURCES,
        bed=crater_bed_of(config["crater"]["animation"]["member"]),
    output:
        f"{OUT}/crater/animation.nc",
    log:
        f"{LOGS}/crater/animation.log",
    params:
        sets=lambda wildcards, input: experiment_sets(
            "crater",
            config["crater"]["animation"]["member"],
            **config["crater"]["point"],
            snapshots=config["crater"]["animation"]["snapshots"],
            bed_cache=str(Path(input.bed).parent),
        ),
    resources:
        runtime=10,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    shell:
        "python -m engine scene crater {params.sets} --out {output} > {log} 2>&1"

"""Figures 2-4: the gas and the mixture (one job per ensemble member, merged along member)
and the energy decay of the mixture (one job per xi and member, merged along xi and member)."""


rule gas_member:
    input:
        flag=NUMBA_FLAG,
        engine=SIMULATION_SOURCES,
    output:
        out("{experiment}/member_{member}.nc"),
    log:
        logfile("{experiment}/member_{member}.log"),
    wildcard_constraints:
        experiment="gas|mixture",
    params:
        sets=lambda wildcards: experiment_sets(wildcards.experiment, wildcards.member),
    group:
        "gases"
    resources:
        runtime=5,
        mem_mb=500,
    conda:
        "../envs/hardisks.yaml"
    shell:
        "python -m engine scene {wildcards.experiment} {params.sets} --out {output} > {log} 2>&1"


rule energy_decay_member:
    input:
        flag=NUMBA_FLAG,
        engine=SIMULATION_SOURCES,
    output:
        out("energy_decay/xi~{xi}/member_{member}.nc"),
    log:
        logfile("energy_decay/xi~{xi}/member_{member}.log"),
    params:
        sets=lambda wildcards: experiment_sets(
            "energy_decay", wildcards.member, xi=float(wildcards.xi)
        ),
    group:
        "gases"
    resources:
        runtime=10,
        mem_mb=500,
    conda:
        "../envs/hardisks.yaml"
    shell:
        "python -m engine scene energy_decay {params.sets} --out {output} > {log} 2>&1"


rule merge_members:
    input:
        lambda wildcards: expand(
            out("{experiment}/member_{member}.nc"),
            experiment=wildcards.experiment,
            member=members(wildcards.experiment),
        ),
    output:
        out("{experiment}/{experiment}.nc"),
    log:
        logfile("{experiment}/merge.log"),
    wildcard_constraints:
        experiment="gas|mixture",
    params:
        dims=["member"],
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/merge.py"


rule merge_energy_decay:
    input:
        expand(
            out("energy_decay/xi~{xi}/member_{member}.nc"),
            xi=[num(x) for x in config["energy_decay"]["xi"]],
            member=members("energy_decay"),
        ),
    output:
        f"{OUT}/energy_decay/energy_decay.nc",
    log:
        f"{LOGS}/energy_decay/merge.log",
    params:
        dims=["xi", "member"],
    resources:
        runtime=5,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/merge.py"

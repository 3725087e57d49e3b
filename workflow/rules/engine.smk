"""Numba compiles once per workflow: every simulation job depends on this rule's flag."""


rule warm_numba:
    input:
        engine=SIMULATION_SOURCES,
    output:
        NUMBA_FLAG,
    log:
        f"{LOGS}/warm_numba.log",
    resources:
        runtime=10,
        mem_mb=1000,
    conda:
        "../envs/hardisks.yaml"
    script:
        "../scripts/warm_numba.py"

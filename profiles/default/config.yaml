# The workflow's default profile: Snakemake reads profiles/default/ by itself (without
# --workflow-profile; `--workflow-profile none` leaves it out; profiles/slurm replaces it).
#
# scheduler greedy: the default ILP scheduler solves a linear program (pulp and its CBC
# solver) at every round of ready jobs; on the quick config's 44 short jobs that cost
# 11.5 CPU s of the run's 119 (docs/performance.md#budget), and with every job asking one
# core of --cores N there is nothing for it to optimise that the greedy scheduler misses.
scheduler: greedy

# Snakemake profile for a SLURM cluster (snakemake >= 8 with snakemake-executor-plugin-slurm):
#
#     pip install snakemake-executor-plugin-slurm
#     snakemake --workflow-profile profiles/slurm                   # the paper's experiments
#     snakemake --workflow-profile profiles/slurm --configfile config/quick.yaml
#
# Every rule declares its own runtime (minutes) and mem_mb; the defaults below only cover
# rules that do not.  Without slurm_account and slurm_partition the plugin submits to the
# cluster's default partition (the one `sinfo` marks with *) and guesses the account from
# sacct (or submits without one); set them below, or on the command line with
# --default-resources slurm_account=ACC slurm_partition=PART runtime=10 mem_mb=1000
# cpus_per_task=1 (a command-line --default-resources replaces this file's whole list).
# Run from a login node with the project's virtualenv active: the jobs inherit PATH, and the
# numba cache lives in the project folder (shared file system), compiled once by rule
# warm_numba.
#
# A cluster without slurmdbd (sacct has no records): add --slurm-status-command squeue, and
# check that `scontrol show config` has MinJobAge >= 120 s (squeue must still list a job that
# has finished when the plugin next looks).  A node with fewer CPUs than `cores` below: pass
# --cores N (group jobs ask for `cores` CPUs; a job no node can hold pends for ever).
#
# Tested: .ci/slurm starts a one-node SLURM (Debian's slurm-wlm 22.05, no slurmdbd) on the CI
# machine and runs the quick config through this profile (snakemake-executor-plugin-slurm 2.8).
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
keep-going: true

default-resources:
  runtime: 10
  mem_mb: 1000
  cpus_per_task: 1
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"

# Short jobs are bundled into one SLURM job each: a group job holds this many sweep points
# or ensemble members (rules with group "crater", "gases").  Within a group job at most
# `cores` members run at the same time, the rest in series (Snakemake adds up the runtime of
# the series), so a crater group job asks for 4 CPUs and 6 x its members' runtime.
group-components:
  - crater=24
  - gases=8
cores: 4

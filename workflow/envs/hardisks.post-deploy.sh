#!/usr/bin/env bash
# Run by Snakemake inside the new conda environment, from the working directory (the
# project's root): install the project's engine package into it, its dependencies being
# those of hardisks.yaml.
set -euo pipefail
python -m pip install --no-deps --no-build-isolation -e .

"""Merge scene files (snakemake.input) along snakemake.params.dims into snakemake.output[0]."""

import sys

from engine.merge import write_merged

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stdout = sys.stderr = log
    ds = write_merged(snakemake.input, snakemake.output[0], dims=snakemake.params.dims)  # noqa: F821
    print(f"merged {len(snakemake.input)} files along {snakemake.params.dims}: "  # noqa: F821
          + ", ".join(f"{d}={n}" for d, n in ds.sizes.items()))

"""Merge scene files (snakemake.input) along snakemake.params.dims into snakemake.output[0]."""

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    from engine.scenes.merge import write_merged

    ds = write_merged(snakemake.input, snakemake.output[0], dims=snakemake.params.dims)
    print(f"merged {len(snakemake.input)} files along {snakemake.params.dims}: "
          + ", ".join(f"{d}={n}" for d, n in ds.sizes.items()))

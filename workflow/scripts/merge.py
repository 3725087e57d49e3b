"""Merge scene files (snakemake.input) along snakemake.params.dims into snakemake.output[0].

With ``params.points`` the inputs are point files of engine.scenes.batch (every member of a
point in one file): they are merged along dims and member, as the members' own files would
be (engine.scenes.batch.merge_points)."""

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    from engine.io import to_netcdf

    dims = list(snakemake.params.dims)
    if snakemake.params.get("points", False):
        from engine.scenes.batch import merge_points

        ds = merge_points(snakemake.input, dims)
        to_netcdf(ds, snakemake.output[0])
    else:
        from engine.scenes.merge import write_merged

        ds = write_merged(snakemake.input, snakemake.output[0], dims=dims)
    print(
        f"merged {len(snakemake.input)} files along {dims}: "
        + ", ".join(f"{d}={n}" for d, n in ds.sizes.items())
    )

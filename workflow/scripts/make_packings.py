"""Rule crater_beds: make every packing of snakemake.output in this one process (each file
named by what makes it, engine.packing.parse_packing_path; written atomically with the hash
of its checked content), instead of one process per bed."""

import time

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    from engine.packing import get_packing, parse_packing_path

    t0 = time.perf_counter()
    for path in snakemake.output:
        spec = parse_packing_path(path)
        get_packing(
            spec.n,
            spec.phi,
            spec.region,
            spec.method,
            spec.seed,
            root=str(path).rsplit("/", 1)[0],
            **spec.options(),
        )
    print(f"{len(snakemake.output)} packings in {time.perf_counter() - t0:.2f} s")

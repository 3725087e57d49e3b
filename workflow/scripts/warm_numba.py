"""Compile the engine's numba kernels once, into numba's on-disk cache, before any simulation.

Every simulation job depends on the flag this writes, so two jobs never compile the same
kernels at the same time and no job pays the ~40 s of compilation: each one loads the
kernels from the cache (``engine._numba.cache_root()``: a folder named by the hash of the
kernel sources, below ``NUMBA_CACHE_DIR`` when that is set).  Tiny systems exercise every
kernel the pipeline's scenes reach: RSA packing, the grid's overlap check, the event loop
with walls and with an open boundary, elastic and inelastic collisions with the TC model.
"""

import time

from logs import logged

snakemake = globals()["snakemake"]
t0 = time.perf_counter()

with logged(snakemake):
    import engine
    from engine import make_state, run
    from engine._numba import cache_root
    from engine.packing import make_packing

    # a bed (RSA kernels), then a gas in it with walls, the grid, xi < 1 and the TC model
    st, _ = make_packing(60, 0.3, None, "rsa", 0, velocities="speed", v0=1.0)
    run(st, until_mean_collisions=2)
    run(st, xi=0.5, tc=1e-4, until_mean_collisions=2)
    # two-body scattering with no walls (open boundary)
    pair = make_state(
        [0.0, -0.5], [0.0, 0.05], [0.0, 1.0], [0.0, 0.0], [0.1, 0.001], [1e6, 1.0], boundary="open"
    )
    run(pair, until_time=2.0)

    seconds = time.perf_counter() - t0
    out = snakemake.output[0]
    with open(out, "w") as fh:
        fh.write(
            f"engine_version {engine.__version__}\n"
            f"engine_source_hash {engine.source_hash()}\n"
            f"numba_cache_dir {cache_root()}\n"
            f"seconds {seconds:.1f}\n"
        )
    print(f"numba kernels ready in {seconds:.1f} s (cache {cache_root()})")

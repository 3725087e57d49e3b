"""Time the packing generators of engine.packing.

    .venv/bin/python benchmarks/bench_configs.py [--repeat 5] [--warm-cache] [--quick]

Numba compile time is measured separately: by default the kernels are compiled into a fresh,
temporary cache (so the first call is a real compile), then every case runs ``--repeat``
times with seeds 1, 2, ... and the table gives the median (and min, max) wall time of
``make_packing`` (placement, labels, velocities and the final overlap check; no file I/O).
``--warm-cache`` uses the project's numba cache instead (the first call then only loads).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

CASES = [
    # label, n, phi, region, method, options, target seconds
    ("seed gas (r = 0.001)", 1000, 1000 * 3.141592653589793e-6, None, "rsa", {}, None),
    ("crater bed, lower half", 1000, 0.5, (0.0, 1.0, 0.0, 0.5), "rsa", {}, 10.0),
    ("RSA near its limit", 10000, 0.52, None, "rsa", {}, None),
    ("RSA, lower half", 100000, 0.5, (0.0, 1.0, 0.0, 0.5), "rsa", {}, None),
    ("dense equal", 1000, 0.8, None, "dense", {}, None),
    ("dense 1:1.4", 1000, 0.8, None, "dense", {"size_ratio": 1.4}, None),
    ("dense equal", 10000, 0.8, None, "dense", {}, 60.0),
    ("dense 1:1.4", 10000, 0.8, None, "dense", {"size_ratio": 1.4}, 60.0),
    ("dense 1:1.4, phi 0.82", 10000, 0.82, None, "dense", {"size_ratio": 1.4}, None),
    ("dense 1:1.4", 100000, 0.8, None, "dense", {"size_ratio": 1.4}, None),
]
QUICK = {1, 6, 7}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--warm-cache",
        action="store_true",
        help="use the project's numba cache (compile time is then load time)",
    )
    ap.add_argument("--quick", action="store_true", help="only the two target cases and one more")
    args = ap.parse_args(argv)

    if not args.warm_cache:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="bench_configs_numba_")
    from engine import packing  # after NUMBA_CACHE_DIR is set

    t = time.perf_counter()
    packing.make_packing(50, 0.3, None, "rsa", 0)
    t_rsa = time.perf_counter() - t
    t = time.perf_counter()
    packing.make_packing(50, 0.7, None, "dense", 0)
    t_dense = time.perf_counter() - t
    what = "load from cache" if args.warm_cache else "compile"
    print(f"first call ({what}): rsa + check {t_rsa:.2f} s, dense {t_dense:.2f} s")
    print(f"{args.repeat} runs per case (seeds 1..{args.repeat}); times in seconds\n")

    head = (
        f"{'case':<24} {'N':>7} {'phi':>6} {'method':>6} {'median':>8} {'min':>8} "
        f"{'max':>8} {'target':>7}  work (median)"
    )
    print(head)
    print("-" * len(head))
    for k, (label, n, phi, region, method, opts, target) in enumerate(CASES):
        if args.quick and k not in QUICK:
            continue
        times, work = [], []
        for seed in range(1, args.repeat + 1):
            t = time.perf_counter()
            _, attrs = packing.make_packing(n, phi, region, method, seed, time_budget=600, **opts)
            times.append(time.perf_counter() - t)
            work.append(attrs.get("rsa_trials", attrs.get("dense_fire_steps")))
        unit = "trials" if method == "rsa" else "FIRE steps"
        tgt = f"< {target:g}" if target else ""
        ok = "" if target is None else ("  ok" if statistics.median(times) < target else "  SLOW")
        print(
            f"{label:<24} {n:>7} {phi:>6.3g} {method:>6} {statistics.median(times):>8.3f} "
            f"{min(times):>8.3f} {max(times):>8.3f} {tgt:>7}  "
            f"{int(statistics.median(work))} {unit}{ok}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Engine benchmark: pair collisions per CPU second, compile time apart, memory per disk.

    python benchmarks/bench_engine.py [--quick] [--repeats 3] [--sizes 1e3,1e4,1e5,1e6] [--big]
                                      [--cell-factor A] [--queue auto|heap|bpq] [--gas-only]
                                      [--phis 0.01,0.3] [--no-gas]

Systems: N = 10^3 … 10^6 (``--sizes``; ``--big`` adds 10^7 when memory allows) at φ = 0.01
and 0.3 in a periodic unit box (``--phis`` for other packing fractions), and the paper's gas
(N = 1000, r = 0.001) with walls and periodic (``--gas-only``: these two alone;
``--no-gas``: without them, so that one size and fraction fits in a short window). Each
system starts from a jittered square lattice with unit speeds in random directions and is
first run for 2 collisions per disk (at most 10^6 pair collisions: 0.2 per disk at 10^7),
not timed; then each timed run goes on for max(10^6, min(5 N, 2·10^6)) pair collisions (a
tenth in --quick). A shared machine's load distorts wall time, so the figures are collisions
per CPU second (``time.process_time``), wall-clock beside them, with the 1-minute load
average (``os.getloadavg``) at the end of each run: all medians over ``--repeats`` (at least
3) runs. Columns: the cost per collision relative to N = 10^4 at the same φ, events per
collision (collisions + wall hits + cell crossings + stale events), and the memory the run
allocates per disk (tracemalloc peak over the run / N), and the event queue (``--queue``: by
N as the engine chooses, or the 4-ary heap or the bounded priority queue at every N, for the
A/B that places engine.eventqueue.BPQ_MIN_N).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
import tracemalloc

import numpy as np

from engine import eventqueue, make_state, run


def lattice(n, phi, seed=1, boundary="periodic", r=None):
    rng = np.random.default_rng(seed)
    k = int(math.ceil(math.sqrt(n)))
    if r is None:
        r = math.sqrt(phi / (n * math.pi))
    a = 1.0 / k
    g = (np.arange(k) + 0.5) * a
    X, Y = np.meshgrid(g, g)
    free = a - 2 * r
    x = X.ravel()[:n] + rng.uniform(-0.4, 0.4, n) * free
    y = Y.ravel()[:n] + rng.uniform(-0.4, 0.4, n) * free
    th = rng.uniform(0, 2 * np.pi, n)
    return make_state(x, y, np.cos(th), np.sin(th), r, 1.0, boundary=boundary)


def measure(st, ncoll, repeats, cell_factor, warm_pairs):
    warm = run(st, until_pp_collisions=warm_pairs, cell_factor=cell_factor, check=False)
    st = warm.state
    rates, cpu_rates, epc, mem, load = [], [], [], [], []
    for _ in range(repeats):
        tracemalloc.start()
        cpu = time.process_time()
        res = run(st, until_pp_collisions=ncoll, cell_factor=cell_factor, check=False)
        cpu = time.process_time() - cpu
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        load.append(os.getloadavg()[0])
        rates.append(res.pp_collisions / res.wall_seconds)
        cpu_rates.append(res.pp_collisions / cpu)
        epc.append(res.events / res.pp_collisions)
        mem.append(peak / st.n)
    med = statistics.median
    return med(rates), med(cpu_rates), med(epc), med(mem), med(load), res


def available_bytes():
    """MemAvailable from /proc/meminfo (inf where there is none)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return math.inf


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=3, help="at least 3")
    ap.add_argument("--cell-factor", type=float, default=None)
    ap.add_argument("--sizes", default="1e3,1e4,1e5,1e6")
    ap.add_argument("--big", action="store_true", help="add N = 10^7 (needs about 3 GB)")
    ap.add_argument("--queue", choices=("auto", "heap", "bpq"), default="auto")
    ap.add_argument("--gas-only", action="store_true", help="only the paper's gas")
    ap.add_argument("--no-gas", action="store_true", help="without the paper's gas")
    ap.add_argument("--phis", default="0.01,0.3", help="packing fractions of the periodic systems")
    args = ap.parse_args(argv)
    if args.repeats < 3:
        ap.error("--repeats must be at least 3 (the figures are medians)")
    if args.gas_only and args.no_gas:
        ap.error("--gas-only and --no-gas exclude each other")
    try:
        phis = [float(p) for p in args.phis.split(",")]
    except ValueError:
        ap.error(f"--phis: comma-separated packing fractions, got {args.phis!r}")
    if not all(0.0 < p < 0.9 for p in phis):
        ap.error(f"--phis: packing fractions between 0 and 0.9, got {args.phis!r}")
    if args.queue != "auto":  # every run of this process gets that queue
        eventqueue.BPQ_MIN_N = 0 if args.queue == "bpq" else 1 << 62

    t = time.perf_counter()
    first = run(lattice(100, 0.1), max_events=10)
    print(
        f"compile (or cache load): {first.compile_seconds:.2f} s "
        f"(first call {time.perf_counter() - t:.2f} s)\n"
    )

    sizes = [int(float(s)) for s in args.sizes.split(",")]
    if args.big and 10**7 not in sizes:
        if available_bytes() > 3e9:
            sizes.append(10**7)
        else:
            print("N = 10^7 left out: less than 3 GB of memory available\n")
    rows = []
    systems = [
        (f"periodic phi={phi}", n, lambda n=n, phi=phi: lattice(n, phi))
        for phi in phis
        for n in ([] if args.gas_only else sizes)
    ]
    if not args.no_gas:
        systems.append(
            ("seed gas, walls", 1000, lambda: lattice(1000, 0, boundary="walls", r=0.001))
        )
        systems.append(("seed gas, periodic", 1000, lambda: lattice(1000, 0, r=0.001)))
    print(
        f"{'system':<20} {'N':>8} {'collisions/s':>13} {'coll/CPU s':>13} {'cost vs 1e4':>11} "
        f"{'events/coll':>11} {'bytes/disk':>10} {'load 1m':>7} {'cells':>11} {'queue':>5}"
    )
    ref = {}
    for name, n, make in systems:
        ncoll = max(10**6, min(5 * n, 2 * 10**6)) // (10 if args.quick else 1)
        warm = min(n, 10**6)  # 2 collisions per disk, at most 2·10^6 collisions
        rate, cpu_rate, epc, mem, load, res = measure(
            make(), ncoll, args.repeats, args.cell_factor, warm
        )
        if n == 10**4:
            ref[name] = cpu_rate
        rows.append((name, n, rate, cpu_rate, epc, mem, load, res.cells))
        print(f"  ({name}, N = {n}: done)", file=sys.stderr, flush=True)
    for name, n, rate, cpu_rate, epc, mem, load, cells in rows:
        rel = ref.get(name, float("nan")) / cpu_rate
        print(
            f"{name:<20} {n:>8d} {rate:>13.3e} {cpu_rate:>13.3e} {rel:>11.2f} {epc:>11.2f} "
            f"{mem:>10.0f} {load:>7.2f} {cells[0]:>5d}x{cells[1]:<5d} "
            f"{eventqueue.queue_kind(n):>5}"
        )
    sys.stdout.flush()


if __name__ == "__main__":
    main()

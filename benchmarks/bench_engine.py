"""Engine benchmark: pair collisions per second, compile time apart, memory per disk.

    python benchmarks/bench_engine.py [--quick] [--repeats 3] [--cell-factor A]

Systems: N = 10^3 … 10^6 at φ = 0.01 and 0.3 in a periodic unit box, and the seed paper's gas
(N = 1000, r = 0.001, walls).  Each system starts from a jittered square lattice with unit
speeds in random directions and is first run for 2 collisions per disk (not timed); then the
timed run goes on for max(10^6, 5 N) pair collisions (a tenth in --quick).  The table prints the
median over repeats of collisions per second, the cost per collision relative to N = 10^4 at
the same φ, events per collision (collisions + wall hits + cell crossings + stale events),
and the memory the run allocates per disk (tracemalloc peak over the run / N).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
import tracemalloc

import numpy as np

from engine import make_state, run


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


def measure(st, ncoll, repeats, cell_factor):
    warm = run(st, until_mean_collisions=2, cell_factor=cell_factor, check=False)
    st = warm.state
    rates, cpu_rates, epc, mem = [], [], [], []
    for _ in range(repeats):
        tracemalloc.start()
        cpu = time.process_time()
        res = run(st, until_pp_collisions=ncoll, cell_factor=cell_factor, check=False)
        cpu = time.process_time() - cpu
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        rates.append(res.pp_collisions / res.wall_seconds)
        cpu_rates.append(res.pp_collisions / cpu)
        epc.append(res.events / res.pp_collisions)
        mem.append(peak / st.n)
    med = statistics.median
    return med(rates), med(cpu_rates), med(epc), med(mem), res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cell-factor", type=float, default=None)
    ap.add_argument("--sizes", default="1e3,1e4,1e5,1e6")
    args = ap.parse_args(argv)

    t = time.perf_counter()
    first = run(lattice(100, 0.1), max_events=10)
    print(
        f"compile (or cache load): {first.compile_seconds:.2f} s "
        f"(first call {time.perf_counter() - t:.2f} s)\n"
    )

    sizes = [int(float(s)) for s in args.sizes.split(",")]
    rows = []
    systems = [
        (f"periodic phi={phi}", n, lambda n=n, phi=phi: lattice(n, phi))
        for phi in (0.01, 0.3)
        for n in sizes
    ]
    systems.append(("seed gas, walls", 1000, lambda: lattice(1000, 0, boundary="walls", r=0.001)))
    print(
        f"{'system':<20} {'N':>8} {'collisions/s':>13} {'coll/CPU s':>13} {'cost vs 1e4':>11} "
        f"{'events/coll':>11} {'bytes/disk':>10} {'cells':>11}"
    )
    ref = {}
    for name, n, make in systems:
        ncoll = max(10**6, 5 * n) // (10 if args.quick else 1)
        rate, cpu_rate, epc, mem, res = measure(make(), ncoll, args.repeats, args.cell_factor)
        if n == 10**4:
            ref[name] = cpu_rate
        rows.append((name, n, rate, cpu_rate, epc, mem, res.cells))
    for name, n, rate, cpu_rate, epc, mem, cells in rows:
        rel = ref.get(name, float("nan")) / cpu_rate
        print(
            f"{name:<20} {n:>8d} {rate:>13.3e} {cpu_rate:>13.3e} {rel:>11.2f} {epc:>11.2f} "
            f"{mem:>10.0f} {cells[0]:>5d}x{cells[1]:<5d}"
        )
    sys.stdout.flush()


if __name__ == "__main__":
    main()

"""Benchmark of the resting mechanism: a pour under gravity to rest, and a crater member.

Pour, for each N: disks of radii 0.01 and 0.014 (half each, mass ∝ r²) on a loose square
lattice in a box periodic in x and 1 wide, small random velocities, g = 1, ξ = 0.7,
t_c = 1e-5, rest speed 0.01; run until every disk rests (stop ``no_events``; a guard of 10⁹
events).  Prints the events and CPU time to rest, rests and wakes, the overlap check, and the
events in one more unit of time once at rest (the issue's bound: fewer than 10⁴ per unit
time for 1000 disks).
CPU time (``time.process_time``) beside wall time, the load average, medians of ``--repeats``
runs.

Crater (``--crater``): the impact run of one member of the pipeline's gravity crater
(``config/config.yaml`` ``gravity_crater``: 2000 disks, W = 150 r, R = 4 r, bed k from seed
``member_seed(7000, k)``, the scene's defaults otherwise), timed alone: the bed is settled
(or read from ``--bed-cache``) and the projectile placed before the clock starts.  A cached
bed is read by its path, whatever code made it (its file records which), so that engines
timed before and after a change run on the same beds.  Prints the CPU time (median of
``--repeats``) and the events by kind.

    python benchmarks/bench_resting.py [--sizes 200,1000,4000] [--repeats 3]
    python benchmarks/bench_resting.py --crater --members 0,1,2 --energies 100,10000
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from engine import make_state, run
from engine.cells import first_overlap
from engine.packing import get_settled_bed, settle
from engine.packing.settle import load_settled_bed
from engine.scenes.gravity_crater import bed_request, place_projectile
from engine.scenes.registry import resolve


def pour(n, seed=1):
    rng = np.random.default_rng(seed)
    r = np.where(rng.random(n) < 0.5, 0.01, 0.014)
    step = 0.035
    per_row = int(1.0 / step)
    k = np.arange(n)
    x = 0.5 * step + (k % per_row) * step + 0.003 * rng.random(n)
    y = 0.02 + (k // per_row) * step
    vx, vy = rng.normal(0, 0.1, n), rng.normal(0, 0.1, n)
    return make_state(
        x, y, vx, vy, r, r**2 / 1e-4, boundary="periodic_x", gravity=1.0,
        box_height=max(1.0, float(y.max()) + 0.05),
    )  # fmt: skip


def one(n):
    st = pour(n)
    kw = dict(xi=0.7, tc=1e-5, rest_speed=0.01, progress=False)
    c0, w0 = time.process_time(), time.perf_counter()
    res = run(st, max_events=10**9, **kw)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    f = res.state
    i, _, _ = first_overlap(f.x, f.y, f.radius, f.box_width, f.box_height, "x", 1e-9)
    after = run(f, until_time=f.time + 1.0, **kw)
    return dict(
        events=res.events,
        cpu=cpu,
        wall=wall,
        rests=res.rest_events,
        wakes=res.wake_events,
        resting=f.n_resting,
        overlap=i >= 0,
        settle_time=f.time,
        after=after.events,
    )


#: the pipeline's gravity crater (config/config.yaml gravity_crater)
CRATER = dict(n=2000, width=150.0, radius_ratio=4.0, seed=7000)


def crater_member(member, energy, bed_cache, repeats):
    """CPU and wall seconds (medians) of the impact run of one crater member, and its
    counts by kind (the same in every repeat: the run is deterministic)."""
    p = resolve("gravity_crater", dict(CRATER, member=member, energy=energy, bed_cache=bed_cache))
    n, seed, opts = bed_request(p)
    spec = settle.settle_spec(n, seed, **opts)
    path = spec.path(bed_cache)
    bed = (
        load_settled_bed(path)
        if path.exists()
        else get_settled_bed(n, seed, root=bed_cache, **opts)
    )
    st = place_projectile(bed, p, spec)[0]
    cpu, wall = [], []
    for _ in range(max(3, repeats)):
        c0, w0 = time.process_time(), time.perf_counter()
        res = run(st, max_events=p["max_events"], track=st.n - 1, progress=False,
                  **settle.run_rules(spec))  # fmt: skip
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall), res


def crater_table(args):
    print(
        "| member | E / (m g r) | CPU s | wall s | events | µs/event (CPU) | pairs | walls | "
        "crossings | stale | rests | wakes | stop |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in (int(s) for s in args.members.split(",")):
        for e in (float(s) for s in args.energies.split(",")):
            cpu, wall, r = crater_member(k, e, args.bed_cache, args.repeats)
            print(
                f"| {k} | {e:g} | {cpu:.2f} | {wall:.2f} | {r.events} | "
                f"{1e6 * cpu / r.events:.2f} | {r.pp_collisions} | "
                f"{r.wall_collisions} | {r.cell_crossings} | {r.stale_events} | "
                f"{r.rest_events} | {r.wake_events} | {r.stop_reason} |"
            )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="200,1000,4000")
    ap.add_argument("--repeats", type=int, default=3, help="at least 3")
    ap.add_argument("--crater", action="store_true", help="time crater members, not pours")
    ap.add_argument("--members", default="0,1,2", help="crater members k")
    ap.add_argument("--energies", default="100,1000,10000", help="impact energies, m g r")
    ap.add_argument("--bed-cache", default="results/packings", help="folder of settled beds")
    args = ap.parse_args()
    run(pour(8), xi=0.7, rest_speed=0.01, until_time=0.01, progress=False)  # compile apart
    print(f"load average at start: {os.getloadavg()}")
    if args.crater:
        crater_table(args)
        print(f"load average at end: {os.getloadavg()}")
        return
    print(
        "| N | events to rest | CPU s | wall s | rests | wakes | resting | overlap | "
        "t at rest (last event) | events in 1 more time unit |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in (int(s) for s in args.sizes.split(",")):
        rows = [one(n) for _ in range(max(3, args.repeats))]
        med = {k: statistics.median(r[k] for r in rows) for k in ("cpu", "wall")}
        r = rows[0]  # the same seed: every count is the same in each repeat
        print(
            f"| {n} | {r['events']:.3g} | {med['cpu']:.2f} | {med['wall']:.2f} | {r['rests']} | "
            f"{r['wakes']} | {r['resting']}/{n} | {'yes' if r['overlap'] else 'no'} | "
            f"{r['settle_time']:.3f} | {r['after']} |"
        )
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()

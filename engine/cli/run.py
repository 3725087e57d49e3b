"""``python -m engine run``: advance a state file and write the result as a state file.

    python -m engine run --init IN.nc --out OUT.nc [--xi XI] [--xi-wall XIW] [--tc TC]
        [--periodic] [--until-time T] [--until-mean-collisions K]
        [--until-energy-fraction F] [--max-events E]

The output is itself a valid state file (a continuation starts from it), with a per-disk
``collisions`` (pair collisions in this run) and the run attributes ``events``,
``pp_collisions``, ``wall_collisions``, ``energy_initial``, ``energy_final``, ``wall_seconds``
(event loop only, compilation excluded), ``stop_reason``, plus the parameters and the engine
version.  It is written atomically: an interrupted run leaves no file.
"""

from __future__ import annotations

import argparse
import math


def _float(text):
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def _count(text):
    """A whole number of events: 1000, 1e6 (but not 1.5, -1 or nan)."""
    v = _float(text)
    if not (math.isfinite(v) and v >= 0 and v == int(v)):
        raise argparse.ArgumentTypeError(f"must be a whole number >= 0, got {text!r}")
    return int(v)


def register(sub):
    p = sub.add_parser("run", help="advance a state file", description=__doc__.split("\n\n")[0])
    p.add_argument("--init", required=True, help="input state file (netCDF)")
    p.add_argument("--out", required=True, help="output state file (netCDF)")
    p.add_argument("--xi", type=_float, default=1.0, help="restitution of pair collisions")
    p.add_argument(
        "--xi-wall", type=_float, default=None, help="restitution of walls (default: --xi)"
    )
    p.add_argument("--tc", type=_float, default=0.0, help="TC model contact time (0: off)")
    p.add_argument("--periodic", action="store_true", help="periodic box (overrides the file)")
    p.add_argument("--until-time", type=_float, default=None)
    p.add_argument("--until-mean-collisions", type=_float, default=None)
    p.add_argument("--until-energy-fraction", type=_float, default=None)
    p.add_argument("--max-events", type=_count, default=None)
    p.add_argument("--cell-factor", type=_float, default=None, help="cell width / spacing")
    p.add_argument(
        "--progress",
        action="store_true",
        default=None,
        help="progress on stderr (default: when stderr is a terminal)",
    )
    p.set_defaults(func=main)


def main(args) -> int:
    from .. import __version__, source_hash
    from ..io import check_writable
    from ..simulate import run
    from ..state import read_state, write_state

    check_writable(args.out)  # before any simulation: a bad --out costs nothing
    st = read_state(args.init, check=False)
    if args.periodic:
        st = st.replace(boundary="periodic")
    max_events = args.max_events
    res = run(
        st,
        xi=args.xi,
        xi_wall=args.xi_wall,
        tc=args.tc,
        until_time=args.until_time,
        until_mean_collisions=args.until_mean_collisions,
        until_energy_fraction=args.until_energy_fraction,
        max_events=max_events,
        cell_factor=args.cell_factor,
        progress=args.progress,
    )
    attrs = res.attrs()
    attrs.update(
        xi=args.xi,
        xi_wall=args.xi if args.xi_wall is None else args.xi_wall,
        tc=args.tc,
        engine_version=__version__,
        engine_source_hash=source_hash(),
        init_file=str(args.init),
        time_initial=st.time,
    )
    write_state(args.out, res.state, extra_vars={"collisions": res.collisions}, attrs=attrs)
    return 0

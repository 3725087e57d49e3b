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

import math

from .errors import InputError


def _float(text):
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"not a number: {text!r}") from None
    return v


def register(sub):
    p = sub.add_parser("run", help="advance a state file", description=__doc__.split("\n\n")[0])
    p.add_argument("--init", required=True, help="input state file (netCDF)")
    p.add_argument("--out", required=True, help="output state file (netCDF)")
    p.add_argument("--xi", type=_float, default=1.0, help="restitution of pair collisions")
    p.add_argument("--xi-wall", type=_float, default=None, help="restitution of walls "
                   "(default: --xi)")
    p.add_argument("--tc", type=_float, default=0.0, help="TC model contact time (0: off)")
    p.add_argument("--periodic", action="store_true", help="periodic box (overrides the file)")
    p.add_argument("--until-time", type=_float, default=None)
    p.add_argument("--until-mean-collisions", type=_float, default=None)
    p.add_argument("--until-energy-fraction", type=_float, default=None)
    p.add_argument("--max-events", type=_float, default=None)
    p.add_argument("--cell-factor", type=_float, default=None, help="cell width / spacing")
    p.add_argument("--progress", action="store_true", default=None,
                   help="progress on stderr (default: when stderr is a terminal)")
    p.set_defaults(func=main)


def main(args) -> int:
    from . import __version__, source_hash
    from .simulate import run
    from .state import read_state, write_state

    st = read_state(args.init, check=False)
    if args.periodic:
        st = st.replace(boundary="periodic")
    max_events = None
    if args.max_events is not None:
        if not (math.isfinite(args.max_events) and args.max_events >= 0):
            raise InputError(f"--max-events must be a count >= 0, got {args.max_events}")
        max_events = int(args.max_events)
    res = run(st, xi=args.xi, xi_wall=args.xi_wall, tc=args.tc, until_time=args.until_time,
              until_mean_collisions=args.until_mean_collisions,
              until_energy_fraction=args.until_energy_fraction, max_events=max_events,
              cell_factor=args.cell_factor, progress=args.progress)
    attrs = res.attrs()
    attrs.update(xi=args.xi, xi_wall=args.xi if args.xi_wall is None else args.xi_wall,
                 tc=args.tc, engine_version=__version__, engine_source=source_hash(),
                 init_file=str(args.init), time_initial=st.time)
    write_state(args.out, res.state, extra_vars={"collisions": res.collisions}, attrs=attrs)
    return 0

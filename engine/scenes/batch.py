"""Many ensemble members of one scene point in one process, written as one point file.

A pipeline job pays for its process start (python, numpy, numba, xarray, netCDF4, the numba
cache) once, then runs every member of its point: each member is exactly the scene run
:func:`engine.scenes.run_scene` would make alone (its own ``seed_used``, its own bed), and
keeps its own record in the file, which is the members' merge along ``member``
(:mod:`engine.scenes.points`)::

    hardisks batch crater --members 0:100 --set mass_ratio=50 --out point.nc

    from engine.scenes import batch
    ds = batch.run_members("crater", range(100), mass_ratio=50)
"""

from __future__ import annotations

from ..errors import InputError
from ..io import check_writable, to_netcdf
from .merge import merge_sweep
from .points import MEMBER_ATTRS
from .registry import SCENES, resolve


def parse_members(text) -> list[int]:
    """``"K"``, ``"A:B"`` (A .. B-1) or ``"i,j,k"`` to a list of distinct member indices."""
    text = str(text).strip()
    try:
        if ":" in text:
            a, b = (int(s) for s in text.split(":"))
            out = list(range(a, b))
        else:
            out = [int(s) for s in text.split(",")]
    except ValueError:
        raise InputError(f"--members wants K, A:B or i,j,k (integers), got {text!r}") from None
    if not out or min(out) < 0 or len(set(out)) != len(out):
        raise InputError(f"--members {text!r}: give distinct members >= 0, at least one")
    return out


def run_members(name, members, **overrides):
    """Run scene ``name`` once per member (``overrides`` as for run_scene, without
    ``member``) in this process; return the members merged along ``member``."""
    members = [int(m) for m in members]
    if "member" in overrides:
        raise InputError("give the members as members, not as the parameter member")
    params = [resolve(name, dict(overrides, member=m)) for m in members]  # all checked first
    check = SCENES[name].check_inputs
    if check is not None:  # a cached input that would be refused, before any member's work
        for p in params:
            check(p)
    dss = [SCENES[name].func(p) for p in params]
    ds = merge_sweep(dss, ["member"])
    ds.attrs[MEMBER_ATTRS] = ",".join(v for v in ds.data_vars if v not in dss[0].data_vars)
    return ds


def write_members(name, out, members, **overrides):
    """:func:`run_members`, written to ``out`` atomically; returns the Dataset."""
    check_writable(out)
    ds = run_members(name, members, **overrides)
    to_netcdf(ds, out)
    return ds

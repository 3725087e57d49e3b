"""Many ensemble members of one scene point in one process, written as one file.

A pipeline job pays for its process start (python, numpy, numba, xarray, netCDF4, the numba
cache) once, then runs every member of its point: each member is exactly the scene run
:func:`engine.scenes.run_scene` would make alone (its own ``seed_used``, its own bed), and
keeps its own record in the file, which is the members' merge along ``member``
(:func:`engine.scenes.merge.merge_sweep`; per-member attributes such as ``seed_used``,
``events``, ``wall_seconds`` become variables over ``member``)::

    python -m engine.scenes.batch crater --members 0:100 --set mass_ratio=50 --out point.nc
    python -m engine.scenes.batch crater --members 3 --set mass_ratio=50 --out member_3.nc

    from engine.scenes import batch
    ds = batch.run_members("crater", range(100), mass_ratio=50)
    parts = batch.split_members(ds)        # one Dataset per member, as run_scene returns it
    ds = batch.merge_points(paths, ["mass_ratio"])   # point files -> (mass_ratio, member, ...)

``--members`` is ``K`` (one member), ``A:B`` (members A .. B-1) or a comma list.  One member
run alone (``--members 3``, or ``python -m engine scene NAME --set member=3``) gives the
same record as member 3 of a point file, bit for bit in every variable; only the time
attributes (``wall_seconds``, ``compile_seconds``, ``created``) differ.

Point files record which of their variables were per-member attributes
(``member_attributes``), so :func:`split_members` gives back the members' own datasets and
:func:`merge_points` merges point files exactly as the members' files would have merged.
A bad option or parameter: one line ``error: ...`` on stderr, exit status 2, no file.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import sys

from ..errors import InputError

#: global attribute of a point file: its variables that were the members' own attributes
MEMBER_ATTRS = "member_attributes"
_MERGE_ATTRS = ("merged_files", "merge_dims", MEMBER_ATTRS)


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


@contextlib.contextmanager
def _sources_hashed_once():
    """engine.source_hash() hashes the engine's files at every call (once per member); the
    code a running process executes cannot change between its members, so one hash serves
    them all."""
    from .. import source_hash
    from . import provenance

    saved = provenance.source_hash
    provenance.source_hash = functools.cache(source_hash)
    try:
        yield
    finally:
        provenance.source_hash = saved


@contextlib.contextmanager
def _merge_in_memory():
    """Let engine.scenes.merge.merge_sweep take Datasets in memory (the members just run)
    where it takes file paths: its file loader, for the block, passes a list of Datasets
    through as they are (and loads paths as before)."""
    import xarray as xr

    from . import merge

    load = merge._load

    def _load(items):
        items = list(items)
        if items and all(isinstance(d, xr.Dataset) for d in items):
            return [f"member dataset {i}" for i in range(len(items))], items
        return load(items)

    merge._load = _load
    try:
        yield merge.merge_sweep
    finally:
        merge._load = load


def run_members(name, members, **overrides):
    """Run scene ``name`` once per member (``overrides`` as for run_scene, without
    ``member``) in this process; return the members merged along ``member``."""
    from .registry import SCENES, resolve

    members = [int(m) for m in members]
    if "member" in overrides:
        raise InputError("give the members as members, not as the parameter member")
    params = [resolve(name, dict(overrides, member=m)) for m in members]  # all checked first
    with _sources_hashed_once():
        dss = [SCENES[name].func(p) for p in params]
    with _merge_in_memory() as merge_sweep:
        ds = merge_sweep(dss, ["member"])
    ds.attrs[MEMBER_ATTRS] = ",".join(v for v in ds.data_vars if v not in dss[0].data_vars)
    return ds


def write_members(name, out, members, **overrides):
    """:func:`run_members`, written to ``out`` atomically; returns the Dataset."""
    from ..io import check_writable, to_netcdf

    check_writable(out)
    ds = run_members(name, members, **overrides)
    to_netcdf(ds, out)
    return ds


def split_members(ds) -> list:
    """The members' own Datasets (as run_scene made them) from a point file's Dataset."""
    import numpy as np

    if MEMBER_ATTRS not in ds.attrs or "member" not in ds.dims:
        raise InputError(
            f"not a point file of engine.scenes.batch (no {MEMBER_ATTRS!r} or no member dimension)"
        )
    per_member = [v for v in str(ds.attrs[MEMBER_ATTRS]).split(",") if v]
    common = {k: v for k, v in ds.attrs.items() if k not in _MERGE_ATTRS}
    out = []
    for i in range(ds.sizes["member"]):
        piece = ds.isel(member=i)
        attrs = dict(common, member=int(piece["member"].values))
        for v in per_member:
            x = np.asarray(piece[v].values)
            attrs[v] = x.item() if x.dtype.kind in "OUS" else x[()]
        piece = piece.drop_vars(["member", *per_member])
        piece.attrs = attrs
        out.append(piece)
    return out


def merge_points(paths, dims):
    """Merge point files along the sweep parameters ``dims`` (and ``member``): the same
    Dataset the members' own files would give with merge_sweep(dims + ["member"])."""
    import xarray as xr

    dss = []
    for p in paths:
        try:
            ds = xr.load_dataset(p)
        except (OSError, ValueError) as exc:
            raise InputError(f"merge: cannot read {p} as netCDF: {exc}") from None
        try:
            dss += split_members(ds)
        except InputError as exc:
            raise InputError(f"merge: {p}: {exc}") from None
    with _merge_in_memory() as merge_sweep:
        return merge_sweep(dss, [*dims, "member"])


def main(argv=None) -> int:
    from .registry import SCENES, parse_sets

    p = argparse.ArgumentParser(
        prog="python -m engine.scenes.batch",
        description="Run the members of one scene point in one process, into one file.",
    )
    p.add_argument("name", choices=list(SCENES))
    p.add_argument("--members", required=True, help="K, A:B (A .. B-1) or i,j,k")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--out", required=True, metavar="FILE.nc")
    args = p.parse_args(argv)
    try:
        members = parse_members(args.members)
        parse_sets(args.name, args.set)  # every --set checked before any run
        over = {k.strip(): v.strip() for k, _, v in (s.partition("=") for s in args.set)}
        if "member" in over:
            raise InputError("give the members with --members, not --set member=")
        ds = write_members(args.name, args.out, members, **over)
    except InputError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    print(
        f"wrote {args.out}: scene {args.name}, {len(members)} members, "
        f"{float(ds['wall_seconds'].sum()) if 'wall_seconds' in ds else 0:.2f} s of event loop"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())

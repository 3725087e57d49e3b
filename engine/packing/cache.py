"""The packing cache: state files named by the request that made them (see
:mod:`engine.packing`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..state import State, read_state, write_state
from .make import check_packing, content_hash, make_packing
from .request import DEFAULT_ROOT, DEFAULT_TIME_BUDGET, packing_spec


def read_attrs(path) -> dict:
    import netCDF4

    with netCDF4.Dataset(path, "r") as ds:
        return {k: ds.getncattr(k) for k in ds.ncattrs()}


def load_packing(path, expect_name=None) -> State:
    """Read a packing file and check it (own grid check; state.validate needs engine.grid).

    With ``expect_name``, the file's ``packing_name`` attribute must match it.  A file that
    records the hash of its checked content (``content_sha256``, written by make_packing
    after its check) and whose arrays still hash to it is not checked again: the check's
    pair search loads numba kernels a job otherwise need not load, for a verdict already
    known.  Any other file (older, edited, made elsewhere) gets the full check.
    """
    path = Path(path)
    st = read_state(path, check=False)
    attrs = read_attrs(path)
    if expect_name is not None and attrs.get("packing_name") != expect_name:
        raise InputError(
            f"{path} exists but was not made by this request (its packing_name is "
            f"{attrs.get('packing_name')!r}): remove it and ask again"
        )
    region = (
        tuple(float(v) for v in np.atleast_1d(attrs["region"]))
        if "region" in attrs
        else (0.0, st.box_width, 0.0, st.box_height)
    )
    known = attrs.get("content_sha256")
    if known is None or known != content_hash(st.x, st.y, st.radius, region):
        check_packing(st.x, st.y, st.radius, region, what=str(path))
    return st


def get_packing(
    n,
    phi,
    region=None,
    method="auto",
    seed=0,
    *,
    root=DEFAULT_ROOT,
    time_budget=DEFAULT_TIME_BUDGET,
    **options,
) -> State:
    """The packing of this request from the cache ``root``: made once, then loaded.

    If :func:`packing_path` exists it is read (and checked); otherwise the packing is made
    with :func:`make_packing` and written there atomically (with its provenance).
    """
    spec = packing_spec(n, phi, region, method, seed, **options)
    path = spec.path(root)
    if path.exists():
        return load_packing(path, expect_name=spec.name)
    st, attrs = make_packing(
        spec.n,
        spec.phi,
        spec.region,
        spec.method,
        spec.seed,
        time_budget=time_budget,
        **spec.options(),
    )
    write_state(path, st, attrs=attrs)
    return st

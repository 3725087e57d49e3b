"""The packing cache: state files named by the request that made them (see
:mod:`engine.packing`), sealed by a hash of their whole contents.

A file the cache writes (:func:`write_packing`; ``hardisks pack`` too) records
``bed_sha256``, the SHA-256 of every dimension, variable (its bytes as stored) and attribute
of the file but that one (:func:`seal_hash`): positions, velocities, radii, masses,
species, resting flags, the box, boundary, gravity and time, and the request's attributes.
A cached file is used only when it still hashes to its seal: a cache read
(:func:`get_packing`) rebuilds a file that does not, or that carries no seal (made before
seals were recorded), and says so in one line; a settled bed that does not is refused with
its path (:func:`read_cached`).  A file given by its path (``hardisks crater --bed``) may
have been edited on purpose: it is used after the full check.

What made a file is part of what it is: :func:`code_hash` names the code a file's making runs
(its module and every engine module that imports, transitively, without comments and
docstrings), and a settled bed records it (:mod:`engine.packing.settle`).
"""

from __future__ import annotations

import ast
import functools
import hashlib
from pathlib import Path

import netCDF4
import numpy as np

from ..build import PACKAGE
from ..errors import InputError
from ..io import atomic_path
from ..limits import note
from ..state import State, read_state, write_state
from .make import check_packing, content_hash, make_packing
from .request import DEFAULT_ROOT, DEFAULT_TIME_BUDGET, packing_spec

#: the attribute that seals a cached file (:func:`seal_hash`)
SEAL = "bed_sha256"


class StaleCache(InputError):
    """A cached file whose contents no longer hash to its seal (edited or damaged)."""


def _imported(path: Path, node) -> list[Path]:
    """The engine modules (files) an import statement in ``path`` names: a relative import
    or one of ``engine.*``; a name imported from a package is its submodule when there is
    one, else the package's ``__init__.py``."""
    if isinstance(node, ast.Import):
        return [
            f for a in node.names if a.name.startswith("engine.")
            for f in _module_files(a.name.split(".")[1:], [])
        ]  # fmt: skip
    if node.level == 0:
        if not (node.module or "").startswith("engine"):
            return []
        base = node.module.split(".")[1:]
    else:
        here = list(path.parent.relative_to(PACKAGE).parts)
        up = len(here) - (node.level - 1)
        if up < 0:
            return []
        base = here[:up] + (node.module.split(".") if node.module else [])
    return _module_files(base, [a.name for a in node.names])


def _module_files(base: list[str], names: list[str]) -> list[Path]:
    d = PACKAGE.joinpath(*base)
    if d.with_suffix(".py").is_file():
        return [d.with_suffix(".py")]
    if not (d / "__init__.py").is_file():
        return []
    subs = [n for n in names if (d / f"{n}.py").is_file() or (d / n / "__init__.py").is_file()]
    out = [f for n in subs for f in _module_files([*base, n], [])]
    return out if names and len(subs) == len(names) else [*out, d / "__init__.py"]


@functools.cache
def code_hash(module: str) -> str:
    """SHA-256 (first 12 hex digits) of the code that running ``module`` (a path relative to
    ``engine/``, e.g. ``packing/settle.py``) can execute: that module and every engine module
    it imports, transitively (any import statement, in a function too), in path order, each
    as its path and its syntax tree written back as source without docstrings
    (:func:`ast.unparse`).  Comments, docstrings and layout do not count; any change of a
    statement, a constant or a kernel does.  Computed once per process: the code a process
    runs does not change under it."""
    todo, trees = [PACKAGE / module], {}
    while todo:
        p = todo.pop()
        if p in trees:
            continue
        trees[p] = ast.parse(p.read_text(), str(p))
        for node in ast.walk(trees[p]):
            if isinstance(node, ast.Import | ast.ImportFrom):
                todo += _imported(p, node)
            elif isinstance(node, _DOCUMENTED) and node.body and _is_docstring(node.body[0]):
                node.body = node.body[1:] or [ast.Pass()]
    h = hashlib.sha256(b"hardisks code v1: modules without docstrings, unparsed\n")
    for p in sorted(trees):
        h.update(f"module {p.relative_to(PACKAGE).as_posix()}\n".encode())
        h.update(ast.unparse(trees[p]).encode())
    return h.hexdigest()[:12]


#: the nodes a docstring documents (its first statement, a bare string)
_DOCUMENTED = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)


def _is_docstring(stmt) -> bool:
    return (
        isinstance(stmt, ast.Expr)
        and isinstance(stmt.value, ast.Constant)
        and isinstance(stmt.value.value, str)
    )


def read_attrs(path) -> dict:
    with netCDF4.Dataset(path, "r") as ds:
        return {k: ds.getncattr(k) for k in ds.ncattrs()}


def _hash_attr(h, key, value) -> None:
    a = np.asarray(value)
    h.update(f"attr {key} {a.dtype.kind}{a.dtype.itemsize} {a.shape}\n".encode())
    h.update(str(value).encode() if a.dtype.kind == "O" else a.tobytes())


def seal_hash(path) -> str:
    """SHA-256 (hex) of everything a netCDF file holds but its seal: the dimensions and
    their sizes, each variable's dimensions, type, stored bytes and attributes, and every
    global attribute except :data:`SEAL`."""
    h = hashlib.sha256(b"hardisks sealed file v1: dimensions, variables, attributes\n")
    with netCDF4.Dataset(path, "r") as ds:
        ds.set_auto_maskandscale(False)
        for name in sorted(ds.dimensions):
            h.update(f"dim {name} {len(ds.dimensions[name])}\n".encode())
        for name in sorted(ds.variables):
            v = ds.variables[name]
            data = v[:]
            h.update(f"var {name} {v.dimensions} {data.dtype.kind}{data.dtype.itemsize}\n".encode())
            if data.dtype.kind == "O":  # variable-length strings
                h.update("\0".join(map(str, np.ravel(data))).encode())
            else:
                h.update(np.ascontiguousarray(data).tobytes())
            for k in sorted(v.ncattrs()):
                _hash_attr(h, f"{name}:{k}", v.getncattr(k))
        for k in sorted(ds.ncattrs()):
            if k != SEAL:
                _hash_attr(h, k, ds.getncattr(k))
    return h.hexdigest()


def seal(path) -> None:
    """Record :func:`seal_hash` of the file in it (attribute :data:`SEAL`)."""
    digest = seal_hash(path)
    with netCDF4.Dataset(path, "a") as ds:
        ds.setncattr(SEAL, digest)


def write_packing(path, st: State, attrs: dict, **kw) -> None:
    """Write a packing as a state file (:func:`engine.state.write_state`, ``kw`` passed on)
    with its seal, atomically."""
    with atomic_path(path) as tmp:
        write_state(tmp, st, attrs=attrs, **kw)
        seal(tmp)


def read_cached(path, expect_name=None):
    """(state, region, verified) of a cached packing file.  With ``expect_name`` (a cache
    read) its ``packing_name`` attribute must match, and a file whose seal (:data:`SEAL`)
    does not match its contents is refused (:class:`StaleCache`, naming the path).
    ``region`` is its ``region`` attribute, else the box; ``verified`` is whether the file
    still hashes to its seal, or, for a file without one, whether its arrays still hash to
    the ``content_sha256`` recorded after its check: then the check's pair search, which
    loads numba kernels a job otherwise need not load, is skipped."""
    st, region, seal = _read(path, expect_name)
    if seal == "stale" and expect_name is not None:
        raise StaleCache(
            f"{path}: its contents no longer match its seal ({SEAL}): edited or damaged "
            "after it was made; remove it and ask again"
        )
    if seal == "none":
        known = read_attrs(path).get("content_sha256")
        return st, region, known == content_hash(st.x, st.y, st.radius, region)
    return st, region, seal == "sealed"


def _read(path, expect_name):
    """(state, region, seal) of a packing file: ``seal`` is ``sealed`` (it matches),
    ``stale`` (it does not) or ``none``; ``packing_name`` checked against ``expect_name``."""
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
    if SEAL not in attrs:
        return st, region, "none"
    return st, region, "sealed" if str(attrs[SEAL]) == seal_hash(path) else "stale"


def load_packing(path, expect_name=None) -> State:
    """Read a packing file and check it (own grid check; state.validate needs engine.grid).

    With ``expect_name``, the file's ``packing_name`` attribute must match it.  A file whose
    arrays still hash to the ``content_sha256`` written by make_packing after its check is
    not checked again (:func:`read_cached`); any other file (older, edited, made elsewhere)
    gets the full check.
    """
    st, region, verified = read_cached(path, expect_name)
    if not verified:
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

    If :func:`packing_path` exists and still hashes to its seal it is read; otherwise (no
    file, no seal, or contents that no longer match it) the packing is made with
    :func:`make_packing` and written there atomically, with its provenance and seal, and a
    line on stderr says why.
    """
    spec = packing_spec(n, phi, region, method, seed, **options)
    path = spec.path(root)
    if path.exists():
        st, _, seal = _read(path, spec.name)
        if seal == "sealed":
            return st
        if seal == "stale":  # edited or damaged: never used, made again
            why = f"its contents no longer match its seal ({SEAL})"
        else:
            why = "it carries no seal (made before seals were recorded)"
        note(f"cached packing {path}: {why}; made again")
    st, attrs = make_packing(
        spec.n,
        spec.phi,
        spec.region,
        spec.method,
        spec.seed,
        time_budget=time_budget,
        **spec.options(),
    )
    write_packing(path, st, attrs)
    return st

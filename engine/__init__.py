"""Event-driven simulation of hard disks in a box.

Public API::

    from engine import make_state, read_state, write_state, run
    res = run(state, xi=1.0, until_mean_collisions=50)

``import engine`` changes nothing global: no environment variable is set.  The numba cache
of the kernels is chosen by :mod:`engine._numba` (a cache locator registered with numba
here, which answers only for the engine's own files), in a folder named by
:func:`source_hash`, so an edit to any kernel module recompiles everything that inlines it.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

__version__ = "0.1.0"

_HERE = Path(__file__).resolve().parent


def kernel_modules() -> list[str]:
    """The engine's kernel modules (a top-level numba import; a mention of numba in a
    docstring does not count), subpackages included, as paths relative to ``engine/``."""
    out = []
    for p in sorted(_HERE.rglob("*.py")):
        src = p.read_bytes()
        if b"\nfrom numba import" in src or b"\nimport numba" in src:
            out.append(p.relative_to(_HERE).as_posix())
    return out


def source_hash() -> str:
    """SHA-256 (first 12 hex digits) over the kernel modules (:func:`kernel_modules`), in
    path order, and engine/_numba.py (the cache locator)."""
    h = hashlib.sha256()
    for rel in kernel_modules() + ["_numba.py"]:
        h.update(rel.encode())
        h.update((_HERE / rel).read_bytes())
    return h.hexdigest()[:12]


from . import _numba  # noqa: E402

_numba.register()

from .errors import InputError  # noqa: E402
from .state import State, make_state, read_state, write_state  # noqa: E402


def run(*args, **kwargs):
    """See :func:`engine.simulate.run`."""
    from .simulate import run as _run

    return _run(*args, **kwargs)


__all__ = [
    "InputError",
    "State",
    "make_state",
    "read_state",
    "write_state",
    "run",
    "source_hash",
    "kernel_modules",
    "__version__",
]

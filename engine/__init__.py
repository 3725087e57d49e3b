"""Event-driven simulation of hard disks in a box.

Public API::

    from engine import make_state, read_state, write_state, run
    res = run(state, xi=1.0, until_mean_collisions=50)

Numba's on-disk cache keys a function on its own file only, so an edit to ``predict.py`` would
not recompile the loop that inlines it.  Before numba is imported we point ``NUMBA_CACHE_DIR``
at a folder named by a hash of every engine module that holds numba kernels, so an edit to
any of them gets a fresh cache (edits to pure-Python modules such as the scenes do not).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"

_HERE = Path(__file__).resolve().parent


def source_hash() -> str:
    """SHA-256 (first 12 hex digits) over the engine's kernel modules, in name order.

    A kernel module is one with a top-level numba import (a mere mention of numba in a
    docstring does not count); the hash also covers this file.
    """
    h = hashlib.sha256()
    for p in sorted(_HERE.glob("*.py")):
        src = p.read_bytes()
        if (b"\nfrom numba import" in src or b"\nimport numba" in src
                or p.name == "__init__.py"):
            h.update(p.name.encode())
            h.update(src)
    return h.hexdigest()[:12]


if "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = str(_HERE.parent / ".numba_cache" / source_hash())

from .errors import InputError  # noqa: E402
from .state import State, make_state, read_state, write_state  # noqa: E402


def run(*args, **kwargs):
    """See :func:`engine.simulate.run`."""
    from .simulate import run as _run
    return _run(*args, **kwargs)


__all__ = ["InputError", "State", "make_state", "read_state", "write_state", "run",
           "source_hash", "__version__"]

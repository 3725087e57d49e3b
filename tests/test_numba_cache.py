"""``import engine`` changes nothing global, and the engine's numba cache lands where
engine/_numba.py says: ``<project>/.numba_cache/<source hash>`` for a checkout,
``$NUMBA_CACHE_DIR/<source hash>`` when the user sets it (each in a fresh process)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import engine

PROJECT = Path(engine.__file__).resolve().parents[1]


def _python(code, env_extra=None, drop=("NUMBA_CACHE_DIR",)):
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.update(env_extra or {})
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=env,
        cwd=PROJECT,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_import_engine_leaves_the_environment_alone():
    got = _python(
        "import json, os; before = dict(os.environ); import engine, engine.cli; "
        "print(json.dumps([before == dict(os.environ), "
        "'NUMBA_CACHE_DIR' in os.environ]))"
    )
    assert got == [True, False]


def test_source_hash_covers_kernel_modules_in_subpackages():
    from engine import source_hash

    names = engine.kernel_modules()
    assert "loop.py" in names and "packing/fire.py" in names
    assert "state.py" not in names  # no numba import: editing it keeps the cache
    assert len(source_hash()) == 12


def test_checkout_caches_in_the_project_folder():
    got = _python(
        "import json, engine, engine.cells as c, engine._numba as N; "
        "print(json.dumps([N.cache_path_of(c.cell_of), engine.source_hash()]))"
    )
    path, h = got
    assert Path(path).parent == PROJECT / ".numba_cache" / h


def test_numba_cache_dir_overrides_and_a_first_compile_lands_there(tmp_path):
    got = _python(
        "import json, engine, engine.cells as c, engine._numba as N; "
        "c.cell_of(0.5, 0.5, 0.1, 0.1, 10, 10); "
        "print(json.dumps([N.cache_path_of(c.cell_of), engine.source_hash()]))",
        {"NUMBA_CACHE_DIR": str(tmp_path)},
    )
    path, h = got
    assert Path(path).parent == tmp_path / h
    files = {p.name.split("-")[0] for p in Path(path).iterdir()}
    assert "cells.cell_of" in files


def test_outside_a_checkout_the_user_cache(tmp_path):
    """An install without pyproject.toml above the package caches in $XDG_CACHE_HOME."""
    got = _python(
        "import json, engine, engine._numba as N; from pathlib import Path; "
        "N.PACKAGE = Path('/nonexistent/site-packages/engine'); "
        "print(json.dumps([str(N.cache_root()), engine.source_hash()]))",
        {"XDG_CACHE_HOME": str(tmp_path)},
    )
    assert Path(got[0]) == tmp_path / "hardisks" / got[1]


def test_functions_outside_the_engine_keep_numbas_own_cache(tmp_path):
    mod = tmp_path / "userkernel.py"
    mod.write_text("from numba import njit\n@njit(cache=True)\ndef f(x):\n    return x + 1\n")
    got = _python(
        f"import sys, json; sys.path.insert(0, {str(tmp_path)!r}); import engine, "
        "engine._numba as N, userkernel as u; print(json.dumps(["
        "N.cache_path_of(u.f)]))"
    )
    assert Path(got[0]) == tmp_path / "__pycache__"

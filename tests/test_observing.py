"""Observing a run: progress bars, and (see below) samples that never change the run."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

import engine.simulate as S

sys.path.insert(0, os.path.dirname(__file__))
from test_locality import gas as lattice_gas  # noqa: E402

from engine import run

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def gas(n=400, r=0.004, boundary="walls", seed=2):
    return lattice_gas(n, r, boundary, seed, shuffle=False, mix=False)


# ============================================================================ progress


def test_progress_off_writes_nothing(capfd):
    run(gas(), until_mean_collisions=5, progress=False)
    assert capfd.readouterr().err == ""


def test_progress_default_is_off_without_a_terminal(capfd):
    # pytest's captured stderr is not a terminal, as in a pipeline job
    assert not S._progress_default()
    run(gas(), until_mean_collisions=5)
    assert capfd.readouterr().err == ""


@pytest.mark.parametrize(
    "stop, unit",
    [
        (dict(until_mean_collisions=40), "coll/disk"),
        (dict(until_time=2.0), "t"),
        (dict(max_events=60_000), "events"),
    ],
)
def test_progress_bar_over_the_stop_rule(monkeypatch, capfd, stop, unit):
    monkeypatch.setattr(S, "CHUNK", 5000)
    res = run(gas(), progress=True, **stop)
    err = capfd.readouterr().err
    assert "100%" in err and unit in err and "coll/disk=" in err
    assert res.stop_reason in ("mean_collisions", "time", "max_events")


def test_tqdm_is_imported_only_when_progress_is_shown():
    code = (
        "import sys; sys.path.insert(0, 'tests'); from test_observing import gas; "
        "from engine import run; run(gas(), until_mean_collisions=2); "
        "print('tqdm' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "False"

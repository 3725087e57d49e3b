"""workflow/lib: the pipeline's value checks, sweep tables and job arguments, as Python.

* the sweep table reads both sweep forms, puts crater.point into a list sweep, drops repeated
  points and refuses a list sweep of another parameter and a value that does not set ``vary``;
* a crater point's folder names exactly the parameters off crater.params, and reads back;
* the value checks refuse what the engine would refuse (a projectile wider than the space
  above the bed, a gas denser than its start, a bad scene parameter), naming the config key;
* the gravity plan checks every point and names one settled bed per member;
* the job arguments: numbers written once (engine.filenames), the reports' options;
* inputs inside the project recorded relative to it.
"""

from __future__ import annotations

import copy
import sys

import pytest
import yaml
from conftest import ROOT

sys.path.insert(0, str(ROOT))

from engine.errors import InputError  # noqa: E402
from engine.filenames import num_text  # noqa: E402
from workflow.lib import args, checks, paths, sweeps  # noqa: E402

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_numbers_are_written_one_way():
    assert [num_text(v) for v in (25.0, 0.5, 1e-5, 3, 0.1 + 0.2)] == [
        "25",
        "0.5",
        "0.00001",
        "3",
        "0.30000000000000004",
    ]
    assert float(num_text(0.1 + 0.2)) == 0.1 + 0.2
    with pytest.raises(ValueError):
        num_text(float("inf"))


def test_crater_sweep_table_forms():
    c = copy.deepcopy(CONFIG["crater"])
    c["sweeps"] = {
        "mass_ratio": [5, 25, 100],  # 25 is the point's: once
        "bigger": {"vary": "radius_ratio", "values": [{"radius_ratio": 10, "n": 5000}, 3]},
    }
    table = sweeps.crater_sweep_table(c)
    mass = table["mass_ratio"]
    assert mass["file"] == "mass" and mass["vary"] == "mass_ratio"
    assert [p["mass_ratio"] for p in mass["points"]] == [5.0, 25.0, 100.0]
    big = table["bigger"]
    assert big["file"] == "bigger" and [p["radius_ratio"] for p in big["points"]] == [3.0, 10.0]
    assert big["points"][1]["n"] == 5000.0


@pytest.mark.parametrize(
    "sweep, text",
    [
        ({"v0": [1, 2]}, "a list sweeps one of"),
        ({"odd": {"vary": "xi", "values": [{"v0": 3}]}}, "does not set xi"),
    ],
)
def test_crater_sweep_table_refuses(sweep, text):
    c = dict(CONFIG["crater"], sweeps=sweep)
    with pytest.raises(InputError, match=text) as e:
        sweeps.crater_sweep_table(c)
    assert e.value.args[1].startswith("crater.sweeps.")


def test_crater_point_dir_reads_back():
    c = CONFIG["crater"]
    point = dict(c["params"], **c["point"], v0=12.5)
    rel = sweeps.crater_point_dir(c, point, 3)
    assert rel.startswith("crater/mass_ratio~25/radius_ratio~5/xi~0.5/")
    assert "v0~12.5" in rel and "members~3" in rel
    parts = rel.split("/")
    wildcards = {k: parts[i + 1].split("~")[1] for i, k in enumerate(sweeps.CRATER_PARAMS)}
    wildcards["extra"] = "/" + "/".join(parts[4:])
    back, members = sweeps.crater_point_of(c, wildcards)
    assert members == 3 and back == {k: float(v) for k, v in point.items()}
    # the paper's point has no extra part
    plain = sweeps.crater_point_dir(c, dict(c["params"], **c["point"]), c["members"])
    assert plain == "crater/mass_ratio~25/radius_ratio~5/xi~0.5"


def test_the_default_config_passes_every_check():
    assert checks.first_problem(CONFIG) is None


@pytest.mark.parametrize(
    "change, key, text",
    [
        (lambda c: c["crater"]["point"].update(radius_ratio=60), "crater.point.radius_ratio", ""),
        (lambda c: c["gas"]["params"].update(n=10**6, radius=0.01), "gas.params", "random seq"),
        (lambda c: c["energy_decay"].update(xi=[1.5]), "energy_decay.xi", "xi"),
    ],
)
def test_value_checks_refuse_what_a_job_would(change, key, text):
    config = copy.deepcopy(CONFIG)
    change(config)
    got = checks.first_problem(config)
    assert got is not None and got[0] == key and text in got[1], got


def test_gravity_plan(tmp_path):
    cfg = {"members": 2, "seed": 3, "energies": [1000, 100], "params": {"n": 200, "width": 40}}
    plan = sweeps.gravity_plan(cfg, str(tmp_path))
    assert plan["energies"] == [100.0, 1000.0] and plan["members"] == 2
    assert plan["radius_ratios"] == [4.0]
    assert len(plan["beds"]) == 2  # member k of every point on bed k
    assert plan["points"][(100.0, 4.0)]["beds"] == plan["points"][(1000.0, 4.0)]["beds"]
    assert all(b.startswith(str(tmp_path)) and "settled_n200_w40_seed" in b for b in plan["beds"])
    # independent beds: each energy its own seed and beds; the sizes at one energy share them
    ind = sweeps.gravity_plan(dict(cfg, independent_beds=True, radius_ratios=[2, 8]), str(tmp_path))
    assert len(ind["beds"]) == 4 and ind["radius_ratios"] == [2.0, 8.0]
    pts = ind["points"]
    assert pts[(100.0, 2.0)]["seed"] == 3 and pts[(1000.0, 2.0)]["seed"] == 4
    assert pts[(100.0, 2.0)]["beds"] == pts[(100.0, 8.0)]["beds"]
    assert not set(pts[(100.0, 2.0)]["beds"]) & set(pts[(1000.0, 2.0)]["beds"])
    with pytest.raises(InputError):
        sweeps.gravity_plan(dict(cfg, params={"n": 200, "width": 4}), str(tmp_path))
    # a point left out is not planned, and its beds only if another point needs them
    out = dict(cfg, independent_beds=True, radius_ratios=[2, 8])
    part = sweeps.gravity_plan(dict(out, leave_out=[{"energy": 100, "radius_ratio": 8}]), "b")
    assert sorted(part["points"]) == [(100.0, 2.0), (1000.0, 2.0), (1000.0, 8.0)]
    assert part["beds"] == sweeps.gravity_plan(out, "b")["beds"]
    with pytest.raises(InputError, match=r"leave_out: \(100, 4\) is not a point"):
        sweeps.gravity_plan(dict(out, leave_out=[{"energy": 100, "radius_ratio": 4}]), "b")


def test_job_arguments():
    assert args.scene_sets(b=[0.0, 0.05], n=10, tc=1e-6, name="x") == (
        "--set b=0,0.05 --set n=10 --set tc=0.000001 --set name=x"
    )
    assert args.member_range(4) == "0:4"
    cfg = {"worktime": {"quick": True, "seed": 7, "sizes": {"gas": {"members": 2}}}}
    assert args.worktime_args(cfg) == [
        "--quick",
        "--seed",
        "7",
        "--sizes",
        '{"gas": {"members": 2}}',
    ]
    assert args.stability_args({"reports": {"stability": {"quick": True}}}) == ["--quick"]
    assert args.stability_args({}) == []


def test_inputs_inside_the_project_are_relative(tmp_path):
    """Inputs inside the project are recorded relative to it (a moved or cloned project keeps
    its results), those outside it absolute; the same file either way."""
    below = paths.below
    inside = tmp_path / "project" / "engine" / "loop.py"
    inside.parent.mkdir(parents=True)
    inside.touch()
    outside = tmp_path / "site" / "engine.py"
    outside.parent.mkdir()
    outside.touch()
    root = tmp_path / "project"
    assert below(inside, root) == "engine/loop.py"
    assert (root / below(inside, root)).samefile(inside)
    assert below(outside, root) == str(outside.resolve())
    assert below(root / "engine" / ".." / "engine" / "loop.py", root) == "engine/loop.py"

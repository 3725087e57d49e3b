"""What the pipeline checks before it runs anything, and what a failed job leaves behind.

* a config value a job would refuse (a projectile that does not fit above the crater bed, a
  gas denser than its start can be made, a seed of 2**63) stops Snakemake when it reads the
  Snakefile: one line naming the key, exit status 2, no job and no output folder (dry runs);
* the scripts' log helper (workflow/scripts/logs.py) leaves an exception's traceback in the
  rule's log, and so does a real merge job on a truncated member file (one Snakemake run of
  the merge rule only);
* pyproject.toml's run-time dependencies (and the rules' conda environment) hold every
  third-party module that engine/ and workflow/scripts/ import: the README's first command
  installs with ``pip install -e .`` alone.
"""

from __future__ import annotations

import ast
import importlib.util
import re
import shutil
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml
from test_workflow import COPY, snakemake

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "workflow" / "scripts"
QUICK = yaml.safe_load((ROOT / "config" / "quick.yaml").read_text())


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A copy of the pipeline's files, with no results."""
    d = tmp_path_factory.mktemp("checks")
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, d / name, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.exists():
            shutil.copy2(src, d / name)
    return d


# ------------------------------------------------------------------ config checks at parse time


@pytest.mark.parametrize(
    "bad, key",
    [
        # the quick bed (n = 200) has r = 0.020: R/r = 40 is R = 0.8, far beyond R < 0.25
        (
            {"crater": {"params": {"n": 200}, "sweeps": {"radius_ratio": [40]}}},
            "crater.sweeps.radius_ratio",
        ),
        # phi = n π r² = 1.26 > 1
        ({"gas": {"params": {"n": 1000, "radius": 0.02}}}, "gas.params"),
        ({"gas": {"seed": 2**63}}, "gas.seed"),
    ],
    ids=["projectile_does_not_fit", "gas_phi_above_1", "seed_2_63"],
)
def test_bad_value_stops_before_any_job(project, tmp_path, bad, key):
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(bad))
    p = snakemake(project, "-n", extra_config=[f], check=False, timeout=120)
    text = p.stdout + p.stderr
    assert p.returncode == 2, text
    lines = [ln for ln in p.stderr.splitlines() if "config error" in ln]
    assert len(lines) == 1 and lines[0].startswith(f"config error: {key}: "), text
    assert "Traceback" not in text and "Job stats" not in text, text
    assert not (project / QUICK["outdir"]).exists()


# ------------------------------------------------------------------ logs of the scripts


def _logs_module():
    spec = importlib.util.spec_from_file_location("logs", SCRIPTS / "logs.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_log_keeps_the_traceback(tmp_path):
    logged = _logs_module().logged
    log = tmp_path / "job.log"
    stdout, stderr = sys.stdout, sys.stderr
    with pytest.raises(ValueError, match="boom"), logged(SimpleNamespace(log=[str(log)])):
        print("before the failure")
        raise ValueError("boom")
    assert (sys.stdout, sys.stderr) == (stdout, stderr)
    text = log.read_text()
    assert "before the failure" in text
    assert "Traceback" in text and "ValueError: boom" in text


def test_every_script_uses_the_log_helper():
    for path in sorted(SCRIPTS.glob("*.py")):
        if path.stem in ("logs", "plotting", "engine_report"):  # helpers, imported by scripts
            continue
        assert "with logged(snakemake):" in path.read_text(), path.name


def _crater_member_files(sweep):
    """The point files of one crater sweep of the quick config (common.smk's names; each
    holds every member of its point, engine.scenes.batch)."""
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["crater"]
    point = dict(base["point"], **QUICK["crater"].get("point", {}))
    values = sorted({float(v) for v in QUICK["crater"]["sweeps"][sweep]} | {float(point[sweep])})

    def num(v):
        return str(int(v)) if float(v).is_integer() else repr(float(v))

    files = []
    for v in values:
        q = {k: num(x) for k, x in dict(point, **{sweep: v}).items()}
        rel = (
            f"crater/mass_ratio~{q['mass_ratio']}/radius_ratio~{q['radius_ratio']}"
            f"/xi~{q['xi']}/members.nc"
        )
        files.append((rel, q, QUICK["crater"]["members"]))
    return files


def test_failed_merge_leaves_its_traceback_in_the_log(project):
    import numpy as np
    import xarray as xr

    out = project / QUICK["outdir"]
    files = _crater_member_files("mass_ratio")
    try:
        for rel, q, m in files:
            path = out / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            attrs = {k: float(v) for k, v in q.items()}
            xr.Dataset(
                {"crater_size": (("member",), np.full(m, 0.1))},
                coords={"member": np.arange(m)},
                attrs=dict(attrs, member_attributes=""),
            ).to_netcdf(path)
        broken = out / files[len(files) // 2][0]
        broken.write_bytes(broken.read_bytes()[: broken.stat().st_size // 2])  # truncated
        target = f"{QUICK['outdir']}/crater/mass_sweep.nc"
        # the merge rule only: the member files are its inputs as they are
        p = snakemake(
            project,
            "--cores",
            "1",
            target,
            "--allowed-rules",
            "merge_crater_sweep",
            check=False,
            timeout=300,
        )
        assert p.returncode != 0, p.stdout + p.stderr
        assert not (project / target).exists()
        log_file = out / "logs" / "crater" / "merge_mass.log"
        assert log_file.exists(), p.stdout + p.stderr
        log = log_file.read_text()
        assert "Traceback" in log, log
        assert re.search(r"^[\w.]*(Error|Exception): ", log, re.MULTILINE), log  # its last line
        assert str(broken.relative_to(project)) in log, log
    finally:
        shutil.rmtree(out, ignore_errors=True)


# ------------------------------------------------------------------ run-time dependencies

#: import name -> distribution, where they differ and the distribution may not be installed
DISTRIBUTION = {"PIL": "pillow", "yaml": "pyyaml", "netCDF4": "netCDF4", "sklearn": "scikit-learn"}
#: distribution -> the conda package of workflow/envs/hardisks.yaml, where they differ
CONDA = {"matplotlib": "matplotlib-base"}


def _norm(name):
    return re.sub(r"[-_.]+", "-", name).lower()


def _third_party_imports():
    """{top-level module: first file importing it} over engine/ and workflow/scripts/."""
    local = {"engine"} | {p.stem for p in SCRIPTS.glob("*.py")}
    found = {}
    for path in sorted([*(ROOT / "engine").rglob("*.py"), *SCRIPTS.glob("*.py")]):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top not in local | {"__future__"}:
                    found.setdefault(top, path.relative_to(ROOT))
    return found


def _distributions(module):
    dists = {_norm(d) for d in packages_distributions().get(module, [])}
    return dists | {_norm(DISTRIBUTION.get(module, module))}


def test_run_time_dependencies_cover_every_import():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    deps = {
        _norm(re.match(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)", d).group(1))
        for d in project["dependencies"]
    }
    env = yaml.safe_load((ROOT / "workflow" / "envs" / "hardisks.yaml").read_text())
    conda = {_norm(d.split()[0]) for d in env["dependencies"] if isinstance(d, str)}
    imports = _third_party_imports()
    assert {"numpy", "scipy", "xarray"} <= set(imports)  # the scan sees the engine's imports
    for module, where in sorted(imports.items()):
        dists = _distributions(module)
        assert dists & deps, f"{module} (imported by {where}) is not in pyproject's dependencies"
        assert {_norm(CONDA.get(d, d)) for d in dists} & conda, (
            f"{module} (imported by {where}) is not in workflow/envs/hardisks.yaml"
        )


# ------------------------------------------------------------------ README and CI


def _section(text, title):
    return text.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


FIRST_COMMAND = (
    "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && snakemake --cores 2"
)


def test_readme_says_how_to_recover_after_a_hard_kill():
    pipeline = _section((ROOT / "README.md").read_text(), "The pipeline")
    assert "snakemake --unlock" in pipeline
    assert "snakemake --cores 2 --rerun-incomplete" in pipeline
    assert "status 2" in pipeline


def test_ci_runs_the_readme_first_command_without_the_test_extra():
    readme = (ROOT / "README.md").read_text()
    assert FIRST_COMMAND in _section(readme, "Two commands").splitlines()
    ci = (ROOT / ".ci" / "run").read_text()
    # .ci/run takes the command from the README, in its own new virtual environment
    assert "README.md" in ci and ".venv-run" in ci and "--configfile config/quick.yaml" in ci
    assert ci.startswith("#!/usr/bin/env bash") and "set -euo pipefail" in ci

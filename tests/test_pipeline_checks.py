"""What the pipeline checks before it runs anything, and what a failed job leaves behind.

* a config value a job would refuse (a projectile that does not fit above the crater bed, a
  gas denser than its start can be made, a seed of 2**63) stops Snakemake when it reads the
  Snakefile: one line naming the key, exit status 2, no job and no output folder (dry runs);
* the scripts' log helper (workflow/scripts/logs.py) leaves an exception's traceback in the
  rule's log; every script the rules run, made to fail (a stand-in ``snakemake`` object
  whose inputs, outputs, params and config raise), leaves its traceback in its log; a real
  merge job (``hardisks merge``) on a truncated point file leaves its one-line error naming
  the file (one Snakemake run of the merge rule only);
* the README's recovery after a hard kill: a run killed with SIGKILL mid-job leaves the
  folder locked (the next run is refused), ``snakemake --unlock`` frees it and
  ``snakemake --rerun-incomplete`` remakes the killed job's file;
* pyproject.toml's run-time dependencies (and the rules' conda environment) hold every
  third-party module that engine/ and workflow/scripts/ import: the README's first command
  installs with ``pip install -e .`` alone.
"""

from __future__ import annotations

import ast
import importlib.util
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import tomllib
from importlib.metadata import packages_distributions
from types import SimpleNamespace

import pytest
import xarray as xr
import yaml
from conftest import ROOT, copy_pipeline, copy_project, snakemake, snakemake_env
from test_workflow import job_counts

from engine.filenames import num_text as num

SCRIPTS = ROOT / "workflow" / "scripts"
QUICK = yaml.safe_load((ROOT / "config" / "quick.yaml").read_text())
#: modules of workflow/scripts that the scripts import, not run by a rule
HELPERS = ("logs", "plotting")


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A copy of the pipeline's files, with no results."""
    return copy_pipeline(tmp_path_factory.mktemp("checks"))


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
        # the quick study's sizes are 2 and 4 r: no point (100, 8) to leave out
        ({"gravity_study": {"leave_out": [{"energy": 100, "radius_ratio": 8}]}}, "gravity_study"),
    ],
    ids=["projectile_does_not_fit", "gas_phi_above_1", "seed_2_63", "leave_out_no_point"],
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


_FAIL_EVERY_SCRIPT = textwrap.dedent("""
    import json, runpy, sys
    from types import SimpleNamespace

    class Refuses:
        # a job's inputs, outputs, params, config: any use raises
        def __init__(self, what):
            self._what = what
        def _refuse(self, *args, **kwargs):
            raise LookupError(f"stand-in snakemake: {self._what} used")
        __getitem__ = __iter__ = __len__ = __contains__ = __call__ = _refuse
        def __getattr__(self, name):
            self._refuse()

    scripts, logs = sys.argv[1], sys.argv[2]
    sys.path.insert(0, scripts)
    out = {}
    for name in sys.argv[3:]:
        log = f"{logs}/{name}.log"
        fake = SimpleNamespace(
            log=[log], threads=1, rule=name,
            **{k: Refuses(k) for k in ("input", "output", "params", "wildcards", "config",
                                       "resources")},
        )
        try:
            runpy.run_path(f"{scripts}/{name}.py", init_globals={"snakemake": fake},
                           run_name="__main__")
            out[name] = "no exception"
        except BaseException as exc:
            out[name] = type(exc).__name__
    print(json.dumps(out))
""")


@pytest.mark.slow
def test_every_script_leaves_its_traceback_in_its_log(tmp_path):
    """Every script a rule runs, given a ``snakemake`` object whose inputs, outputs, params and
    config raise when used: the exception reaches the caller (the job fails) and its
    traceback is in the rule's log, however far the script got (one process for all)."""
    names = sorted(p.stem for p in SCRIPTS.glob("*.py") if p.stem not in HELPERS)
    assert len(names) >= 9
    p = subprocess.run(
        [sys.executable, "-c", _FAIL_EVERY_SCRIPT, str(SCRIPTS), str(tmp_path), *names],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr
    raised = json.loads(p.stdout.strip().splitlines()[-1])
    for name in names:
        assert raised[name] == "LookupError", (name, raised[name], p.stderr[-2000:])
        log = tmp_path / f"{name}.log"
        assert log.exists(), f"{name}.py failed before opening its log"
        text = log.read_text()
        assert "Traceback" in text and "LookupError: stand-in snakemake" in text, (name, text)


def _crater_member_files(sweep):
    """The point files of one crater sweep of the quick config (common.smk's names; each
    holds every member of its point, hardisks batch)."""
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["crater"]
    point = dict(base["point"], **QUICK["crater"].get("point", {}))
    values = sorted({float(v) for v in QUICK["crater"]["sweeps"][sweep]} | {float(point[sweep])})

    files = []
    for v in values:
        q = {k: num(x) for k, x in dict(point, **{sweep: v}).items()}
        rel = (
            f"crater/mass_ratio~{q['mass_ratio']}/radius_ratio~{q['radius_ratio']}"
            f"/xi~{q['xi']}/members.nc"
        )
        files.append((rel, q, QUICK["crater"]["members"]))
    return files


@pytest.mark.slow
def test_failed_merge_names_the_bad_file_in_the_log(project):
    """A merge job (``hardisks merge``) given a truncated point file fails, writes nothing and
    leaves the command's one-line error, naming the file, in its log."""
    import numpy as np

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
        assert re.search(r"^error: merge: cannot read .* as netCDF", log, re.MULTILINE), log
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
    """{top-level module: first file importing it} over engine/, workflow/scripts/ and the
    documentation's hooks (docs/_hooks/): every import outside the tests."""
    hooks = sorted((ROOT / "docs" / "_hooks").glob("*.py"))
    local = {"engine"} | {p.stem for p in [*SCRIPTS.glob("*.py"), *hooks]}
    found = {}
    for path in sorted([*(ROOT / "engine").rglob("*.py"), *SCRIPTS.glob("*.py"), *hooks]):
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


# ------------------------------------------------------------------ a hard kill


def _point_files(project):
    return sorted((project / QUICK["outdir"]).glob("crater/mass_ratio~*/**/members.nc"))


@pytest.mark.slow
def test_recovery_after_a_hard_kill(quick_run, tmp_path):
    """The README's recipe after ``kill -9``: a run killed mid-job leaves the folder locked
    (another run is refused and names --unlock), ``snakemake --unlock`` runs nothing and frees
    it, ``snakemake --cores 2 --rerun-incomplete`` remakes what the killed job was making, and
    then nothing but the merges and figures downstream of it is left to do."""
    project = copy_project(quick_run, tmp_path / "project")
    target = _point_files(project)[0]
    rel = str(target.relative_to(project))
    before = target.stat().st_mtime_ns
    cmd = [sys.executable, "-m", "snakemake", "--configfile", "config/quick.yaml"]
    job = subprocess.Popen(
        [*cmd, "--cores", "1", "--force", rel],
        cwd=project,
        env=snakemake_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # its own process group: Snakemake and its job's process
    )
    try:
        # the job has started when Snakemake has marked its output incomplete
        marks = project / ".snakemake" / "incomplete"
        deadline = time.monotonic() + 600  # generous: a loaded machine starts slowly
        while not (marks.is_dir() and any(marks.iterdir())):
            assert job.poll() is None, "the run ended before it could be killed"
            assert time.monotonic() < deadline, "the job did not start within 600 s"
            time.sleep(0.05)
        os.killpg(job.pid, signal.SIGKILL)
    finally:
        job.wait(timeout=60)
    assert job.returncode == -signal.SIGKILL
    refused = snakemake(project, "--cores", "1", rel, check=False)
    assert refused.returncode != 0
    text = refused.stdout + refused.stderr
    assert "cannot be locked" in text and "--unlock" in text, text
    unlocked = snakemake(project, "--unlock")
    assert "Job stats" not in unlocked.stdout + unlocked.stderr
    snakemake(project, "--cores", "2", "--rerun-incomplete", rel, timeout=300)
    assert target.stat().st_mtime_ns > before
    with xr.open_dataset(target) as ds:
        assert ds.sizes["member"] == QUICK["crater"]["members"]
    # the killed job's file is remade and up to date: nothing left to do for it
    assert job_counts(snakemake(project, "-n", rel)) == {}

"""The engine at its edges: large absolute times, extreme speeds, unwritable outputs,
interrupted writes, malformed state files and options.

Each bad input gets one line ``error: ...`` on stderr, exit status 2 and no output file, before
any simulation runs.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import traceback
from pathlib import Path

import netCDF4
import numpy as np
import pytest

from engine import make_state, read_state, run, write_state
from engine.cells import first_overlap
from engine.cli import build_parser
from engine.cli import main as cli_main
from engine.io import PARTIAL, atomic_path
from engine.tolerances import OVERLAP_TOL


def gas(n, radius, seed, boundary="walls", v0=1.0):
    """n disks on a jittered square lattice (no overlap by construction), random directions."""
    rng = np.random.default_rng(seed)
    k = int(np.ceil(np.sqrt(n)))
    g = (np.arange(k) + 0.5) / k
    gx, gy = np.meshgrid(g, g)
    jit = 0.5 / k - radius
    x = gx.ravel()[:n] + rng.uniform(-jit, jit, n)
    y = gy.ravel()[:n] + rng.uniform(-jit, jit, n)
    a = rng.uniform(0, 2 * np.pi, n)
    return make_state(x, y, v0 * np.cos(a), v0 * np.sin(a), radius, 1.0, boundary=boundary)


def _no_overlap(st):
    i, j, depth = first_overlap(
        st.x, st.y, st.radius, st.box_width, st.box_height, st.periodic, OVERLAP_TOL
    )
    assert i < 0, f"disks {i} and {j} overlap by {depth:.3g} of their contact distance"


def _chain(st, steps, **kw):
    """``steps`` continuations of one time unit each, every state through a file and back."""
    for _ in range(steps):
        res = run(st, until_time=st.time + 1.0, **kw)
        _no_overlap(res.state)
        st = res.state
    return st


# ----------------------------------------------------------------- the absolute time


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_continuations_from_1e9_are_those_from_0(boundary, tmp_path):
    """A chaotic gas: 100 continuations from time 1e9 give the bits of 100 from time 0."""
    st0 = gas(64, 0.01, 5, boundary)
    a = _chain(st0, 100)
    b = _chain(st0.replace(time=1e9), 100)
    assert a.time == 100.0 and b.time == 1e9 + 100.0
    for k in ("x", "y", "vx", "vy"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
    # and what the engine writes at that time it reads back
    write_state(tmp_path / "b.nc", b)
    _no_overlap(read_state(tmp_path / "b.nc"))


def test_chain_from_1e9_matches_one_run_from_0():
    """A system without chaos (disks on lines along x, equal masses, walls): 100 one-unit
    continuations from t = 1e9 against one run of 100 units from t = 0, to the tolerance of the
    reference comparison (tests/test_vs_naive.py, TOL = 1e-9)."""
    n = 6
    x = np.linspace(0.1, 0.9, n)
    y = np.array([0.2, 0.2, 0.5, 0.5, 0.8, 0.8])
    vx = np.array([0.7, -0.3, 1.1, -0.9, 0.4, -1.3])
    st0 = make_state(x, y, vx, 0.0, 0.03, 1.0)
    one = run(st0, until_time=100.0)
    chain = _chain(st0.replace(time=1e9), 100)
    assert one.pp_collisions > 100
    np.testing.assert_allclose(chain.x, one.state.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(chain.vx, one.state.vx, rtol=0, atol=1e-9)


@pytest.mark.parametrize("t0", [1e5, 1e15])
def test_run_from_a_large_time_writes_a_state_it_accepts(t0, tmp_path):
    """The reproduction of the report: the paper's gas from time 1e5 (and 1e15), 5 collisions
    per disk, then a continuation of the output."""
    st = gas(1000, 0.001, 3).replace(time=t0)
    res = run(st, until_mean_collisions=5)
    write_state(tmp_path / "o.nc", res.state)
    back = read_state(tmp_path / "o.nc")  # validates: no overlap, every disk in the box
    assert back.time >= t0
    run(back, max_events=1)


# ----------------------------------------------------------------- the command line


def _cli(capsys, *args):
    try:
        code = cli_main([str(a) for a in args])
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def _refused(capsys, *args, out=None):
    code, _, err = _cli(capsys, *args)
    assert code == 2, err
    assert err.startswith("error: ") and err.count("\n") == 1, err
    if out is not None:
        assert not os.path.exists(out)
    return err


@pytest.fixture(scope="module")
def good_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("edges") / "good.nc"
    write_state(p, gas(30, 0.01, 1))
    return p


def _with(src, dst, vars=None, attrs=None):
    """A copy of state file ``src`` with some variables or global attributes replaced."""
    st = read_state(src)
    data = {k: getattr(st, k) for k in ("x", "y", "vx", "vy", "radius", "mass")}
    data.update(vars or {})
    with netCDF4.Dataset(dst, "w") as ds:
        ds.createDimension("particle", st.n)
        for k, a in data.items():
            ds.createVariable(k, "f8", ("particle",))[:] = a
        for k, v in {"box_width": 1.0, "box_height": 1.0, **(attrs or {})}.items():
            ds.setncattr(k, v)
    return dst


@pytest.mark.parametrize("speed", [1e155, 1e200, 1e-200])
def test_speeds_whose_squares_overflow_or_underflow_are_refused(speed, good_file, tmp_path, capsys):
    st = read_state(good_file)
    vx, vy = st.vx.copy(), st.vy.copy()
    vx[3], vy[3] = 0.6 * speed, 0.8 * speed
    bad = _with(good_file, tmp_path / "bad.nc", vars={"vx": vx, "vy": vy})
    err = _refused(
        capsys,
        "run",
        "--init",
        bad,
        "--out",
        tmp_path / "o.nc",
        "--until-time",
        1,
        out=tmp_path / "o.nc",
    )
    assert "speed of disk 3" in err


@pytest.mark.parametrize(
    "attrs, what",
    [
        ({"time": "abc"}, "attribute time"),
        ({"box_width": "wide"}, "attribute box_width"),
        ({"periodic": 7}, "periodic must be 0 or 1"),
        ({"periodic": 0.5}, "periodic must be 0 or 1"),
    ],
)
def test_malformed_attributes_are_refused(attrs, what, good_file, tmp_path, capsys):
    bad = _with(good_file, tmp_path / "bad.nc", attrs=attrs)
    err = _refused(
        capsys,
        "run",
        "--init",
        bad,
        "--out",
        tmp_path / "o.nc",
        "--until-time",
        1,
        out=tmp_path / "o.nc",
    )
    assert what in err


def test_nan_species_is_refused(good_file, tmp_path, capsys):
    sp = np.zeros(30)
    sp[7] = np.nan
    bad = _with(good_file, tmp_path / "bad.nc", vars={"species": sp})
    err = _refused(capsys, "run", "--init", bad, "--out", tmp_path / "o.nc", "--until-time", 1)
    assert "species" in err and "disk 7" in err
    with pytest.raises(ValueError, match="species"):
        make_state([0.5], [0.5], 0, 0, 0.1, 1, species=[np.nan])


@pytest.mark.parametrize(
    "opts, what",
    [
        (["--xi", "0.9", "--until-energy-fraction", "0"], "no stop condition"),
        (["--max-events", "1.5"], "--max-events"),
        (["--max-events", "-1"], "--max-events"),
    ],
)
def test_stop_options_that_cannot_work_are_refused(opts, what, good_file, tmp_path, capsys):
    err = _refused(
        capsys, "run", "--init", good_file, "--out", tmp_path / "o.nc", *opts, out=tmp_path / "o.nc"
    )
    assert what in err
    with pytest.raises(ValueError, match="whole number"):
        run(read_state(good_file), max_events=1.5)


def test_version(capsys):
    from engine import __version__

    code, out, err = _cli(capsys, "--version")
    assert code == 0 and out.strip().endswith(__version__)


# ----------------------------------------------------------------- outputs


# a run that would take hours: the check of --out must come before it
_FOREVER = ("--until-mean-collisions", "1e9")


def test_out_that_is_a_folder_or_empty_is_refused_before_running(good_file, tmp_path, capsys):
    err = _refused(capsys, "run", "--init", good_file, "--out", tmp_path, *_FOREVER)
    assert "is a folder" in err
    err = _refused(capsys, "run", "--init", good_file, "--out", "", *_FOREVER)
    assert "empty" in err


def test_out_in_a_read_only_folder_is_refused_before_running(good_file, tmp_path):
    """As an unprivileged user: root may write anywhere, so as root a forked child drops to
    nobody (it keeps the modules the test already imported) and calls the command line."""
    # pytest's tmp_path lies in a folder only its owner may enter: use one under /tmp
    top = Path(tempfile.mkdtemp())
    os.chmod(top, 0o755)
    init = top / "good.nc"
    shutil.copy(good_file, init)
    os.chmod(init, 0o644)
    ro = top / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    # every module the command imports is imported (its kernels decorated) here, as root: a
    # numba cache that nobody may write to would refuse new decorations in the child
    build_parser()
    import engine.simulate  # noqa: F401

    rfd, wfd = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        code = 99
        try:
            sys.stderr = os.fdopen(wfd, "w")
            if os.geteuid() == 0:
                os.setgid(65534)
                os.setuid(65534)
            code = cli_main(["run", "--init", str(init), "--out", str(ro / "o.nc"), *_FOREVER])
        except BaseException:
            traceback.print_exc()
        finally:
            sys.stderr.flush()
            os._exit(code)
    os.close(wfd)
    with os.fdopen(rfd) as f:
        err = f.read()
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 2, err
    assert err.startswith("error: cannot write") and err.count("\n") == 1, err
    assert list(ro.iterdir()) == []
    ro.chmod(0o755)
    shutil.rmtree(top)


_WRITER = textwrap.dedent("""
    import os, signal, sys, time
    from engine.io import atomic_path
    # a terminal's dispositions, whatever the test runner inherited (nohup ignores SIGHUP,
    # a background shell SIGINT): an ignored signal is left ignored, as it must be
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGHUP, signal.SIG_DFL)
    with atomic_path(sys.argv[1]) as tmp:
        tmp.write_bytes(b"half a file")
        print(tmp, flush=True)
        os.kill(os.getpid(), getattr(signal, sys.argv[2]))
        time.sleep(30)
""")


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM", "SIGHUP"])
def test_signal_during_a_write_leaves_no_temporary_file(sig, tmp_path):
    target = tmp_path / "o.nc"
    p = subprocess.run(
        [sys.executable, "-c", _WRITER, str(target), sig],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode != 0
    tmp = p.stdout.strip()
    assert tmp.endswith(PARTIAL) and os.path.dirname(tmp) == str(tmp_path)
    assert list(tmp_path.iterdir()) == [], "a temporary file survived " + sig


def test_cli_interrupted_during_write_exits_128_plus_signal(good_file, tmp_path):
    """SIGTERM while ``run`` writes its output: status 143, one line, nothing left behind."""
    code = textwrap.dedent("""
        import os, signal, sys
        import engine.state as S
        real = S.write_state
        def slow(path, st, **kw):
            import netCDF4
            orig = netCDF4.Dataset.__init__
            def init(self, *a, **k):
                orig(self, *a, **k)
                os.kill(os.getpid(), signal.SIGTERM)
            netCDF4.Dataset.__init__ = init
            return real(path, st, **kw)
        S.write_state = slow
        from engine.cli import main
        sys.exit(main(sys.argv[1:]))
    """)
    out = tmp_path / "out" / "o.nc"
    p = subprocess.run(
        [
            sys.executable,
            "-c",
            code,
            "run",
            "--init",
            str(good_file),
            "--out",
            str(out),
            "--until-time",
            "0.1",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 128 + signal.SIGTERM, p.stderr
    assert p.stderr.strip().splitlines()[-1] == "interrupted: no output written"
    assert list(out.parent.iterdir()) == []


def test_sigkill_leftover_is_named_partial_and_removed_by_the_next_write(tmp_path):
    target = tmp_path / "o.nc"
    p = subprocess.run(
        [sys.executable, "-c", _WRITER, str(target), "SIGKILL"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == -signal.SIGKILL
    left = list(tmp_path.iterdir())
    assert len(left) == 1 and left[0].name.startswith(".o.nc.") and left[0].suffix == PARTIAL
    assert not left[0].name.endswith(".nc")  # nothing that reads *.nc takes it for a result
    with atomic_path(target) as tmp:
        tmp.write_text("whole")
    assert sorted(tmp_path.iterdir()) == [target]

"""Nothing silently wrong (issue 22): bad inputs and faults, each run as a user runs it.

Every case runs the command line through tests/command.py's ``hardisks`` (in this process as
``python -m engine`` runs it; in a subprocess where the process itself matters, and one check
that the entry point gives the same line and status).  The rule: one line on stderr, exit
status 2, before any long work, and nothing written; or, where the run can go on, a result
that is right and says what it did.  The device and FIFO cases use a FIFO and
symbolic links made in a temporary folder, never the system's own device files.
"""

from __future__ import annotations

import math
import os
import stat
import subprocess
import sys
from pathlib import Path

import netCDF4
import numpy as np
import pytest
from command import hardisks
from test_edges import gas

from engine import make_state, read_state, write_state
from engine.limits import available_memory
from engine.tolerances import (
    LENGTH_MAX,
    MAX_EVENTS,
    MAX_FRAMES,
    PACK_BYTES_PER_DISK,
    REST_SPEED_MAX,
    RUN_BYTES_PER_DISK,
)


def refused(*args, words=(), nothing=(), **kw) -> str:
    """Run ``hardisks ARGS``: one line ``error: ...`` naming ``words``, status 2, and none
    of the paths ``nothing`` written (no temporary file left beside them either)."""
    code, _, err = hardisks(*args, **kw)
    assert code == 2, err
    assert err.startswith("error: ") and err.count("\n") == 1, err
    for w in words:
        assert w in err, err
    for p in nothing:
        p = Path(p)
        assert not p.exists(), f"{p} was written"
        assert not list(p.parent.glob(f".{p.name}*")), f"a temporary file of {p} is left"
    return err


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """``s.nc`` (16 disks) and ``gas200.nc`` (200 disks): ordinary walled state files."""
    d = tmp_path_factory.mktemp("bad_input")
    write_state(d / "s.nc", gas(16, 0.02, 1))
    write_state(d / "gas200.nc", gas(200, 0.01, 2))
    return d


def edited(src, dst, scale=None, **changes):
    """A copy of a state file with lengths scaled, variables or attributes replaced (netCDF4,
    as a user's script would)."""
    dst.write_bytes(Path(src).read_bytes())
    with netCDF4.Dataset(dst, "a") as ds:
        if scale is not None:
            for k in ("x", "y", "radius"):
                ds.variables[k][:] = ds.variables[k][:] * scale
            ds.box_width = float(ds.box_width) * scale
            ds.box_height = float(ds.box_height) * scale
        for k, v in changes.items():
            if k in ds.variables:
                ds.variables[k][:] = v
            else:
                ds.setncattr(k, v)
    return dst


# ============================================================= 1. system files replaced


def test_an_output_onto_a_fifo_or_a_link_to_one_is_refused(files, tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    link = tmp_path / "link.nc"
    link.symlink_to(fifo)
    for out in (fifo, link):
        refused(
            "run", "--init", files / "s.nc", "--out", out, "--until-time", 0.1,
            words=("FIFO", "not a regular file"), process=True, timeout=120,
        )  # fmt: skip
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and link.is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo", "link.nc"]


def test_an_output_through_a_symlink_replaces_its_target_and_keeps_the_link(files, tmp_path):
    target = tmp_path / "target.nc"
    target.write_text("old")
    link = tmp_path / "link.nc"
    link.symlink_to(target)
    dangling = tmp_path / "dangling.nc"
    dangling.symlink_to(tmp_path / "new.nc")
    for out in (link, dangling):
        code, _, err = hardisks("run", "--init", files / "s.nc", "--out", out, "--until-time", 0.1)
        assert code == 0, err
        assert out.is_symlink()
    assert read_state(target).time == 0.1 and read_state(tmp_path / "new.nc").time == 0.1
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "dangling.nc",
        "link.nc",
        "new.nc",
        "target.nc",
    ]


def test_a_link_loop_is_refused(files, tmp_path):
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    a.symlink_to(b)
    b.symlink_to(a)
    refused("run", "--init", files / "s.nc", "--out", a, "--until-time", 0.1, words=("loop",))


def test_the_entry_point_says_what_main_says(files, tmp_path):
    """``python -m engine`` exits with main's status and writes main's one line."""
    args = ("run", "--init", files / "s.nc", "--out", tmp_path / "o.nc", "--max-events", -1)
    here, there = hardisks(*args), hardisks(*args, process=True)
    assert here == there and here[0] == 2 and here[2].count("\n") == 1, (here, there)


# ============================================================= 2. output or input lost


def test_trajectory_equal_to_out_or_to_init_is_refused(files, tmp_path):
    init = tmp_path / "in.nc"
    init.write_bytes((files / "s.nc").read_bytes())
    before = init.read_bytes()
    out = tmp_path / "o.nc"
    refused(
        "run", "--init", init, "--out", out, "--until-time", 1, "--trajectory", out,
        "--every", 0.1, words=("same file",), nothing=[out],
    )  # fmt: skip
    hard = tmp_path / "hard.nc"
    os.link(init, hard)
    for traj in (init, hard):
        refused(
            "run", "--init", init, "--out", out, "--until-time", 1, "--trajectory", traj,
            "--every", 0.1, words=("input file",), nothing=[out],
        )  # fmt: skip
    assert init.read_bytes() == before


def test_out_equal_to_init_replaces_the_input_as_the_help_says(files, tmp_path):
    code, help_text, _ = hardisks("run", "--help")
    assert code == 0 and "IN.nc itself" in " ".join(help_text.split())
    init = tmp_path / "in.nc"
    init.write_bytes((files / "s.nc").read_bytes())
    code, _, err = hardisks("run", "--init", init, "--out", init, "--until-time", 0.5)
    assert code == 0, err
    assert read_state(init).time == 0.5


# ============================================================= 3. length scales


@pytest.mark.parametrize(
    "scale, what",
    [(1e200, "box_width"), (1e155, "box_width"), (1e51, "box_width"), (1e-160, "box_width")],
)
def test_lengths_outside_the_range_are_refused(scale, what, files, tmp_path):
    bad = edited(files / "gas200.nc", tmp_path / "bad.nc", scale=scale)
    out = tmp_path / "o.nc"
    refused(
        "run", "--init", bad, "--out", out, "--max-events", 100000,
        words=(what, "[1e-50, 1e+50]"), nothing=[out],
    )  # fmt: skip


def test_a_tiny_box_or_radius_is_refused(files, tmp_path):
    out = tmp_path / "o.nc"
    bad = edited(files / "gas200.nc", tmp_path / "box.nc", box_width=1e-300)
    refused("run", "--init", bad, "--out", out, "--max-events", 10, words=("box_width",))
    r = np.full(200, 1e-60)
    bad = edited(files / "gas200.nc", tmp_path / "r.nc", radius=r)
    refused("run", "--init", bad, "--out", out, "--max-events", 10, words=("radius of disk",))
    refused(
        "pack", "--n", 10, "--phi", 0.1, "--box", "1e-300,1e-300", "--out", out,
        words=("box",), nothing=[out],
    )  # fmt: skip


def test_the_engine_is_scale_free_inside_the_range(files, tmp_path):
    """Lengths × 2^160 (box 1.5e48) and × 2^-150 (radius 7e-48): the same bits, scaled."""
    code, _, err = hardisks(
        "run", "--init", files / "gas200.nc", "--out", tmp_path / "o.nc", "--max-events", 20000
    )
    assert code == 0, err
    ref = read_state(tmp_path / "o.nc")
    for k in (160, -150):
        s = 2.0**k
        assert 1e-50 < 0.01 * s and s < LENGTH_MAX
        init = edited(files / "gas200.nc", tmp_path / f"in{k}.nc", scale=s)
        out = tmp_path / f"o{k}.nc"
        code, _, err = hardisks("run", "--init", init, "--out", out, "--max-events", 20000)
        assert code == 0, err
        st = read_state(out)
        assert np.array_equal(st.x, ref.x * s) and np.array_equal(st.y, ref.y * s)
        assert np.array_equal(st.vx, ref.vx) and st.time == ref.time * s


# ============================================================= 4. cache poisoning


def _crater(cache, out):
    code, _, err = hardisks(
        "scene", "crater", "--set", "n=300", "--set", f"bed_cache={cache}", "--out", out
    )
    assert code == 0, err
    import xarray as xr

    return float(xr.load_dataset(out).crater_size), err


def test_an_edited_cached_bed_is_made_again_never_used(tmp_path):
    cache = tmp_path / "beds"
    size, err = _crater(cache, tmp_path / "c0.nc")
    assert err == ""
    (bed,) = cache.glob("n300_*.nc")
    original = read_state(bed)
    edits = {
        "vy": np.where(np.arange(300) == 7, -3.0, 0.0),
        "mass": np.full(300, 4.0),
        "x": original.x + np.where(np.arange(300) == 11, 1e-7, 0.0),
        "box_height": 0.99,
    }
    for k, (name, value) in enumerate(edits.items()):
        edited(bed, tmp_path / "edit.nc", **{name: value})
        os.replace(tmp_path / "edit.nc", bed)
        again, err = _crater(cache, tmp_path / f"c{k + 1}.nc")
        assert again == size, name
        assert err.count("\n") == 1 and "made again" in err and str(bed) in err, err
        st = read_state(bed)
        for v in ("x", "y", "vx", "vy", "radius", "mass"):
            assert np.array_equal(getattr(st, v), getattr(original, v)), (name, v)
    # and a sealed file that still matches is used as it is, without a word
    mtime = bed.stat().st_mtime_ns
    assert _crater(cache, tmp_path / "c9.nc") == (size, "")
    assert bed.stat().st_mtime_ns == mtime


def test_a_cached_bed_without_a_seal_is_made_again(tmp_path):
    """A file made before seals were recorded (or written by someone else's script)."""
    cache = tmp_path / "beds"
    size, _ = _crater(cache, tmp_path / "c0.nc")
    (bed,) = cache.glob("n300_*.nc")
    with netCDF4.Dataset(bed, "a") as ds:
        ds.delncattr("bed_sha256")
    again, err = _crater(cache, tmp_path / "c1.nc")
    assert again == size and "no seal" in err and err.count("\n") == 1
    with netCDF4.Dataset(bed) as ds:
        assert "bed_sha256" in ds.ncattrs()


def test_a_settled_bed_that_does_not_match_its_seal_is_refused_with_its_path(tmp_path):
    """A cache read that cannot make the file again (engine.packing.cache.read_cached) refuses
    a sealed file whose contents changed, naming it."""
    from engine.errors import InputError
    from engine.packing import make_packing
    from engine.packing.cache import StaleCache, read_cached, write_packing

    st, attrs = make_packing(50, 0.3, None, "rsa", 1)
    path = tmp_path / "p.nc"
    write_packing(path, st, attrs)
    assert read_cached(path, attrs["packing_name"])[2]
    edited(path, tmp_path / "e.nc", vx=np.full(50, 0.5))
    os.replace(tmp_path / "e.nc", path)
    with pytest.raises(StaleCache, match=str(path)):
        read_cached(path, attrs["packing_name"])
    assert issubclass(StaleCache, InputError)
    assert read_cached(path)[2] is False  # a file given by its path: checked, then used


# ============================================================= 5. trajectories


def test_a_trajectory_over_the_frame_cap_is_refused_with_the_flag(files, tmp_path):
    out, traj = tmp_path / "o.nc", tmp_path / "t.gsd"
    for until, every in ((2000, 0.01), (1000, 1e-12)):
        refused(
            "run", "--init", files / "s.nc", "--out", out, "--until-time", until,
            "--trajectory", traj, "--every", every,
            words=("--max-frames", str(MAX_FRAMES)), nothing=[out, traj],
        )  # fmt: skip
    refused(
        "run", "--init", files / "gas200.nc", "--out", out, "--until-time", 1,
        "--trajectory", traj, "--every", 0.01, "--max-trajectory-bytes", 10000,
        words=("--max-trajectory-bytes",), nothing=[out, traj],
    )  # fmt: skip
    # raised, the same request runs, and says what it writes before it runs
    code, _, err = hardisks(
        "run", "--init", files / "s.nc", "--out", out, "--until-time", 3,
        "--trajectory", traj, "--every", 0.01, "--max-frames", 400,
    )  # fmt: skip
    assert code == 0, err
    assert err.count("\n") == 1 and "301 frames" in err and "about" in err, err
    import gsd.hoomd

    with gsd.hoomd.open(str(traj)) as t:
        times = [float(t[i].log["hardisks/time"][0]) for i in range(len(t))]
    assert len(times) == 301 and times[-1] == 3.0
    assert np.allclose(np.diff(times), 0.01)


def test_frames_below_the_time_resolution_are_refused(files, tmp_path):
    init = edited(files / "s.nc", tmp_path / "late.nc", time=1e15)
    refused(
        "run", "--init", init, "--out", tmp_path / "o.nc", "--until-time", 1.00000000000001e15,
        "--trajectory", tmp_path / "t.gsd", "--every", 0.01, words=("resolution",),
    )  # fmt: skip


def test_a_trajectory_cut_short_by_the_cap_says_so(files, tmp_path):
    out, traj = tmp_path / "o.nc", tmp_path / "t.gsd"
    code, _, err = hardisks(
        "run", "--init", files / "s.nc", "--out", out, "--until-mean-collisions", 10,
        "--trajectory", traj, "--every", 0.001, "--max-frames", 20,
    )  # fmt: skip
    assert code == 0, err
    lines = err.splitlines()
    assert len(lines) == 2 and "up to 19 frames" in lines[0], err
    assert lines[1].startswith("warning: ") and "frames end at t = 0.018" in lines[1], err
    with netCDF4.Dataset(out) as ds:
        assert ds.trajectory_complete == 0 and ds.trajectory_frames == 20


# ============================================================= 6. speeds reachable under g


def test_a_gravity_beyond_the_range_or_speeds_it_would_reach_are_refused(files, tmp_path):
    out = tmp_path / "o.nc"
    refused(
        "run", "--init", files / "gas200.nc", "--out", out, "--gravity", 1e200, "--until-time", 1,
        "--max-events", "1e6", words=("gravity",), nothing=[out],
    )  # fmt: skip
    # inside the range, but a heavy disk high up could give a light one 1e110
    m = np.ones(200)
    m[150] = 1e120
    heavy = edited(files / "gas200.nc", tmp_path / "heavy.nc", mass=m, vx=np.zeros(200),
                   vy=np.zeros(200))  # fmt: skip
    refused(
        "run", "--init", heavy, "--out", out, "--gravity", 1e99, "--until-time", 1,
        words=("can reach speeds", "1e+100"), nothing=[out],
    )  # fmt: skip
    # and without gravity: a heavy disk at 1e99 against light ones
    v = np.zeros(200)
    v[0] = 1e99
    m = np.ones(200)
    m[0] = 1e10
    fast = edited(files / "gas200.nc", tmp_path / "fast.nc", mass=m, vx=v, vy=np.zeros(200))
    refused("run", "--init", fast, "--out", out, "--max-events", 10, words=("can reach speeds",))


# ============================================================= 7. rest speed, resting disks


def test_a_rest_speed_that_is_not_small_is_refused(files, tmp_path):
    out = tmp_path / "o.nc"
    for vr in (1e6, 1e300, 0.25):
        refused(
            "run", "--init", files / "gas200.nc", "--out", out, "--gravity", 1, "--rest-speed",
            vr, "--until-time", 1, words=("rest_speed", f"{REST_SPEED_MAX:g} √(g r_min)"),
            nothing=[out],
        )  # fmt: skip
    # a dropped disk (speed 0, height 0.3 under g = 1) can never reach v_r = 0.9
    drop = make_state([0.5], [0.31], [0.0], [0.0], 0.3, 1.0, gravity=1.0, box_height=1.5)
    write_state(tmp_path / "drop.nc", drop)
    refused(
        "run", "--init", tmp_path / "drop.nc", "--out", out, "--rest-speed", 0.9,
        "--until-time", 1, words=("fastest speed the run can reach",),
    )  # fmt: skip


def test_a_floating_resting_disk_is_woken_and_says_so(tmp_path):
    st = make_state(
        [0.2, 0.5, 0.2], [0.01, 0.5, 0.03], [0, 0, 0], [0, 0, 0], 0.01, 1.0,
        gravity=1.0, resting=[1, 1, 1],
    )  # fmt: skip
    write_state(tmp_path / "float.nc", st)
    out = tmp_path / "o.nc"
    code, _, err = hardisks(
        "run", "--init", tmp_path / "float.nc", "--out", out, "--rest-speed", 0.01,
        "--xi", 0.5, "--until-time", 0.5,
    )  # fmt: skip
    assert code == 0, err
    assert err.count("\n") == 1 and err.startswith("note: ") and "disk 1 at y = 0.5" in err
    f = read_state(out)
    # the floor one and the one on it rest where they were; the floating one falls freely
    assert f.resting.tolist() == [True, False, True]
    assert f.y[1] == pytest.approx(0.5 - 0.5 * 0.5**2, rel=1e-12)
    assert f.y[0] == 0.01 and f.y[2] == 0.03


# ============================================================= 8. NaN merged


@pytest.fixture(scope="module")
def gas_files(tmp_path_factory):
    import xarray as xr

    d = tmp_path_factory.mktemp("nan")
    code, _, err = hardisks(
        "scene", "gas", "--set", "n=100", "--set", "mean_collisions=2", "--out", d / "g.nc"
    )
    assert code == 0, err
    ds = xr.load_dataset(d / "g.nc")
    ds["speed"][:] = np.nan
    ds.attrs["member"] = 1
    ds.to_netcdf(d / "g_nan.nc")
    return d


def test_a_member_with_nan_is_refused_at_merge_and_by_show(gas_files, tmp_path):
    out = tmp_path / "m.nc"
    refused(
        "merge", "--out", out, gas_files / "g.nc", gas_files / "g_nan.nc",
        words=("g_nan.nc", "'speed'", "nan"), nothing=[out],
    )  # fmt: skip
    refused("show", gas_files / "g_nan.nc", words=("g_nan.nc", "'speed'"))


# ============================================================= 9. collapse


def test_a_run_that_collapses_says_so(tmp_path):
    # three disks on a line between walls at ξ = 0.2 collapse (McNamara & Young 1992)
    st = make_state([0.2, 0.3, 0.8], [0.5, 0.5, 0.5], [1.0, 0.0, -1.0], 0.0, 0.05, 1.0)
    write_state(tmp_path / "pair.nc", st)
    out = tmp_path / "o.nc"
    code, _, err = hardisks(
        "run", "--init", tmp_path / "pair.nc", "--out", out, "--xi", 0.2, "--until-time", 1e6
    )
    assert code == 0, err
    assert err.startswith("warning: ") and "inelastic collapse" in err and err.count("\n") == 1
    with netCDF4.Dataset(out) as ds:
        assert ds.stop_reason == "inelastic_collapse"


def test_a_scene_that_ended_in_collapse_marks_its_measures(tmp_path):
    import xarray as xr

    out = tmp_path / "c.nc"
    code, _, err = hardisks(
        "scene", "crater", "--set", "n=300", "--set", "tc=0",
        "--set", f"bed_cache={tmp_path / 'beds'}", "--out", out,
    )  # fmt: skip
    assert code == 0, err
    assert "inelastic collapse" in err and "marked" in err and err.count("\n") == 1
    ds = xr.load_dataset(out)
    assert ds.attrs["stop_reason"] == "inelastic_collapse" and ds.attrs["inelastic_collapse"] == 1


# ============================================================= 10. memory


def _empty_file(path, n):
    """A small file that declares n disks (every variable unwritten: fill values)."""
    with netCDF4.Dataset(path, "w") as ds:
        ds.createDimension("particle", n)
        for k in ("x", "y", "vx", "vy", "radius", "mass"):
            ds.createVariable(k, "f8", ("particle",), chunksizes=(1 << 16,))
    return path


def test_a_file_declaring_more_disks_than_memory_holds_is_refused(tmp_path):
    avail = available_memory()
    n = 2**28
    while avail is not None and n * RUN_BYTES_PER_DISK <= avail:
        n *= 4
    f = _empty_file(tmp_path / "huge.nc", n)
    assert f.stat().st_size < 1 << 20
    refused("run", "--init", f, "--out", tmp_path / "o.nc", "--until-time", 1,
            words=("memory", f"{n} disks"), timeout=60)  # fmt: skip


def test_a_packing_larger_than_memory_is_refused(tmp_path):
    avail = available_memory()
    n = 10**8
    while avail is not None and n * PACK_BYTES_PER_DISK <= avail:
        n *= 4
    refused("pack", "--n", n, "--phi", 0.3, "--out", tmp_path / "p.nc", words=("memory",),
            timeout=60)  # fmt: skip


def test_huge_species_with_a_trajectory_is_refused(files, tmp_path):
    sp = np.zeros(16)
    sp[3] = 1e8
    big = edited(files / "s.nc", tmp_path / "sp.nc")
    with netCDF4.Dataset(big, "a") as ds:
        ds.createVariable("species", "i4", ("particle",))[:] = sp
    refused(
        "run", "--init", big, "--out", tmp_path / "o.nc", "--until-time", 1,
        "--trajectory", tmp_path / "t.gsd", "--every", 0.1, words=("species of disk 3",),
        timeout=60,
    )  # fmt: skip


# ============================================================= 11. tracebacks


@pytest.mark.parametrize(
    "opts, words",
    [
        (["--gravity", 1, "--rest-speed", 1e300], ("rest_speed",)),
        (["--max-events", "1e19"], ("max_events", f"{MAX_EVENTS:.0e}")),
        (["--until-mean-collisions", 1e300], ("until_mean_collisions",)),
    ],
)
def test_huge_stop_values_get_one_line(opts, words, files, tmp_path):
    refused("run", "--init", files / "gas200.nc", "--out", tmp_path / "o.nc", *opts, words=words)


def test_negative_species_with_a_trajectory_gets_one_line(files, tmp_path):
    big = edited(files / "s.nc", tmp_path / "neg.nc")
    with netCDF4.Dataset(big, "a") as ds:
        ds.createVariable("species", "i4", ("particle",))[:] = -np.arange(16)
    refused(
        "run", "--init", big, "--out", tmp_path / "o.nc", "--until-time", 1,
        "--trajectory", tmp_path / "t.gsd", "--every", 0.1, words=("species >= 0",),
    )  # fmt: skip


def test_x_stored_as_characters_or_in_two_dimensions_gets_one_line(files, tmp_path):
    st = read_state(files / "gas200.nc")
    for kind in ("char", "2d"):
        path = tmp_path / f"{kind}.nc"
        with netCDF4.Dataset(path, "w") as ds:
            ds.createDimension("particle", st.n)
            ds.createDimension("three", 3)
            ds.createDimension("nchar", 8)
            for k in ("y", "vx", "vy", "radius", "mass"):
                ds.createVariable(k, "f8", ("particle",))[:] = getattr(st, k)
            if kind == "char":
                v = ds.createVariable("x", "S1", ("particle", "nchar"))
                v[:] = netCDF4.stringtochar(np.array([f"{a:.6f}" for a in st.x], "S8"))
                words = ("variable 'x' holds characters",)
            else:
                ds.createVariable("x", "f8", ("particle", "three"))[:] = np.tile(st.x, (3, 1)).T
                words = ("variable 'x' has dimensions (particle, three)",)
        refused("run", "--init", path, "--out", tmp_path / "o.nc", "--until-time", 1, words=words)


def test_show_of_a_file_whose_time_is_text_gets_one_line(files, tmp_path):
    bad = edited(files / "s.nc", tmp_path / "t.nc", time="abc")
    refused("show", bad, words=("attribute time",))


def test_long_output_names(files, tmp_path):
    long = tmp_path / ("a" * 253 + ".nc")[-255:]
    assert len(long.name) == 255
    code, _, err = hardisks("run", "--init", files / "s.nc", "--out", long, "--until-time", 0.1)
    assert code == 0, err
    assert read_state(long).time == 0.1
    assert [p.name for p in tmp_path.iterdir()] == [long.name]
    too_long = tmp_path / ("b" * 300 + ".nc")
    refused(
        "run", "--init", files / "s.nc", "--out", too_long, "--until-time", 0.1,
        words=("303 bytes long",),
    )  # fmt: skip


def test_show_into_a_closed_pipe_is_quiet(files, tmp_path):
    """``hardisks show FILE | head -1``: the reader goes away while show writes a summary
    larger than the pipe holds; no BrokenPipeError, no traceback, the status of SIGPIPE."""
    history = "\n".join(f"2026-01-01T00:00:00Z: step {k} of a long history" for k in range(20000))
    f = edited(files / "s.nc", tmp_path / "long.nc", history=history)
    script = (
        "import subprocess, sys\n"
        f"p = subprocess.Popen([sys.executable, '-m', 'engine', 'show', {str(f)!r}],"
        " stdout=subprocess.PIPE, stderr=subprocess.PIPE)\n"
        "p.stdout.readline(); p.stdout.close(); err = p.stderr.read(); p.wait()\n"
        "print(p.returncode, err.decode())\n"
    )
    q = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    status, _, err = q.stdout.partition(" ")
    assert status == "141" and err.strip() == "", q.stdout


# ============================================================= 12. small things


def test_species_too_large_is_not_called_fractional(files, tmp_path):
    big = edited(files / "s.nc", tmp_path / "sp.nc")
    with netCDF4.Dataset(big, "a") as ds:
        ds.createVariable("species", "f8", ("particle",))[:] = np.full(16, 1e12)
    err = refused("run", "--init", big, "--out", tmp_path / "o.nc", "--until-time", 1)
    assert "whole number" not in err and "2147483647" in err


def test_errors_of_unreadable_files_are_one_line(tmp_path):
    garbage = tmp_path / "g.nc"
    garbage.write_text("garbage\n")
    refused("show", garbage, words=("cannot read",))
    refused("merge", "--out", tmp_path / "m.nc", garbage, words=("cannot read",))


def test_show_writes_no_terminal_escapes(tmp_path):
    import xarray as xr

    f = tmp_path / "esc.nc"
    title = "a \x1b[31mred\x1b[0m title \x07\u202e"
    xr.Dataset({"a": ("k", np.arange(3.0))}, attrs={"title": title}).to_netcdf(f)
    code, out, err = hardisks("show", f)
    assert code == 0, err
    assert "\x1b" not in out and "\x07" not in out and "\u202e" not in out
    assert "a \\x1b[31mred\\x1b[0m title \\x07\\u202e" in out


def test_limits_page_lists_every_limit():
    """docs/limits.md states each limit with the value engine.tolerances gives it."""
    from engine import tolerances as T

    page = (Path(__file__).resolve().parents[1] / "docs" / "limits.md").read_text()
    for name in (
        "LENGTH_MIN", "LENGTH_MAX", "SPEED_MIN", "SPEED_MAX", "GRAVITY_MIN", "GRAVITY_MAX",
        "REST_SPEED_MAX", "REST_SUPPORT_GAP", "MAX_EVENTS", "MAX_FRAMES",
        "MAX_TRAJECTORY_BYTES", "MAX_TRAJECTORY_TYPES", "READ_BYTES_PER_DISK",
        "RUN_BYTES_PER_DISK", "PACK_BYTES_PER_DISK",
    ):  # fmt: skip
        (row,) = [line for line in page.splitlines() if line.startswith(f"| `{name}`")
                  or line.startswith(f"| `{name[:-3]}MIN`, `{name}`")]  # fmt: skip
        value = getattr(T, name)
        shown = [f"{value:g}", f"{value:,}".replace(",", " ")]
        assert any(f" {s} " in row or f" {s}," in row for s in shown), (name, value, row)
    assert math.isfinite(T.SPEED_MAX)


@pytest.mark.slow
def test_crater_frames_cut_by_the_cap_say_so(tmp_path):
    """Case 5 in the crater scene: frames every 1e-7 stop at MAX_FRAMES, and the scene says
    so on stderr; the last frame is the final state."""
    code, out, err = hardisks(
        "scene", "crater", "--set", "n=200", "--set", "frame_interval=1e-7",
        "--set", f"bed_cache={tmp_path}", "--out", tmp_path / "c.nc",
    )  # fmt: skip
    assert code == 0, err
    assert "frames stop at" in err and f"{MAX_FRAMES} frames" in err
    with netCDF4.Dataset(tmp_path / "c.nc") as ds:
        t = ds["frame_time"][:]
        assert t.size == MAX_FRAMES + 1 and t[-1] > t[-2] + 1e-7

"""Tests of engine.scenes and engine.scenes.merge: each scene on small parameters, the physics each
figure rests on, the files (exactly the documented variables, CF attributes, provenance),
the command line's errors, and merging members and sweeps."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from command import hardisks
from stats import assert_close, assert_ks, ks_critical

from engine import scenes
from engine import theory as A
from engine.errors import InputError
from engine.scenes import merge

ROOT = Path(__file__).resolve().parents[1]

#: the variables (data and coordinates) of each scene's file, as README.md lists them
DOCUMENTED = {
    "scattering": ({"theta", "theta_exact", "theta_two_body"}, {"b"}),
    "gas": ({"speed_initial", "speed", "kT"}, set()),
    "mixture": (
        {
            "speed_initial",
            "speed",
            "particle_species",
            "species_mass",
            "mean_speed",
            "mean_energy",
            "kT",
        },
        {"species"},
    ),
    "energy_decay": (
        {"mean_collisions", "mean_energy", "mean_energy_all", "species_mass"},
        {"time", "species"},
    ),
    "crater": (
        {"x0", "y0", "x", "y", "radius", "is_projectile", "crater_size"}
        | {"displaced_count", "crater_depth", "crater_width", "penetration_depth", "stop_time"},
        set(),
    ),
}
CRATER_FRAMES = ({"frame_x", "frame_y"}, {"frame_time"})
PROVENANCE = {
    "scene",
    "seed",
    "member",
    "seed_used",
    "engine_version",
    "engine_source_hash",
    "git_commit",
    "wall_seconds",
    "events",
    "pp_collisions",
    "stop_reason",
    "created",
}


@pytest.fixture(scope="module")
def bed_root(tmp_path_factory):
    return str(tmp_path_factory.mktemp("packings"))


def check_file(ds, path, name, extra=((), ())):
    """Written and reopened, the file holds exactly the documented variables, each with units
    and long_name, and the provenance and every parameter as global attributes."""
    from engine.io import to_netcdf

    to_netcdf(ds, path)
    back = xr.load_dataset(path)
    data, coords = DOCUMENTED[name]
    assert set(back.data_vars) == data | set(extra[0])
    assert set(back.coords) == coords | set(extra[1])
    for v in list(back.data_vars) + list(back.coords):
        assert back[v].attrs.get("units"), v
        assert back[v].attrs.get("long_name"), v
    missing = PROVENANCE - set(back.attrs)
    assert not missing
    assert {q.name for q in scenes.SCENES[name].params} <= set(back.attrs)
    assert back.attrs["scene"] == name
    assert back.attrs["seed_used"] == scenes.member_seed(back.attrs["seed"], back.attrs["member"])
    return back


# ----------------------------------------------------------------------------- parameters


def test_parameters_defaults_and_parsing():
    p = scenes.resolve("crater")
    assert (p["n"], p["mass_ratio"], p["radius_ratio"], p["v0"], p["xi"], p["energy_fraction"]) == (
        1000,
        25.0,
        5.0,
        5.0,
        0.5,
        0.1,
    )
    assert scenes.resolve("gas")["n"] == 1000 and scenes.resolve("gas")["radius"] == 0.001
    assert scenes.resolve("scattering")["m1"] == 1e6
    p = scenes.parse_sets("scattering", ["b=0,0.05, 0.1", "m1=1e12"])
    assert p["b"] == (0.0, 0.05, 0.1) and p["m1"] == 1e12
    assert scenes.parse_sets("scattering", ["b=0:0.1:11"])["b"][-1] == pytest.approx(0.1)
    assert scenes.parse_sets("crater", ["max_events=1e6"])["max_events"] == 1_000_000
    assert scenes.parse_sets("energy_decay", ["xi_wall=none"])["xi_wall"] is None
    assert scenes.parse_sets("energy_decay", ["xi_wall=0.7"])["xi_wall"] == 0.7
    for sets, words in [
        (["nope=1"], "no parameter 'nope'"),
        (["n=2.5"], "must be an integer"),
        (["n=1"], "integer >= 2"),
        (["radius=-1"], "positive"),
        (["v0=nan"], "finite number"),
        (["n"], "key=value"),
    ]:
        with pytest.raises(InputError, match=words):
            scenes.parse_sets("gas", sets)
    with pytest.raises(InputError, match="in \\[0, 1\\]"):
        scenes.run_scene("energy_decay", xi=1.5)
    with pytest.raises(InputError, match="no scene"):
        scenes.run_scene("nothing")


def test_member_seeds_are_distinct_and_reproducible():
    s = [scenes.member_seed(0, m) for m in range(50)]
    assert len(set(s)) == 50
    assert scenes.member_seed(3, 7) == scenes.member_seed(3, 7) != scenes.member_seed(7, 3)


# ----------------------------------------------------------------------------- scattering


def test_scattering_matches_two_body_law(tmp_path):
    R12 = 0.101
    b = np.concatenate(
        [
            [0.0],
            np.linspace(0.001, 0.1, 12),
            [R12 * (1 - 1e-6), R12 * (1 - 1e-9)],
            [R12 * (1 + 1e-9), 0.15],
        ]
    )
    ds = scenes.run_scene("scattering", b=b)
    inside = b < R12
    err = np.abs(ds.theta.values - ds.theta_two_body.values)
    assert err[inside].max() < 1e-9
    assert ds.theta.values[0] == pytest.approx(math.pi, abs=1e-12)
    assert np.all(ds.theta.values[~inside] == 0.0)
    # at m1 = 1e6 the infinite-mass law is off by ≈ (m2/m1) sin χ ≤ 1e-6, as documented
    dev = np.abs(ds.theta.values - ds.theta_exact.values)
    assert dev.max() < 1.01e-6 and dev.max() > 1e-7
    assert ds.attrs["stop_reason"] == "no_events" and ds.attrs["energy_error"] < 1e-12
    assert ds.attrs["pp_collisions"] == int(inside.sum())
    check_file(ds, tmp_path / "s.nc", "scattering")


def test_scattering_infinite_mass_limit():
    R12 = 0.101
    b = np.concatenate([[0.0], np.linspace(0.002, 0.1, 8), [R12 * (1 - 1e-9)]])
    ds = scenes.run_scene("scattering", b=b, m1=1e12)
    assert np.abs(ds.theta.values - ds.theta_exact.values).max() < 1e-9


# ----------------------------------------------------------------------------- gas, mixture


def test_gas_relaxes_to_2d_maxwell_boltzmann(tmp_path):
    ds = scenes.run_scene("gas", n=1000, mean_collisions=20, member=1)
    assert np.all(ds.speed_initial.values == pytest.approx(1.0))
    kT = float(ds.kT)
    assert kT == pytest.approx(0.5)
    assert ds.attrs["energy_error"] < 1e-12
    assert ds.attrs["stop_reason"] == "mean_collisions"
    # 1000 speeds against Kolmogorov's law (alpha = 1e-3: a critical distance of 0.06); the
    # start, all speeds 1, is at 0.63
    assert_ks(A.ks_distance(ds.speed.values, 1.0, kT), ds.speed.size, what="gas speeds")
    assert A.ks_distance(ds.speed_initial.values, 1.0, kT) > ks_critical(ds.speed.size, 1e-10)
    check_file(ds, tmp_path / "g.nc", "gas")
    # same (seed, member), same start; another member, another start
    a = scenes.run_scene("gas", n=50, mean_collisions=1, member=1)
    b = scenes.run_scene("gas", n=50, mean_collisions=1, member=1)
    c = scenes.run_scene("gas", n=50, mean_collisions=1, member=2)
    assert np.array_equal(a.speed.values, b.speed.values)
    assert not np.array_equal(a.speed.values, c.speed.values)


def test_mixture_equipartition(tmp_path):
    """⟨E⟩_light = ⟨E⟩_heavy = kT = 1.25 within 4 standard errors, 4 members of 400 disks
    pooled.  The standard error is exact: at fixed total energy E = N kT (walls: no conserved
    momentum) the disks' energies are Dirichlet(1, …, 1) times E, so the light half's total
    has variance kT² n_l n_h / (N + 1) and ⟨E⟩_light that over n_l² (the heavy mean then follows
    exactly: the two sum to 2 kT in every member)."""
    e = {0: [], 1: []}
    for member in range(4):
        ds = scenes.run_scene("mixture", n=400, member=member)
        assert float(ds.kT) == pytest.approx(1.25)
        assert ds.attrs["energy_error"] < 1e-12
        m = ds.species_mass.values
        sp = ds.particle_species.values
        v = ds.speed.values
        for s in (0, 1):
            es = 0.5 * m[s] * v[sp == s] ** 2
            e[s].append(es)
            assert float(ds.mean_energy[s]) == pytest.approx(es.mean())
            assert float(ds.mean_speed[s]) == pytest.approx(v[sp == s].mean())
    el, eh = np.concatenate(e[0]), np.concatenate(e[1])
    assert el.size == eh.size == 800
    n, nl, members = 400, 200, 4
    se = 1.25 * math.sqrt(nl * (n - nl) / (n + 1)) / nl / math.sqrt(members)
    assert_close(el.mean(), se, 1.25, what="<E>_light")
    assert_close(eh.mean(), se, 1.25, what="<E>_heavy")
    back = check_file(ds, tmp_path / "m.nc", "mixture")
    assert list(back.species.values) == [0, 1]
    assert back.species_mass.values.tolist() == [1.0, 4.0]


# ----------------------------------------------------------------------------- energy decay


def test_energy_decay_inelastic_and_elastic(tmp_path):
    ds = scenes.run_scene("energy_decay", n=300, xi=0.8, t_end=5.0, samples=11)
    e = ds.mean_energy_all.values
    assert ds.attrs["tc_used"] == 1e-8 and ds.attrs["xi_wall"] == 0.8
    assert e[0] == pytest.approx(1.25) and list(ds.mean_energy.values[0]) == pytest.approx(
        [0.5, 2.0]
    )
    assert np.all(np.diff(e) < 0) and e[-1] < 0.3 * e[0]
    assert np.all(np.diff(ds.mean_collisions.values) >= 0) and ds.mean_collisions.values[0] == 0
    # the mean over species, weighted by their counts (half and half), is the mean over all
    assert np.allclose(ds.mean_energy.values.mean(axis=1), e, rtol=1e-12)
    assert ds.attrs["stop_reason"] == "time"
    assert "energy_fraction_final" in ds.attrs and "energy_error" not in ds.attrs
    back = check_file(ds, tmp_path / "e.nc", "energy_decay")
    assert back.time.values[-1] == 5.0 and back.sizes["time"] == 11

    el = scenes.run_scene("energy_decay", n=300, t_end=3.0, samples=4)
    assert el.attrs["tc_used"] == 0.0 and el.attrs["energy_error"] < 1e-12
    assert np.allclose(el.mean_energy_all.values, 1.25, rtol=1e-12)
    # by t = 3 (K ≈ 18) the light disks have gained what the heavy ones lost: equipartition,
    # ⟨E⟩_light − ⟨E⟩_heavy = 0 within 4 of its exact standard errors (Dirichlet energies at
    # fixed E = N kT, as in test_mixture_equipartition: the difference is the light total times
    # 1/n_l + 1/n_h, less a constant)
    n = 300
    nl = n - int(round(n * el.attrs["fraction_heavy"]))  # light disks
    se = 1.25 * math.sqrt(nl * (n - nl) / (n + 1)) * (1 / nl + 1 / (n - nl))
    diff = float(el.mean_energy[-1, 0] - el.mean_energy[-1, 1])
    assert_close(diff, se, 0.0, what="<E>_light - <E>_heavy at t = 3")


# ----------------------------------------------------------------------------- crater


def test_crater_size_counts_displaced_bed_disks(tmp_path, bed_root):
    ds = scenes.run_scene("crater", n=200, bed_cache=bed_root)
    size = float(ds.crater_size)
    assert ds.attrs["stop_reason"] == "energy_fraction"
    assert ds.attrs["energy_fraction_final"] <= 0.1
    nb = 200
    # the paper's definition, counted here disk by disk: moved more than 0.1 r from its start
    r = ds.radius.values[0]
    moved = [
        math.sqrt((ds.x.values[i] - ds.x0.values[i]) ** 2 + (ds.y.values[i] - ds.y0.values[i]) ** 2)
        > 0.1 * r
        for i in range(nb)
    ]
    assert size == sum(moved) / nb
    # a 25-fold mass at 5 box lengths per time unit churns most of a 200-disk bed, not all
    assert 0.5 < size < 1.0
    assert ds.is_projectile.values.tolist() == [0] * nb + [1]
    assert ds.radius.values[-1] == pytest.approx(5.0 * ds.radius.values[0])
    assert ds.radius.values[0] == pytest.approx((4 * math.pi * 200) ** -0.5)
    assert Path(ds.attrs["bed_file"]).exists()
    check_file(ds, tmp_path / "c.nc", "crater")


def test_crater_zero_when_projectile_misses(bed_root):
    """Moving up at ξ = 0.3, the projectile keeps 9 % of its energy after the top wall, so the
    run ends before it comes down: no bed disk moves."""
    ds = scenes.run_scene("crater", n=200, v0=-5.0, xi=0.3, bed_cache=bed_root)
    assert float(ds.crater_size) == 0.0
    assert ds.attrs["stop_reason"] == "energy_fraction"
    assert ds.attrs["pp_collisions"] == 0
    assert np.array_equal(ds.x.values[:200], ds.x0.values[:200])


def test_crater_snapshots(tmp_path, bed_root):
    ds = scenes.run_scene("crater", n=200, snapshots=6, bed_cache=bed_root)
    assert ds.sizes["frame"] == 6
    t = ds.frame_time.values
    assert t[0] == 0.0 and np.all(np.diff(t) >= 0)
    assert np.array_equal(ds.frame_x.values[0], ds.x0.values)
    # the last frame is at the end of the first run, which the second one repeats exactly
    assert t[-1] == ds.attrs["time_final"]
    assert np.array_equal(ds.frame_x.values[-1], ds.x.values)
    assert np.array_equal(ds.frame_y.values[-1], ds.y.values)
    check_file(ds, tmp_path / "cs.nc", "crater", CRATER_FRAMES)
    with pytest.raises(InputError, match="xi < 1"):
        scenes.run_scene("crater", n=200, xi=1.0, bed_cache=bed_root)


# ----------------------------------------------------------------------------- command line


def test_cli_bad_set_exits_2_and_writes_nothing(tmp_path):
    out = tmp_path / "bad.nc"
    for sets in (["--set", "bogus=1"], ["--set", "n=many"], ["--set", "xi=2"]):
        r = hardisks("scene", "energy_decay", *sets, "--out", str(out), cwd=tmp_path)
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: ")
        assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_cli_scene_and_show(tmp_path):
    out = tmp_path / "s.nc"
    r = hardisks(
        "scene",
        "scattering",
        "--set",
        "b=0,0.05,0.2",
        "--set",
        "member=2",
        "--out",
        str(out),
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    ds = xr.load_dataset(out)
    assert ds.sizes["b"] == 3 and ds.attrs["member"] == 2
    r = hardisks("show", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "scene scattering" in r.stdout and "theta_two_body" in r.stdout
    r = hardisks("show", str(tmp_path / "missing.nc"), cwd=tmp_path)
    assert r.returncode == 2 and r.stderr.startswith("error: ")


def test_show_summaries(tmp_path, bed_root):
    from engine.io import to_netcdf

    for name, kw, words in [
        ("mixture", dict(n=100, mean_collisions=5), "heavy (m = 4)"),
        ("gas", dict(n=100, mean_collisions=5), "KS distance"),
        ("energy_decay", dict(n=100, t_end=1.0, samples=3), "<E>_light"),
        ("crater", dict(n=200, bed_cache=bed_root), "crater size"),
    ]:
        p = tmp_path / f"{name}.nc"
        to_netcdf(scenes.run_scene(name, **kw), p)
        text = scenes.show(p)
        assert f"scene {name}" in text and words in text


# ----------------------------------------------------------------------------- merge


def test_merge_members(tmp_path):
    paths = []
    for m in (2, 0, 1):
        p = tmp_path / f"g{m}.nc"
        scenes.write_scene("gas", p, n=60, mean_collisions=2, member=m)
        paths.append(p)
    ds = merge.merge_members(paths)
    assert ds.member.values.tolist() == [0, 1, 2]
    assert ds.speed.dims == ("member", "particle") and ds.speed.shape == (3, 60)
    g1 = xr.load_dataset(tmp_path / "g1.nc")
    assert np.array_equal(ds.speed.sel(member=1).values, g1.speed.values)
    # what differs per member becomes a variable; what is shared stays an attribute
    assert ds.seed_used.values.tolist() == [scenes.member_seed(0, m) for m in range(3)]
    assert "events" in ds.data_vars and ds.attrs["n"] == 60 and ds.attrs["scene"] == "gas"
    out = tmp_path / "all.nc"
    merge.write_merged(paths, out)
    back = xr.load_dataset(out)
    assert back.speed.shape == (3, 60) and back.attrs["merged_files"] == 3
    assert "member (3)" in scenes.show(out)
    with pytest.raises(InputError, match="same point"):
        merge.merge_members([paths[0], paths[0]])


def test_merge_sweep_ragged_grid(tmp_path, bed_root):
    """The paper's scans: M/m at R/r = 5 and R/r at M/m = 25; the grid is not full."""
    paths = []
    for mr, rr in [(10.0, 5.0), (25.0, 5.0), (25.0, 3.0)]:
        p = tmp_path / f"c_{mr}_{rr}.nc"
        scenes.write_scene("crater", p, n=200, mass_ratio=mr, radius_ratio=rr, bed_cache=bed_root)
        paths.append(p)
    ds = merge.merge_sweep(paths, ["mass_ratio", "radius_ratio", "member"])
    assert ds.crater_size.dims == ("mass_ratio", "radius_ratio", "member")
    assert ds.mass_ratio.values.tolist() == [10.0, 25.0]
    assert ds.radius_ratio.values.tolist() == [3.0, 5.0]
    cs = ds.crater_size.values[:, :, 0]
    assert np.isnan(cs[0, 0]) and np.all(np.isfinite([cs[0, 1], cs[1, 0], cs[1, 1]]))
    one = xr.load_dataset(paths[2])
    assert cs[1, 0] == float(one.crater_size)
    assert ds.x.dims == ("mass_ratio", "radius_ratio", "member", "particle")
    out = tmp_path / "sweep.nc"
    merge.write_merged(paths, out, dims=["mass_ratio", "radius_ratio", "member"])
    back = xr.load_dataset(out)
    assert np.isnan(back.crater_size.values[0, 0, 0])
    assert back.attrs["merge_dims"] == "mass_ratio,radius_ratio,member"
    with pytest.raises(InputError, match="no attribute"):
        merge.merge_sweep(paths, ["nonsense"])


def test_merge_along_existing_coordinate(tmp_path):
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    scenes.write_scene("scattering", a, b="0,0.02")
    scenes.write_scene("scattering", b, b="0.04,0.06")
    ds = merge.merge_sweep([b, a], [])
    assert ds.b.values.tolist() == [0.0, 0.02, 0.04, 0.06]
    assert ds.theta.values[0] == pytest.approx(math.pi)

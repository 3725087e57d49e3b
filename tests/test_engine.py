"""Physics and interface checks of the engine against exact answers.

The state-by-state comparison with the O(N²) reference lives in test_vs_naive.py.
"""

from __future__ import annotations

import math

import netCDF4
import numpy as np
import pytest
from command import hardisks

from engine import make_state, read_state, run, write_state
from engine.cells import first_overlap


def lattice_state(n, phi, seed, boundary="periodic", v0=1.0, jitter=0.2):
    """n disks of equal radius at packing fraction phi on a jittered square lattice."""
    rng = np.random.default_rng(seed)
    k = int(math.ceil(math.sqrt(n)))
    r = math.sqrt(phi / (n * math.pi))
    a = 1.0 / k
    free = max(a - 2 * r, 0.0)
    g = (np.arange(k) + 0.5) * a
    X, Y = np.meshgrid(g, g)
    x = X.ravel()[:n] + rng.uniform(-0.5, 0.5, n) * free * jitter
    y = Y.ravel()[:n] + rng.uniform(-0.5, 0.5, n) * free * jitter
    th = rng.uniform(0, 2 * np.pi, n)
    return make_state(x, y, v0 * np.cos(th), v0 * np.sin(th), r, 1.0, boundary=boundary)


# --------------------------------------------------------------------------- scattering


def scatter(b, m1=1e6, r1=0.1, r2=0.001, m2=1.0):
    R = r1 + r2
    st = make_state(
        [0.0, -(R + 0.05)], [0.0, b], [0.0, 1.0], [0.0, 0.0], [r1, r2], [m1, m2], boundary="open"
    )
    res = run(st, max_events=100)
    assert res.stop_reason == "no_events"
    vx, vy = res.state.vx[1], res.state.vy[1]
    return math.atan2(abs(vy), vx), res


def theta_two_body(b, R, mu):
    """Lab-frame angle of the light disk: tan θ = sin χ / (cos χ + m2/m1), χ = 2 arccos(b/R)."""
    chi = 2.0 * math.acos(min(b / R, 1.0))
    return math.atan2(math.sin(chi), math.cos(chi) + mu)


R12 = 0.101
B_VALUES = [0.0, 1e-6, 0.01, 0.05, 0.07, 0.09, 0.1, 0.1009, R12 * (1 - 1e-9), R12 * (1 - 1e-12)]


@pytest.mark.parametrize("b", B_VALUES)
def test_scattering_matches_two_body_law(b):
    theta, res = scatter(b)
    assert res.pp_collisions == 1
    assert abs(theta - theta_two_body(b, R12, 1e-6)) < 1e-9


@pytest.mark.parametrize("b", B_VALUES)
def test_scattering_matches_infinite_mass_law_for_mass_ratio_1e12(b):
    theta, _ = scatter(b, m1=1e12)
    assert abs(theta - 2.0 * math.acos(b / R12)) < 1e-9


def test_scattering_exactly_grazing():
    # b = R12: a tangent touch; whether round-off registers a contact or not, θ = 2 arccos(1)
    # = 0 up to √(ulp) (arccos(1 − ε) ≈ √(2ε))
    theta, res = scatter(R12)
    assert theta < 1e-7 and res.pp_collisions <= 1


@pytest.mark.parametrize("b", [R12 * (1 + 1e-9), 0.2])
def test_scattering_misses_beyond_contact(b):
    theta, res = scatter(b)
    assert res.pp_collisions == 0 and theta == 0.0


# --------------------------------------------------------------------------- conservation


def test_energy_conserved_over_a_million_collisions():
    st = lattice_state(1000, 0.3, 1)
    res = run(st, until_pp_collisions=1_000_000)
    assert res.pp_collisions == 1_000_000
    e = res.state.kinetic_energy()
    assert abs(e / st.kinetic_energy() - 1.0) < 1e-10


def test_energy_conserved_with_walls_and_unequal_disks():
    rng = np.random.default_rng(5)
    base = lattice_state(400, 0.4, 2, boundary="walls")
    x = 0.02 + 0.96 * base.x
    y = 0.02 + 0.96 * base.y
    r = base.radius * rng.uniform(0.5, 0.95, base.n)
    m = rng.uniform(0.1, 10.0, base.n)
    st = make_state(x, y, base.vx, base.vy, r, m)
    res = run(st, until_pp_collisions=200_000)
    assert abs(res.state.kinetic_energy() / st.kinetic_energy() - 1.0) < 1e-10


@pytest.mark.parametrize("xi", [1.0, 0.7, 0.0])
def test_momentum_conserved_in_pair_collisions(xi):
    # periodic box: only pair collisions change velocities
    rng = np.random.default_rng(3)
    base = lattice_state(500, 0.3, 4)
    m = rng.uniform(0.5, 20.0, base.n)
    st = base.replace(mass=m)
    p0 = np.array([np.sum(m * st.vx), np.sum(m * st.vy)])
    res = run(st, xi=xi, until_pp_collisions=20_000, max_events=10_000_000)
    p1 = np.array([np.sum(m * res.state.vx), np.sum(m * res.state.vy)])
    scale = np.sum(m * np.hypot(st.vx, st.vy))
    assert np.abs(p1 - p0).max() < 1e-12 * scale


def test_no_overlap_in_dense_run():
    st = lattice_state(2000, 0.7, 6, jitter=0.5)
    bad = []

    def check(t, s, c):
        i, j, g = first_overlap(s.x, s.y, s.radius, 1.0, 1.0, True, 1e-10)
        if i >= 0:
            bad.append((t, i, j, g))

    res = run(st, until_time=0.1, sample_times=np.linspace(0.001, 0.1, 50), on_sample=check)
    assert res.pp_collisions > 50_000
    assert bad == []


def test_inelastic_energy_bookkeeping():
    """The loop adds up ΔE = −½(1−ξ²)μ v_n² per collision to decide the stop; the energy
    recomputed from the final velocities must sit just below the target, within what one
    collision can take (≲ 1e-3 E for 500 disks)."""
    st = lattice_state(500, 0.3, 7)
    res = run(st, xi=0.9, until_energy_fraction=0.5, max_events=10_000_000)
    assert res.stop_reason == "energy_fraction"
    target = 0.5 * res.energy_initial
    assert target * (1 - 1e-3) < res.energy_final <= target * (1 + 1e-12)


# --------------------------------------------------------------------------- time control


def test_until_time_is_exact_and_continuations_agree():
    st = lattice_state(300, 0.2, 8, boundary="walls")
    a = run(st, until_time=0.05)
    assert a.state.time == 0.05 and a.stop_reason == "time"
    b1 = run(st, until_time=0.02)
    b2 = run(b1.state, until_time=0.05)
    assert b2.state.time == 0.05
    assert b1.pp_collisions + b2.pp_collisions == a.pp_collisions
    np.testing.assert_allclose(b2.state.x, a.state.x, atol=1e-10)
    np.testing.assert_allclose(b2.state.vx, a.state.vx, atol=1e-10)


def test_mean_collisions_stop():
    st = lattice_state(400, 0.3, 9)
    res = run(st, until_mean_collisions=5)
    assert res.stop_reason == "mean_collisions"
    assert 2 * res.pp_collisions / st.n >= 5 and 2 * (res.pp_collisions - 1) / st.n < 5
    assert res.collisions.sum() == 2 * res.pp_collisions


def test_large_disk_among_small_ones_keeps_out_of_grid():
    # one disk 25x the others: it must live in the large list, not set the cell width
    base = lattice_state(900, 0.2, 10, boundary="walls")
    x, y = base.x.copy(), base.y.copy()
    R = 25 * base.radius[0]
    keep = np.hypot(x - 0.5, y - 0.5) > R + 2 * base.radius[0]
    x, y = np.append(x[keep], 0.5), np.append(y[keep], 0.5)
    n = x.size
    r = np.append(base.radius[keep], R)
    st = make_state(
        x,
        y,
        np.append(base.vx[keep], 0.0),
        np.append(base.vy[keep], 0.0),
        r,
        np.append(np.ones(n - 1), 25.0),
    )
    res = run(st, until_pp_collisions=50_000)
    nx, ny, nlarge = res.cells
    assert nlarge == 1 and nx > 10
    s = res.state
    assert first_overlap(s.x, s.y, s.radius, 1, 1, False, 1e-10)[0] == -1
    assert abs(s.kinetic_energy() / st.kinetic_energy() - 1) < 1e-10


# --------------------------------------------------------------------------- bad input


@pytest.fixture(scope="module")
def good_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("states") / "good.nc"
    write_state(p, lattice_state(50, 0.2, 11, boundary="walls"))
    return p


def _modified(src, dst, **changes):
    st = read_state(src)
    arrays = {k: getattr(st, k).copy() for k in ("x", "y", "vx", "vy", "radius", "mass")}
    drop = changes.pop("drop", None)
    for k, (i, v) in changes.items():
        arrays[k][i] = v
    with netCDF4.Dataset(dst, "w") as ds:
        ds.createDimension("particle", st.n)
        for k, a in arrays.items():
            if k != drop:
                ds.createVariable(k, "f8", ("particle",))[:] = a
        ds.box_width = 1.0
        ds.box_height = 1.0
    return dst


BAD_FILES = {
    "overlap": dict(x=(1, None)),
    "outside": dict(x=(0, 1.5)),
    "radius": dict(radius=(2, 0.0)),
    "mass": dict(mass=(3, -1.0)),
    "nan": dict(vx=(4, np.nan)),
    "inf": dict(y=(5, np.inf)),
    "missing": dict(drop="vy"),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_state_file_is_refused(case, good_file, tmp_path):
    changes = dict(BAD_FILES[case])
    if case == "overlap":
        st = read_state(good_file)
        changes = dict(x=(1, st.x[0]), y=(1, st.y[0]))
    bad = _modified(good_file, tmp_path / "bad.nc", **changes)
    out = tmp_path / "out.nc"
    p = hardisks("run", "--init", bad, "--out", out, "--until-time", 1)
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith("error: ") and p.stderr.count("\n") == 1, p.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == [bad]


@pytest.mark.parametrize(
    "opts",
    [
        ["--xi", "1.5", "--until-time", "1"],
        ["--xi", "-0.1", "--until-time", "1"],
        ["--xi-wall", "2", "--until-time", "1"],
        ["--tc", "-1", "--until-time", "1"],
        ["--bogus", "--until-time", "1"],
        [],
        ["--until-energy-fraction", "0.5"],
        ["--xi", "nan", "--until-time", "1"],
    ],
)
def test_bad_options_are_refused(opts, good_file, tmp_path):
    out = tmp_path / "out.nc"
    p = hardisks("run", "--init", good_file, "--out", out, *opts)
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith("error: ") and p.stderr.count("\n") == 1, p.stderr
    assert not out.exists()


def test_cli_run_writes_a_state_file_that_continues(good_file, tmp_path):
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    assert hardisks("run", "--init", good_file, "--out", a, "--until-time", 0.1).returncode == 0
    assert hardisks("run", "--init", a, "--out", b, "--until-mean-collisions", 2).returncode == 0
    with netCDF4.Dataset(b) as ds:
        for k in (
            "events",
            "pp_collisions",
            "wall_collisions",
            "energy_initial",
            "energy_final",
            "wall_seconds",
            "stop_reason",
        ):
            assert k in ds.ncattrs()
        assert ds.stop_reason == "mean_collisions"
        assert "collisions" in ds.variables
        assert ds.time > 0.1
    sa = read_state(a)
    assert sa.time == 0.1

"""Tests of engine.packing: packings, velocities, species, the crater start, the cache, the CLI.

Geometry is checked independently of the module's own grid check: every pair by brute force
(O(N²) in numpy) on systems of a few hundred to a thousand disks.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from command import hardisks
from stats import assert_close, assert_ks

from engine import __version__, packing, read_state, theory, write_state
from engine.errors import InputError
from engine.packing import cache as packing_cache
from engine.packing.cache import read_attrs


def pair_ratio_brute(x, y, r):
    """min over i < j of d_ij / (r_i + r_j), all pairs."""
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    q = np.hypot(dx, dy) / (r[:, None] + r[None, :])
    q[np.diag_indices_from(q)] = np.inf
    return q.min()


def assert_valid(st, region, phi=None, box=(1.0, 1.0)):
    """No overlap (brute force), every disk inside region and box, phi as requested."""
    xa, xb, yc, yd = region
    tol = 1e-12
    assert pair_ratio_brute(st.x, st.y, st.radius) > 1.0
    assert np.all(st.x - st.radius >= xa - tol) and np.all(st.x + st.radius <= xb + tol)
    assert np.all(st.y - st.radius >= yc - tol) and np.all(st.y + st.radius <= yd + tol)
    assert np.all(st.x - st.radius >= -tol) and np.all(st.x + st.radius <= box[0] + tol)
    assert np.all(st.y - st.radius >= -tol) and np.all(st.y + st.radius <= box[1] + tol)
    assert (st.box_width, st.box_height) == box
    if phi is not None:
        got = np.pi * np.sum(st.radius**2) / ((xb - xa) * (yd - yc))
        assert got == pytest.approx(phi, rel=1e-12, abs=0)


def array_bytes(st):
    return [getattr(st, k).tobytes() for k in ("x", "y", "vx", "vy", "radius", "mass", "species")]


# ----------------------------------------------------------------------------- placement


@pytest.mark.parametrize(
    "n, phi, region, opts",
    [
        (800, 0.5, (0.0, 1.0, 0.0, 0.5), {}),
        (400, 0.45, (0.2, 0.9, 0.1, 0.6), {"size_ratio": 1.4, "fraction_large": 0.3}),
        (300, 0.3, (0.5, 2.0, 0.0, 1.0), {"box": (2.0, 1.0)}),
    ],
)
def test_rsa_packing_valid(n, phi, region, opts):
    st, attrs = packing.make_packing(n, phi, region, "rsa", 3, **opts)
    assert st.n == n and attrs["method"] == "rsa"
    assert_valid(st, region, phi, opts.get("box", (1.0, 1.0)))
    if "size_ratio" in opts:
        assert np.unique(st.radius).size == 2
        assert st.radius.max() / st.radius.min() == pytest.approx(1.4, rel=1e-14)
        assert int(np.sum(st.radius == st.radius.max())) == round(0.3 * n)


def test_rsa_any_radii():
    radii = np.random.default_rng(5).uniform(0.5, 1.5, 300)
    st, _ = packing.make_packing(None, 0.35, (0.0, 1.0, 0.0, 1.0), "rsa", 1, radii=radii)
    assert_valid(st, (0.0, 1.0, 0.0, 1.0), 0.35)
    # one common scale factor: the size distribution is kept
    np.testing.assert_allclose(st.radius / st.radius[0], radii / radii[0], rtol=1e-14)


@pytest.mark.parametrize("size_ratio", [1.0, 1.4])
def test_dense_packing_phi_08(size_ratio):
    st, attrs = packing.make_packing(300, 0.8, None, "dense", 2, size_ratio=size_ratio)
    assert attrs["method"] == "dense"
    assert_valid(st, (0.0, 1.0, 0.0, 1.0), 0.8)
    # strictly positive gaps, from the inflation, not just round-off
    assert pair_ratio_brute(st.x, st.y, st.radius) > 1.0 + 0.4 * packing.INFLATION


def test_dense_in_subregion():
    region = (0.0, 1.0, 0.0, 0.5)
    st, _ = packing.make_packing(250, 0.78, region, "dense", 1, size_ratio=1.4)
    assert_valid(st, region, 0.78)


def test_auto_method():
    assert packing.packing_spec(100, 0.3).method == "rsa"
    assert packing.packing_spec(100, 0.6).method == "dense"


def test_same_seed_same_arrays_different_seed_differs():
    a, _ = packing.make_packing(300, 0.4, None, "rsa", 7, velocities="maxwell", mass_ratio=4.0)
    b, _ = packing.make_packing(300, 0.4, None, "rsa", 7, velocities="maxwell", mass_ratio=4.0)
    c, _ = packing.make_packing(300, 0.4, None, "rsa", 8, velocities="maxwell", mass_ratio=4.0)
    assert array_bytes(a) == array_bytes(b)
    assert a.x.tobytes() != c.x.tobytes()
    # the positions do not depend on the velocity option (separate random streams)
    d, _ = packing.make_packing(300, 0.4, None, "rsa", 7)
    assert d.x.tobytes() == a.x.tobytes()


def test_same_seed_identical_files(tmp_path):
    d1 = packing.get_packing(200, 0.8, None, "dense", 4, root=tmp_path / "a", size_ratio=1.4)
    d2 = packing.get_packing(200, 0.8, None, "dense", 4, root=tmp_path / "b", size_ratio=1.4)
    name = packing.packing_path(".", 200, 0.8, None, "dense", 4, size_ratio=1.4).name
    f1 = read_state(tmp_path / "a" / name, check=False)
    f2 = read_state(tmp_path / "b" / name, check=False)
    assert array_bytes(f1) == array_bytes(f2) == array_bytes(d1) == array_bytes(d2)


def test_check_packing_matches_brute_force():
    rng = np.random.default_rng(0)
    n = 400
    r = rng.uniform(0.004, 0.012, n)
    x = rng.uniform(0.02, 0.98, n)
    y = rng.uniform(0.02, 0.98, n)
    with pytest.raises(InputError, match="overlap"):
        packing.check_packing(x, y, r, (0.0, 1.0, 0.0, 1.0))
    # spread them out until none overlap, then the minimum ratio must agree
    st, _ = packing.make_packing(None, 0.3, None, "rsa", 0, radii=r)
    ratio, _ = packing.check_packing(st.x, st.y, st.radius, (0.0, 1.0, 0.0, 1.0))
    assert ratio == pytest.approx(pair_ratio_brute(st.x, st.y, st.radius), rel=1e-14)


# ----------------------------------------------------------------------------- velocities, species


def test_velocities_rest_and_speed():
    st, _ = packing.make_packing(500, 0.2, None, "rsa", 1)
    assert np.all(st.vx == 0) and np.all(st.vy == 0)
    st, _ = packing.make_packing(500, 0.2, None, "rsa", 1, velocities="speed", v0=2.5)
    np.testing.assert_allclose(np.hypot(st.vx, st.vy), 2.5, rtol=1e-15, atol=0)
    # directions uniform on the circle: each mean of the unit vectors has the exact standard
    # error 1/sqrt(2N) (var cos = 1/2), and the angles pass KS against the uniform law
    n = st.n
    assert_close(np.mean(st.vx / 2.5), 1 / math.sqrt(2 * n), 0.0, what="<cos>")
    assert_close(np.mean(st.vy / 2.5), 1 / math.sqrt(2 * n), 0.0, what="<sin>")
    angle = np.mod(np.arctan2(st.vy, st.vx), 2 * np.pi) / (2 * np.pi)
    assert_ks(theory.ks_uniform(angle), n, what="directions")


def test_maxwell_mean_energy_per_species():
    n = 4000
    kT = 1.7
    st, _ = packing.make_packing(
        n, 0.2, None, "rsa", 2, velocities="maxwell", kT=kT, mass_ratio=4.0, fraction_heavy=0.5
    )
    e = 0.5 * st.mass * (st.vx**2 + st.vy**2)
    # in 2D the energy of one disk is exponential with mean kT and std kT (drawn
    # independently: the exact standard error of a mean of m is kT/√m)
    for sel in (np.ones(n, bool), st.species == 0, st.species == 1):
        m = sel.sum()
        assert_close(e[sel].mean(), kT / math.sqrt(m), kT, what=f"<E> of {m} disks")


def test_species_masses_random_and_alternating():
    st, attrs = packing.make_packing(501, 0.3, None, "rsa", 1, mass_ratio=4.0, fraction_heavy=0.5)
    heavy = st.species == 1
    assert heavy.sum() == round(0.5 * 501) == attrs["n_heavy"]
    assert np.all(st.mass[heavy] == 4.0) and np.all(st.mass[~heavy] == 1.0)
    assert not np.array_equal(np.flatnonzero(heavy) % 2, np.ones(heavy.sum()))
    st, _ = packing.make_packing(500, 0.3, None, "rsa", 1, mass_ratio=4.0, assign="alternating")
    np.testing.assert_array_equal(st.species, np.arange(500) % 2)
    # sizes only: species marks the large disks
    st, _ = packing.make_packing(300, 0.3, None, "rsa", 1, size_ratio=1.4)
    np.testing.assert_array_equal(st.species == 1, st.radius == st.radius.max())


# ----------------------------------------------------------------------------- cache


def test_packing_path_scheme_and_round_trip():
    p = packing.packing_path("results/packings", 1000, 0.5, (0, 1, 0, 0.5), "rsa", 1)
    assert p == Path("results/packings/n1000_phi0.5_region0-1-0-0.5_rsa_seed1.nc")
    p = packing.packing_path("r", 300, 0.8, None, "auto", 2, size_ratio=1.4)
    assert p.name == "n300_phi0.8_region0-1-0-1_dense_seed2_sr1.4_fl0.5.nc"
    specs = [
        packing.packing_spec(1000, 0.003, None, "rsa", 1, mass_ratio=4, velocities="speed"),
        packing.packing_spec(
            50,
            0.123456789012,
            (0.00001, 1.5, 0.25, 0.75),
            "rsa",
            9,
            box=(2.0, 1.0),
            size_ratio=1.4,
            fraction_large=0.25,
            mass=2.0,
            assign="alternating",
            velocities="maxwell",
            kT=0.1,
        ),
    ]
    assert specs[0].name == "n1000_phi0.003_region0-1-0-1_rsa_seed1_mr4_fh0.5_speed1.nc"
    for spec in specs:
        assert packing.parse_packing_path(Path("x") / spec.name) == spec
    args = packing.request_command(Path("results/packings") / specs[1].name)
    assert args[0] == "pack"
    assert args[-2:] == ["--out", str(Path("results/packings") / specs[1].name)]
    with pytest.raises(InputError):
        packing.parse_packing_path("n10_phi0.50_region0-1-0-1_rsa_seed1.nc")  # not canonical


def test_get_packing_made_once_then_loaded(tmp_path, monkeypatch):
    args = (400, 0.5, (0.0, 1.0, 0.0, 0.5), "rsa", 1)
    st = packing.get_packing(*args, root=tmp_path)
    path = packing.packing_path(tmp_path, *args)
    assert path.exists() and not list(tmp_path.glob(".*"))  # no temporary file left
    mtime = path.stat().st_mtime_ns

    def fail(*a, **k):
        raise AssertionError("made again instead of loaded")

    monkeypatch.setattr(packing_cache, "make_packing", fail)
    again = packing.get_packing(*args, root=tmp_path)
    assert path.stat().st_mtime_ns == mtime
    assert array_bytes(again) == array_bytes(st)
    attrs = read_attrs(path)
    assert attrs["n"] == 400 and attrs["phi"] == 0.5 and attrs["method"] == "rsa"
    assert attrs["seed"] == 1 and list(attrs["region"]) == [0.0, 1.0, 0.0, 0.5]
    assert attrs["engine_version"] == __version__ and "PCG64" in attrs["generator"]
    assert attrs["radius_min"] == attrs["radius_max"] == st.radius[0]
    assert attrs["packing_name"] == path.name


def test_get_packing_refuses_foreign_file(tmp_path):
    path = packing.packing_path(tmp_path, 100, 0.3, None, "rsa", 1)
    other, attrs = packing.make_packing(100, 0.3, None, "rsa", 2)
    attrs["packing_name"] = "something else"
    write_state(path, other, attrs=attrs)
    with pytest.raises(InputError, match="not made by this request"):
        packing.get_packing(100, 0.3, None, "rsa", 1, root=tmp_path)


# ----------------------------------------------------------------------------- crater


def test_crater_bed_and_projectile(tmp_path):
    bed = packing.crater_bed(1000, seed=1, root=tmp_path)
    assert packing.crater_bed_path(1000, 1, tmp_path).exists()
    r = (4 * math.pi * 1000) ** -0.5
    assert bed.n == 1000 and r == pytest.approx(8.92e-3, abs=5e-6)
    np.testing.assert_allclose(bed.radius, r, rtol=1e-15, atol=0)
    assert_valid(bed, packing.CRATER_REGION, 0.5)
    assert np.all(bed.vx == 0) and np.all(bed.vy == 0) and np.all(bed.mass == 1.0)
    assert np.all(bed.species == 0)

    st = packing.add_projectile(bed, mass=25.0, radius_ratio=5.0, v0=5.0)
    assert st.n == 1001
    assert (st.x[-1], st.y[-1], st.vx[-1], st.vy[-1]) == (0.5, 0.75, 0.0, -5.0)
    assert st.radius[-1] == pytest.approx(5 * r, rel=1e-15) and st.mass[-1] == 25.0
    assert st.species[-1] == 1 and np.all(st.species[:-1] == 0)
    assert_valid(st, (0.0, 1.0, 0.0, 1.0))
    with pytest.raises(InputError, match="does not fit"):
        packing.add_projectile(bed, mass=25.0, radius_ratio=30.0, v0=5.0)  # past the top
    with pytest.raises(InputError, match="overlap bed disk"):
        packing.add_projectile(bed, mass=25.0, radius=0.1, v0=5.0, position=(0.5, 0.55))


# ----------------------------------------------------------------------------- bad requests


@pytest.mark.parametrize(
    "args, kwargs, match",
    [
        ((100, 0.53, None, "rsa"), {}, "method dense"),
        ((100, 0.85, None, "dense"), {}, "beyond the dense method"),
        ((100, 0.9, None, "auto"), {}, "beyond the dense method"),
        ((100, 0.0), {}, "positive"),
        ((100, -0.1), {}, "positive"),
        ((0, 0.3), {}, "at least 1"),
        ((100, 0.3, (0.0, 1.5, 0.0, 1.0)), {}, "not inside"),
        ((100, 0.3, (0.5, 0.5, 0.0, 1.0)), {}, "empty"),
        ((1, 0.8, None, "dense"), {}, "does not fit"),
        ((10, 0.3, (0.0, 1.0, 0.0, 0.02)), {}, "does not fit"),
        ((100, 0.3), {"velocities": "hot"}, "velocities"),
        ((100, 0.3), {"size_ratio": 0.5}, "size_ratio"),
        ((100, 0.3), {"mass_ratio": 4, "fraction_heavy": 1.5}, "fraction_heavy"),
        ((100, 0.3), {"box": (0.0, 1.0)}, "box"),
    ],
)
def test_bad_requests_fail_at_once(args, kwargs, match):
    with pytest.raises(InputError, match=match):
        packing.make_packing(*args, **kwargs)
    with pytest.raises(InputError, match=match):
        packing.packing_path("results/packings", *args, **kwargs)


@pytest.mark.parametrize("args", [(20000, 0.52, None, "rsa"), (10000, 0.8, None, "dense")])
def test_time_budget_stops_with_advice(args):
    with pytest.raises(InputError, match="time-budget"):
        packing.make_packing(*args, 1, time_budget=1e-3)


def test_jammed_request_is_refused():
    # 100 bidisperse disks with walls jam below 0.83: every attempt ends force-balanced
    with pytest.raises(InputError, match="jammed"):
        packing.make_packing(100, 0.83, None, "dense", 1, size_ratio=1.4)


# ----------------------------------------------------------------------------- command line


def test_cli_pack_and_bad_request(tmp_path):
    out = tmp_path / "gas.nc"
    res = hardisks(
        "pack",
        "--n",
        "300",
        "--phi",
        "0.4",
        "--region",
        "0,1,0,0.5",
        "--seed",
        "3",
        "--mass-ratio",
        "4",
        "--velocities",
        "speed",
        "--v0",
        "2",
        "--out",
        str(out),
    )
    assert res.returncode == 0, res.stderr
    st = read_state(out, check=False)
    ref, _ = packing.make_packing(
        300, 0.4, (0, 1, 0, 0.5), "auto", 3, mass_ratio=4.0, velocities="speed", v0=2.0
    )
    assert array_bytes(st) == array_bytes(ref)

    bad = tmp_path / "bad.nc"
    res = hardisks("pack", "--n", "300", "--phi", "0.6", "--method", "rsa", "--out", str(bad))
    assert res.returncode == 2
    assert res.stderr.startswith("error: ") and res.stderr.count("\n") == 1
    assert "dense" in res.stderr and not bad.exists() and res.stdout == ""
    assert not list(tmp_path.glob(".bad.nc*"))


def test_cli_crater_from_cache(tmp_path):
    out = tmp_path / "crater.nc"
    res = hardisks(
        "crater",
        "--n",
        "500",
        "--seed",
        "2",
        "--cache-root",
        str(tmp_path / "c"),
        "--mass",
        "25",
        "--radius-ratio",
        "5",
        "--v0",
        "5",
        "--out",
        str(out),
    )
    assert res.returncode == 0, res.stderr
    st = read_state(out, check=False)
    bed = read_state(packing.crater_bed_path(500, 2, tmp_path / "c"), check=False)
    assert st.n == 501 and array_bytes(bed)[0] == st.x[:-1].tobytes()
    assert st.radius[-1] == pytest.approx(5 * (4 * math.pi * 500) ** -0.5, rel=1e-14)
    res = hardisks(
        "crater",
        "--bed",
        str(out),
        "--mass",
        "25",
        "--radius-ratio",
        "5",
        "--v0",
        "5",
        "--out",
        str(tmp_path / "again.nc"),
    )
    assert res.returncode == 2 and res.stderr.count("\n") == 1  # bed has two radii now

"""Observables from a run's samples (engine.theory.observables) against independent answers:
the hard-disk equation of state (Henderson 1975; Liu 2020), the ideal gas g(r) = 1 (periodic
and walled, with the rectangle's covariogram), ballistic flight, equipartition."""

from __future__ import annotations

import numpy as np
import pytest

from engine import make_state, packing, run
from engine.theory import observables as obs


def _periodic_fluid(n, phi, seed, k_eq):
    method = "rsa" if phi <= 0.45 else "dense"
    st, _ = packing.make_packing(n, phi, None, method, seed, velocities="maxwell", kT=1.0)
    st = st.replace(boundary="periodic")
    return run(st, until_mean_collisions=k_eq).state


def _free_gas(n, seed, radius):
    """n disks of ``radius`` uniform in the periodic unit box, unit-normal velocity components."""
    rng = np.random.default_rng(seed)
    return make_state(
        rng.random(n),
        rng.random(n),
        rng.normal(size=n),
        rng.normal(size=n),
        np.full(n, radius),
        np.ones(n),
        boundary="periodic",
    )


@pytest.mark.parametrize(
    "phi, n, k_eq, k_run",
    [(0.3, 400, 20, 400), (0.5, 400, 100, 800), (0.6, 400, 200, 1200)],
)
def test_pressure_against_hard_disk_equation_of_state(phi, n, k_eq, k_run):
    """Z from the collision virial (20 consecutive segments, standard error from their
    scatter) against Liu's fluid EOS within 4 standard errors plus its own stated accuracy
    (0.1 %), and against Henderson's within 4 s.e. plus |Z_Henderson − Z_Liu|, Henderson's
    known excess at high density (0.03 % at φ = 0.3, 0.5 % at 0.5, 1.2 % at 0.6)."""
    st = _periodic_fluid(n, phi, 7, k_eq)
    probe = run(st, until_mean_collisions=10)
    rate = 2.0 * probe.pp_collisions / n / (probe.state.time - st.time)
    ts = st.time + np.linspace(0.0, k_run / rate, 201)
    rec = obs.Samples(positions=False)
    run(st, until_time=ts[-1], sample_times=ts, on_sample=rec.on_sample)
    a = rec.arrays()
    _, z, sem = obs.compressibility(a["t"], a["virial"], a["energy"], n, segments=20)
    assert np.isfinite(sem) and 0 < sem < 0.01 * z
    liu = float(obs.liu_Z(phi))
    hen = float(obs.henderson_Z(phi))
    assert abs(z - liu) < 4 * sem + 1e-3 * liu, (z, sem, liu)
    assert abs(z - hen) < 4 * sem + abs(hen - liu), (z, sem, hen)


def test_pressure_ideal_gas_is_nkT_over_A():
    """Point-like disks (φ = 1e-6): no collisions worth counting, P A / (N kT) = 1."""
    n = 200
    st = _free_gas(n, 3, 1e-7)
    rec = obs.Samples(positions=False)
    run(st, until_time=1.0, sample_times=np.linspace(0, 1, 11), on_sample=rec.on_sample)
    a = rec.arrays()
    _, z, _ = obs.compressibility(a["t"], a["virial"], a["energy"], n, segments=5)
    assert abs(z - 1.0) < 1e-3
    _, p, _ = obs.pressure(a["t"], a["virial"], a["energy"], n, 1.0, segments=5)
    assert abs(p - st.kinetic_energy()) < 1e-3 * st.kinetic_energy()


def _poisson_g_check(g, sem, tol_sigma=5.0):
    """g(r) = 1 within tol_sigma standard errors in every bin, and on average within 1 %."""
    assert np.all(np.abs(g - 1.0) < tol_sigma * sem + 1e-12), np.max(np.abs(g - 1) / sem)
    assert abs(np.mean(g) - 1.0) < 0.01


def test_g_of_r_ideal_gas_periodic():
    rng = np.random.default_rng(1)
    M, N = 40, 500
    x, y = rng.random((M, N)), rng.random((M, N))
    r, g, sem = obs.radial_distribution(x, y, (1.0, 1.0), 0.3, bins=30, periodic=True)
    _poisson_g_check(g, sem)


def test_g_of_r_ideal_gas_walls_needs_the_box_correction():
    """Uniform points in a 1 × 0.5 rectangle: the covariogram correction gives g = 1; the
    periodic normalisation would fall well below 1 at r = 0.4 (the shell leaves the box)."""
    rng = np.random.default_rng(2)
    M, N = 40, 500
    x, y = rng.random((M, N)), 0.5 * rng.random((M, N))
    _, g, sem = obs.radial_distribution(x, y, (1.0, 0.5), 0.45, bins=30, periodic=False)
    _poisson_g_check(g, sem)
    _, g_raw, _ = obs.radial_distribution(
        x, y, (1.0, 0.5), 0.45, bins=30, periodic=False, box_correction=False
    )
    assert g_raw[-1] < 0.6


def test_g_of_r_hard_disks_zero_inside_contact_and_refuses_large_r():
    st = _periodic_fluid(400, 0.3, 4, 10)
    sigma = 2 * st.radius[0]
    r, g, _ = obs.radial_distribution(st.x, st.y, (1.0, 1.0), 3 * sigma, bins=60)
    assert np.all(g[r < 0.98 * sigma] == 0.0)
    assert g[r > sigma][0] > 1.3  # contact peak (Henderson g(σ) = 1.73 at φ = 0.3)
    with pytest.raises(ValueError):
        obs.radial_distribution(st.x, st.y, (1.0, 1.0), 0.6)


def test_msd_ballistic_across_periodic_edges():
    """Free flight (no collisions): MSD(τ) = ⟨v²⟩ τ² exactly, with many disks crossing the
    periodic edges between the first and last sample."""
    n = 300
    st = _free_gas(n, 5, 1e-9)
    ts = np.linspace(0.0, 2.0, 41)
    rec = obs.Samples()
    res = run(st, until_time=2.0, sample_times=ts, on_sample=rec.on_sample)
    assert res.pp_collisions == 0
    a = rec.arrays()
    lag, m, _ = obs.msd(a["t"], a["x"], a["y"], box=(1.0, 1.0), periodic=True)
    v2 = np.mean(st.vx**2 + st.vy**2)
    np.testing.assert_allclose(m, v2 * lag**2, rtol=1e-9)


def test_msd_refuses_sparse_samples():
    n = 50
    st = _free_gas(n, 6, 1e-9)
    ts = np.linspace(0.0, 2.0, 5)  # steps of 0.5 box per unit speed
    rec = obs.Samples()
    run(st, until_time=2.0, sample_times=ts, on_sample=rec.on_sample)
    a = rec.arrays()
    with pytest.raises(ValueError, match="sample more often"):
        obs.msd(a["t"], a["x"], a["y"], box=(1.0, 1.0), periodic=True)


def test_msd_diffusive_at_long_times():
    """A dense fluid: MSD grows linearly at long times (slope ratio of the last two halves
    near 1) and stays below the ballistic law."""
    st = _periodic_fluid(400, 0.3, 8, 10)
    probe = run(st, until_mean_collisions=5)
    t_coll = (probe.state.time - st.time) / 5.0
    ts = st.time + np.arange(0, 201) * 0.5 * t_coll
    rec = obs.Samples()
    run(st, until_time=ts[-1], sample_times=ts, on_sample=rec.on_sample)
    a = rec.arrays()
    lag, m, _ = obs.msd(a["t"], a["x"], a["y"], box=(1, 1), periodic=True, max_lag=100)
    v2 = np.mean(a["vx"][0] ** 2 + a["vy"][0] ** 2)
    assert np.all(m <= v2 * lag**2 * (1 + 1e-9))
    slope1 = (m[49] - m[24]) / (lag[49] - lag[24])
    slope2 = (m[99] - m[49]) / (lag[99] - lag[49])
    assert abs(slope2 / slope1 - 1.0) < 0.2


def test_observe_command_writes_the_observables(tmp_path):
    """``python -m engine observe`` on a periodic fluid at φ = 0.3: Z within 5 standard errors
    of Henderson's, g = 0 inside contact, an MSD that grows; a bad sampling is refused with
    exit status 2 and no file."""
    import xarray as xr

    from engine.cli import main as cli_main
    from engine.state import write_state

    st = _periodic_fluid(400, 0.3, 9, 5)
    init = tmp_path / "fluid.nc"
    write_state(init, st)
    out = tmp_path / "obs.nc"
    args = ["observe", "--init", str(init), "--out", str(out), "--until-time", "0.5"]
    assert cli_main(args + ["--equilibrate", "10", "--samples", "101"]) == 0
    ds = xr.load_dataset(out)
    assert abs(float(ds.Z) - float(ds.Z_henderson)) < 5 * float(ds.Z_sem)
    assert np.all(ds.g.values[ds.r.values < 0.98 * 2 * st.radius[0]] == 0)
    assert np.all(np.diff(ds.msd.values) > 0)
    bad = tmp_path / "bad.nc"
    assert (
        cli_main(
            [
                "observe",
                "--init",
                str(init),
                "--out",
                str(bad),
                "--until-time",
                "50",
                "--samples",
                "3",
                "--segments",
                "1",
            ]
        )
        == 2
    )
    assert not bad.exists()

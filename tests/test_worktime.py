"""The error-against-run-time report (engine/reports/worktime.py): its theory and its quick mode.

One run of ``python -m engine worktime --quick`` (module fixture, ~15 s with the kernels
cached) writes the three files; the tests then reopen them.  The theory is checked without
the engine: Haff's τ against a numerical integration of dT/dt = −B T^{3/2}, Henderson's
contact value against his equation of state, the mixture's cooling rates against a Monte
Carlo evaluation of the collision integral.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from engine import theory
from engine.cli import main as cli_main
from engine.reports import worktime as W

ROOT = Path(__file__).resolve().parents[1]

DOCUMENTED = [
    "scat_max_error_two_body",
    "scat_rms_error_two_body",
    "scat_max_error_exact",
    "scat_rms_error_exact",
    "scat_curve_error",
    "scat_wall_seconds",
    "gas_ks",
    "gas_ks_floor",
    "gas_wall_seconds",
    "gas_ks_ensemble",
    "gas_wall_seconds_ensemble",
    "mix_ks",
    "mix_energy_ratio_error",
    "mix_energy_ratio_sem",
    "mix_wall_seconds",
    "mix_ks_ensemble",
    "energy_rel_error",
    "energy_wall_seconds",
    "haff_T_ratio",
    "haff_deviation_few",
    "haff_deviation_all",
    "haff_noise",
    "haff_wall_seconds",
    "haff_tau",
    "haff_phi_scan_deviation",
    "haff_omega_ratio",
    "hcs_gamma",
    "hcs_gamma_theory",
    "hcs_rel_error",
    "hcs_wall_seconds",
    "crater_sem",
    "crater_wall_seconds",
    "crater_size_tc",
    "crater_tc_shift",
    "crater_tc_wall_seconds",
    "crater_tc_stop_reasons",
]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("worktime")
    paths = {
        "nc": d / "error_vs_runtime.nc",
        "md": d / "error_vs_runtime.md",
        "png": d / "error_vs_runtime.png",
    }
    cmd = [
        sys.executable,
        "-m",
        "engine",
        "worktime",
        "--quick",
        "--out-nc",
        str(paths["nc"]),
        "--out-md",
        str(paths["md"]),
        "--out-png",
        str(paths["png"]),
        "--bed-cache",
        str(d / "packings"),
    ]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    import xarray as xr

    paths["ds"] = xr.load_dataset(paths["nc"])
    return paths


# ----------------------------------------------------------------------------- theory


def test_haff_tau_against_numerical_integration():
    xi, N, phi, m, T0 = 0.8, 2000, 0.15, 1.7, 2.3
    sigma = 2.0 * math.sqrt(phi / (math.pi * N))
    B = theory.haff_B(xi, N, sigma, phi, m)
    tau = theory.haff_tau(xi, N, sigma, phi, T0, m)

    def f(T):
        return -B * T**1.5

    # classical RK4 on dT/dt = −B T^{3/2}, independent of the closed form
    t_end, steps = 5.0 * tau, 20000
    h = t_end / steps
    T = T0
    checks = {steps // 10: None, steps // 2: None, steps: None}
    for k in range(1, steps + 1):
        k1 = f(T)
        k2 = f(T + 0.5 * h * k1)
        k3 = f(T + 0.5 * h * k2)
        k4 = f(T + h * k3)
        T += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
        if k in checks:
            checks[k] = T
    for k, Tn in checks.items():
        exact = float(theory.haff_temperature(k * h, T0, tau))
        assert abs(Tn / exact - 1.0) < 1e-10, (k, Tn, exact)
    # and τ from B: T(τ) = T0/4
    assert float(theory.haff_temperature(tau, T0, tau)) == pytest.approx(T0 / 4, rel=1e-15)


def test_haff_rate_is_half_inelasticity_times_enskog_frequency():
    xi, n, sigma, phi, m, T = 0.9, 1000.0, 0.01, 0.1, 1.0, 0.7
    zeta = theory.haff_B(xi, n, sigma, phi, m) * math.sqrt(T)
    omega = float(theory.enskog_frequency(n, sigma, phi, T, m))
    assert zeta == pytest.approx((1 - xi * xi) * omega / 2, rel=1e-14)


def test_henderson_contact_value_from_equation_of_state():
    phi = np.linspace(0.01, 0.6, 30)
    Z = (1 + phi**2 / 8) / (1 - phi) ** 2
    assert np.allclose(theory.henderson_g(phi), (Z - 1) / (2 * phi), rtol=1e-13)


def test_cooling_rates_limits():
    # one species (equal masses and temperatures): Haff's ζ = (1 − α²) n χ σ √(π T/m)
    a, T, m = 0.85, 1.3, 2.0
    z = theory.cooling_rates([T, T], [m, m], [0.3, 0.7], a, n=2.0, sigma=0.5, chi=1.2)
    assert np.allclose(z, (1 - a * a) * 2.0 * 1.2 * 0.5 * math.sqrt(math.pi * T / m), rtol=1e-13)
    # elastic, equal temperatures: no cooling, whatever the masses
    assert np.allclose(
        theory.cooling_rates([1.0, 1.0], [1.0, 4.0], [0.5, 0.5], 1.0), 0.0, atol=1e-14
    )
    g = theory.hcs_temperature_ratio(1.0, 4.0, 0.5, 0.8)
    z = theory.cooling_rates([1.0, g], [1.0, 4.0], [0.5, 0.5], 0.8)
    assert z[0] == pytest.approx(z[1], rel=1e-12)
    assert theory.hcs_temperature_ratio(1.0, 4.0, 0.5, 1.0) == 1.0
    # heavier species hotter, more so the more inelastic
    assert 1.0 < theory.hcs_temperature_ratio(1.0, 4.0, 0.5, 0.9) < g
    assert theory.hcs_temperature_ratio(1.0, 1.0, 0.5, 0.7) == pytest.approx(1.0, rel=1e-12)


def test_cooling_rates_against_monte_carlo_collision_integral():
    """ζ_i = −(1/T_i) Σ_j x_j ∫dφ ⟨Θ(g·n) (g·n) ΔE_i⟩ over Maxwellians (n χ σ = 1)."""
    rng = np.random.default_rng(12345)
    m = np.array([1.0, 4.0])
    x = np.array([0.4, 0.6])
    T = np.array([1.0, 1.5])
    a = 0.7
    S = 400_000
    z = np.zeros(2)
    for i in range(2):
        for j in range(2):
            vi = rng.normal(0.0, math.sqrt(T[i] / m[i]), (S, 2))
            vj = rng.normal(0.0, math.sqrt(T[j] / m[j]), (S, 2))
            ph = rng.uniform(0.0, 2 * math.pi, S)
            nv = np.stack([np.cos(ph), np.sin(ph)], axis=1)
            gn = np.sum((vi - vj) * nv, axis=1)
            w = np.where(gn > 0, gn, 0.0)
            mu = m[j] / (m[i] + m[j])
            vi2 = vi - (mu * (1 + a) * gn)[:, None] * nv
            dE = 0.5 * m[i] * (np.sum(vi2**2, axis=1) - np.sum(vi**2, axis=1))
            z[i] -= x[j] * 2 * math.pi * np.mean(w * dE) / T[i]
    assert np.allclose(z, theory.cooling_rates(T, m, x, a), rtol=0.02)


def test_ks_uniform():
    u = (np.arange(1000) + 0.5) / 1000
    assert theory.ks_uniform(u) == pytest.approx(0.0005)
    assert theory.ks_uniform(np.full(10, 0.3)) == pytest.approx(0.7)


def test_bad_sizes_refused():
    assert cli_main(["worktime", "--sizes", '{"gas": {"memberz": 3}}']) == 2
    assert cli_main(["worktime", "--experiments", "gas,nope"]) == 2


# ----------------------------------------------------------------------------- quick report


def test_quick_report_writes_three_files(report):
    for k in ("nc", "md", "png"):
        assert report[k].stat().st_size > 0
    assert report["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = report["md"].read_text()
    assert "| experiment | knob | value | error measure | error | ± | wall s |" in md
    rows = [ln for ln in md.splitlines() if ln.startswith("| ") and "---" not in ln]
    for e in ("scattering", "gas", "mixture", "energy", "haff xi=0.9", "hcs xi=0.8", "crater"):
        assert any(r.startswith(f"| {e} ") for r in rows), e
    for r in rows:  # a | inside a cell is escaped, so every row has 8 separators
        assert r.replace("\\|", "").count("|") == 8, r


def test_dataset_has_documented_variables(report):
    import engine

    ds = report["ds"]
    for v in DOCUMENTED:
        assert v in ds, v
        assert ds[v].attrs["units"] and ds[v].attrs["long_name"], v
        if ds[v].dtype.kind == "f":  # every measured error is a number
            assert np.isfinite(ds[v].values).any(), v
    a = ds.attrs
    assert a["quick"] == 1
    for e in W.EXPERIMENTS:
        assert a[f"seed_{e}"] == W.SEED + W.SEED_OFFSETS.get(e, 0)
    assert a["engine_version"] == engine.__version__
    assert a["engine_source_hash"] == engine.source_hash()
    assert json.loads(a["sizes"]) == W.resolve_sizes(quick=True)
    # the knob values are the quick sizes', and every error has them as its dimension
    sz = W.resolve_sizes(quick=True)
    assert ds.gas_K.values.tolist() == sz["gas"]["K"]
    assert ds.haff_N.values.tolist() == sz["haff"]["N"]
    assert ds.crater_tc.values.tolist() == sz["crater"]["tc"]
    assert ds.gas_ks.dims[0] == "gas_K"
    # wall seconds positive and finite where the errors are
    for v in ds.data_vars:
        if v.endswith("wall_seconds"):
            w = ds[v].values
            assert np.all(np.isfinite(w) & (w > 0)), v


def test_energy_conserved_at_every_size(report):
    err = report["ds"].energy_rel_error.values
    assert err.size >= 3
    assert np.all(err < 1e-10), err


def test_ks_distance_falls_from_half_to_twenty_collisions(report):
    ds = report["ds"]
    ks = ds.gas_ks.sel(gas_K=0.5).item(), ds.gas_ks.sel(gas_K=20).item()
    floor = ds.gas_ks_floor.sel(gas_K=20).item()
    # at K = 0.5 most speeds are still 1: D ≈ 0.4; at K = 20 D is at the sampling floor
    # (P(D > 3 × its mean) < 1e-6 for a sample of the law itself)
    assert ks[0] > 0.2
    assert ks[1] < 3 * floor
    assert ks[1] < 0.25 * ks[0]
    mks = ds.mix_ks.sel(mix_K=20).values.max(), ds.mix_ks.sel(mix_K=0.5).values.min()
    assert mks[0] < 0.25 * mks[1]


def test_scattering_matches_two_body_law(report):
    ds = report["ds"]
    assert np.all(ds.scat_max_error_two_body.values < 1e-12)
    # the m1 → ∞ law differs by the finite mass ratio m2/m1 = 1e-6
    assert np.all(ds.scat_max_error_exact.values < 2e-6)
    assert np.all(ds.scat_max_error_exact.values > 1e-7)


#: deviation of ⟨T⟩ from Haff's law over t ≤ 3τ at φ = 0.1 that Enskog's theory leaves out
#: (velocity correlations), measured at the full sizes (8 members, N = 300 … 10⁴): 6 % at
#: ξ = 0.9, 10 % at ξ = 0.8; one point more for that measurement's own error
HAFF_SYSTEMATIC = {0.9: 0.07, 0.8: 0.11}
#: the Maxwellian approximation's floor for γ = T_heavy/T_light (Garzó & Dufty), measured at
#: the full sizes: within 0.7 % at ξ = 0.9, 2.6–3.8 % at ξ = 0.8
GD_SYSTEMATIC = {0.9: 0.01, 0.8: 0.04}


def test_haff_law_within_its_known_deviation(report):
    ds = report["ds"]
    r = ds.haff_T_ratio.values
    assert np.allclose(r[..., 0], 1.0, atol=1e-12)  # T0 = 1 exactly at t = 0
    for a, xi in enumerate(ds.haff_xi.values):
        dev = ds.haff_deviation_few.values[a]
        noise = ds.haff_noise.values[a]  # max standard error over t
        assert np.all(dev < HAFF_SYSTEMATIC[float(xi)] + 3 * noise), (xi, dev, noise)
        # T falls more slowly than the law (the sign of the deviation), at the largest N
        t = ds.haff_t.values
        late = (t > 1.0) & (t <= 3.0)
        assert r[a, -1, late].mean() > 1.0, (xi, r[a, -1])
    # at ξ = 1 the collision frequency is Enskog's with Henderson's g(σ), to 4 standard errors
    om, om_sem = ds.haff_omega_ratio.values, ds.haff_omega_ratio_sem.values
    assert np.all(np.abs(om - 1.0) < 0.005 + 4 * om_sem), (om, om_sem)


def test_mixture_cooling_matches_garzo_dufty(report):
    ds = report["ds"]
    for a, xi in enumerate(ds.hcs_xi.values):
        gamma_th = float(ds.hcs_gamma_theory.values[a])
        assert gamma_th == pytest.approx(theory.hcs_temperature_ratio(1.0, 4.0, 0.5, xi), rel=1e-14)
        err = ds.hcs_rel_error.values[a]
        rel_sem = ds.hcs_gamma_sem.values[a] / ds.hcs_gamma.values[a]
        assert np.allclose(err, np.abs(ds.hcs_gamma.values[a] / gamma_th - 1.0), rtol=1e-12)
        assert np.all(err < GD_SYSTEMATIC[float(xi)] + 3 * rel_sem), (xi, err, rel_sem)
        assert np.all(ds.hcs_gamma.values[a] > 1.0)  # heavy disks hotter


def test_crater_stop_reasons(report):
    ds = report["ds"]
    k = json.loads(ds.attrs["sizes"])["crater"]["tc_members"]
    reasons = dict(zip(ds.crater_tc.values, ds.crater_tc_stop_reasons.values))
    # without the TC model every member collapses; with t_c ≥ 1e-7 every one runs down
    assert reasons[0.0] == f"inelastic_collapse:{k}"
    for tc in (1e-7, 1e-6, 1e-4):
        assert reasons[tc] == f"energy_fraction:{k}"

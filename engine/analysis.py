"""Theory and measures that the scenes and the figures compare against.

Everything here is plain numpy (no scipy: the engine's run-time dependencies stay numpy,
numba, xarray and netCDF4).

Speeds in two dimensions
------------------------
The seed paper prints the three-dimensional Maxwell–Boltzmann law (its eq. 1,
f(v) = 4π (m/2πkT)^{3/2} v² exp(−mv²/2kT)) for what is a two-dimensional gas.  In 2D the
velocity components are independent normals of variance kT/m, so the speed is
Rayleigh-distributed (a chi distribution with two degrees of freedom: the derivation of the
3D law with the 2D shell measure 2πv dv in place of 4πv² dv):

    f(v) = (m v / kT) exp(−m v² / 2kT),        F(v) = 1 − exp(−m v² / 2kT),
    ⟨v⟩ = √(π kT / 2m),  ⟨v²⟩ = 2kT/m,  ⟨E⟩ = ⟨½ m v²⟩ = kT   (equipartition, ½kT per
    degree of freedom).

An isolated gas of N disks keeps its energy, so its temperature is kT = E/N; with two species
every disk has the same ⟨E⟩ = kT at equilibrium, whatever its mass.

Two-body scattering of hard disks
---------------------------------
A light disk (mass m2) hits a disk of mass m1 at rest with impact parameter b; contact
distance R12 = r1 + r2.  In the centre-of-mass frame the relative velocity is reflected
about the normal at contact, so it turns by χ = π − 2 arcsin(b/R12) = 2 arccos(b/R12) for
b < R12 and not at all for b ≥ R12 (Landau & Lifshitz, *Mechanics*, §18, scattering by a
rigid sphere: b = R12 cos(χ/2)).  Back in the lab frame (L&L §16, eq. 16.5, with the
incident and target masses named m2 and m1 here):

    tan θ2 = sin χ / (cos χ + m2/m1)                                  (two-body law)

and for m1 → ∞ this is θ = χ, i.e. b = R12 cos(θ/2), the seed's "exact relationship"
(§3.1).  The two differ by θ_exact − θ_two_body ≈ (m2/m1) sin χ to first order in the mass
ratio: at most 1e-6 at the seed's m1 = 1e6.

Crater size (seed §3.5)
-----------------------
The fraction of bed disks that moved more than 0.1 r (r the bed disks' radius) from where
they started: crater size = (number of affected disks) / (number of disks).
"""

from __future__ import annotations

import math

import numpy as np


# ============================================================================= 2D Maxwell–Boltzmann

def mb_speed_pdf(v, mass=1.0, kT=1.0):
    """2D Maxwell–Boltzmann speed density f(v) = (m v/kT) exp(−m v²/2kT), v ≥ 0 (0 below).

    The Rayleigh law of the speed of a disk whose velocity components are independent normals
    of variance kT/m (see the module doc; it replaces the seed's 3D eq. 1).
    """
    v = np.asarray(v, dtype=np.float64)
    a = mass / kT
    return np.where(v >= 0.0, a * v * np.exp(-0.5 * a * v * v), 0.0)


def mb_speed_cdf(v, mass=1.0, kT=1.0):
    """2D Maxwell–Boltzmann speed distribution F(v) = 1 − exp(−m v²/2kT), v ≥ 0 (0 below)."""
    v = np.asarray(v, dtype=np.float64)
    # -expm1 keeps the digits of F for small v, where 1 − exp(·) would cancel
    return np.where(v >= 0.0, -np.expm1(-0.5 * (mass / kT) * v * v), 0.0)


def mb_mean_speed(mass=1.0, kT=1.0):
    """⟨v⟩ = √(π kT / 2m), the mean of the 2D Maxwell–Boltzmann speed law."""
    return np.sqrt(np.pi * np.asarray(kT, dtype=np.float64) / (2.0 * np.asarray(mass)))


def mb_mean_energy(kT=1.0):
    """⟨E⟩ = ⟨½ m v²⟩ = kT in 2D (equipartition: ½ kT for each of the two degrees of freedom)."""
    return np.asarray(kT, dtype=np.float64) * 1.0


def temperature(mass, vx, vy):
    """kT = E/N = (1/N) Σ ½ m_i v_i²: the temperature of an isolated 2D gas whose total
    kinetic energy E is shared by N disks at equilibrium (⟨E⟩ = kT per disk)."""
    mass = np.broadcast_to(np.asarray(mass, dtype=np.float64), np.shape(vx))
    return float(np.mean(0.5 * mass * (np.asarray(vx) ** 2 + np.asarray(vy) ** 2)))


def ks_distance(speeds, mass=1.0, kT=1.0):
    """Kolmogorov–Smirnov distance D = sup_v |F_n(v) − F(v)| of a speed sample to the 2D
    Maxwell–Boltzmann law F(v) = 1 − exp(−m v²/2kT) (Kolmogorov 1933).

    With the sample sorted, D = max_i max(i/n − F(v_i), F(v_i) − (i−1)/n).  For a sample of
    the law itself √n D follows Kolmogorov's distribution (⟨√n D⟩ ≈ 0.87), so D ≈ 0.87/√n
    is the floor that sampling noise alone gives.
    """
    v = np.sort(np.asarray(speeds, dtype=np.float64).reshape(-1))
    n = v.size
    if n == 0:
        raise ValueError("ks_distance needs at least one speed")
    F = mb_speed_cdf(v, mass, kT)
    i = np.arange(1, n + 1)
    return float(max(np.max(i / n - F), np.max(F - (i - 1) / n)))


def ks_pvalue(d, n, terms=100):
    """Asymptotic P(D_n ≥ d) for a sample of size n from the law itself:
    Q(λ) = 2 Σ_{k≥1} (−1)^{k−1} exp(−2 k² λ²), λ = (√n + 0.12 + 0.11/√n) d
    (Kolmogorov's limit law with Stephens' 1970 finite-n correction; Numerical Recipes §14.3).
    """
    sn = math.sqrt(n)
    lam = (sn + 0.12 + 0.11 / sn) * d
    if lam < 0.2:  # the alternating series converges slowly here and Q is 1 to many digits
        return 1.0
    k = np.arange(1, terms + 1)
    q = 2.0 * np.sum((-1.0) ** (k - 1) * np.exp(-2.0 * k * k * lam * lam))
    return float(min(max(q, 0.0), 1.0))


# ============================================================================= scattering

def theta_exact(b, R12):
    """Infinite-mass scattering law θ = 2 arccos(b/R12) for 0 ≤ b < R12, θ = 0 for b ≥ R12
    (b = R12 cos(θ/2), seed §3.1; Landau & Lifshitz, Mechanics §18).  |b| is used, the law
    being symmetric in the sign of b."""
    q = np.abs(np.asarray(b, dtype=np.float64)) / R12
    return np.where(q < 1.0, 2.0 * np.arccos(np.minimum(q, 1.0)), 0.0)


def theta_two_body(b, R12, m1, m2):
    """Lab-frame deflection of disk 2 (mass m2, moving) off disk 1 (mass m1, at rest):
    θ = atan2(sin χ, cos χ + m2/m1), χ = 2 arccos(b/R12) the centre-of-mass deflection of hard
    disks (0 for b ≥ R12); Landau & Lifshitz, Mechanics eq. 16.5.  θ lies in [0, π].
    (For m1 = m2 at b = 0 disk 2 stops and its angle is undefined; the formula gives 0.)"""
    chi = theta_exact(b, R12)
    return np.arctan2(np.sin(chi), np.cos(chi) + m2 / m1)


def scattering_angle(vx0, vy0, vx, vy):
    """Angle between the initial velocity (vx0, vy0) and the final one (vx, vy), in [0, π]:
    θ = atan2(|v0 × v|, v0 · v) (accurate for small and for near-π angles, unlike arccos)."""
    cross = np.asarray(vx0) * np.asarray(vy) - np.asarray(vy0) * np.asarray(vx)
    dot = np.asarray(vx0) * np.asarray(vx) + np.asarray(vy0) * np.asarray(vy)
    return np.arctan2(np.abs(cross), dot)


# ============================================================================= crater

def displaced(x0, y0, x, y, radius, threshold=0.1):
    """Boolean mask of disks that moved more than ``threshold`` × radius from their start
    (seed §3.5: "affected" if moved more than 0.1 r)."""
    d = np.hypot(np.asarray(x) - np.asarray(x0), np.asarray(y) - np.asarray(y0))
    return d > threshold * np.asarray(radius)


def crater_size(x0, y0, x, y, radius, threshold=0.1):
    """Crater size = (number of bed disks displaced by more than 0.1 r) / (number of bed
    disks), seed §3.5.  Pass the bed disks only (not the projectile)."""
    m = displaced(x0, y0, x, y, radius, threshold)
    if m.size == 0:
        raise ValueError("crater_size needs at least one bed disk")
    return float(np.mean(m))


# ============================================================================= mixtures

def species_means(mass, vx, vy, species, nspecies=None):
    """Per species s: (⟨v⟩_s, ⟨E⟩_s, sem(v)_s, sem(E)_s, n_s), E = ½ m v².

    The standard errors are the sample standard deviation (ddof = 1) over √n_s; they treat
    the disks as independent, which the momentary speeds of a dilute gas nearly are.
    """
    mass = np.asarray(mass, dtype=np.float64)
    v = np.hypot(vx, vy)
    e = 0.5 * mass * v * v
    species = np.asarray(species)
    ns = int(species.max()) + 1 if nspecies is None else int(nspecies)
    out = np.full((5, ns), np.nan)
    for s in range(ns):
        m = species == s
        k = int(m.sum())
        out[4, s] = k
        if k == 0:
            continue
        out[0, s] = v[m].mean()
        out[1, s] = e[m].mean()
        if k > 1:
            out[2, s] = v[m].std(ddof=1) / math.sqrt(k)
            out[3, s] = e[m].std(ddof=1) / math.sqrt(k)
    return out[0], out[1], out[2], out[3], out[4].astype(np.int64)


def equipartition_kT(mass, v0):
    """kT = ⟨½ m v0²⟩ over the disks: the temperature an isolated 2D mixture that started with
    every disk at speed v0 relaxes to (energy conserved, ⟨E⟩ = kT per disk at equilibrium).
    For the seed's half m0 = 1, half 4 m0 at v0 = 1: kT = (0.5 + 2)/2 = 1.25."""
    return float(np.mean(0.5 * np.asarray(mass, dtype=np.float64) * np.asarray(v0) ** 2))


__all__ = ["mb_speed_pdf", "mb_speed_cdf", "mb_mean_speed", "mb_mean_energy", "temperature",
           "ks_distance", "ks_pvalue", "theta_exact", "theta_two_body", "scattering_angle",
           "displaced", "crater_size", "species_means", "equipartition_kT"]

"""Kinetic theory of a granular gas of equal disks: Enskog's collision frequency and Haff's law.

Haff's law (homogeneous cooling, experiment ``haff``)
-----------------------------------------------------
Equal hard disks of diameter σ = 2r and mass m, number density n = N/L², area fraction φ, in a
periodic box with restitution ξ and no mean flow; granular temperature T = ⟨½ m v²⟩ = E/N
(2D: one T per disk, ½ T per degree of freedom).

*Collision frequency.*  A disk meets, relative to another, a strip of width 2σ, so with Enskog's
contact value g(σ) of the pair correlation a disk collides at the rate
ω = n g(σ) · 2σ · ⟨|v12|⟩.  For Maxwellian velocities each component of v12 = v1 − v2 is
normal with variance 2T/m, so |v12| is Rayleigh with ⟨|v12|⟩ = √(π T/m) and

    ω = 2 σ n g(σ) √(π T / m).

*Energy loss.*  A collision with normal relative speed u = v12 · n̂ loses
(1 − ξ²) (μ/2) u² = (1 − ξ²) m u² / 4 (reduced mass μ = m/2).  Collisions are weighted by u:
with the impact parameter b uniform on (−σ, σ), u = |v12| cos α, b = σ sin α, so
⟨u²⟩_coll = ⟨cos² α⟩_b ⟨|v12|³⟩ / ⟨|v12|⟩ = (2/3) · 3 (2T/m) = 4T/m (for a 2D Rayleigh law of
scale s, ⟨v³⟩/⟨v⟩ = 3 s², s² = 2T/m).  Each collision thus takes (1 − ξ²) T from the gas, and a
disk takes part in ω collisions per unit time, each shared by two disks:

    dT/dt = −ζ T,   ζ = (1 − ξ²) ω / 2   (d = 2),   so   dT/dt = −B T^{3/2},
    B = (1 − ξ²) n σ g(σ) √(π / m),

whose solution is Haff's law (Haff 1983, J. Fluid Mech. 134, 401; Brilliantov & Pöschel,
*Kinetic Theory of Granular Gases*, 2004, ch. 7)

    T(t) = T0 / (1 + t/τ)²,   τ = 2 / (B √T0).

(Check: dT/dt = −(2/τ) T0 (1 + t/τ)^-3 = −(2/(τ √T0)) T^{3/2}.)  Collisions per disk up to t:
K(t) = ∫ω dt = ω0 τ ln(1 + t/τ) with ω0 τ = 4/(1 − ξ²).  The contact value is Henderson's
(Mol. Phys. 30, 971, 1975): his equation of state Z = (1 + φ²/8)/(1 − φ)² with Z = 1 + 2φ g(σ)
(2D virial route) gives g(σ) = (1 − 7φ/16)/(1 − φ)².

The runs: N disks at φ placed by random sequential addition, Maxwellian velocities, a short
elastic run (``equilibrate`` collisions per disk) so that the positions are those of an
equilibrium hard-disk fluid rather than of RSA, then the mean velocity removed and the
velocities scaled to T0 = E/N = 1 exactly; the inelastic run is sampled at t/τ on a grid and
T(t)/T_Haff(t) is averaged over the members.  The deviation is max |⟨T⟩/T_Haff − 1| over
t ≤ ``t_few`` τ and over the whole run.  Haff's law holds in the homogeneous state; a large
system (N (1 − ξ²) large) is unstable to shear and density modes (clustering, Goldhirsch &
Zanetti 1993), which make T(t) fall more slowly than Haff's law at late times.  A scan of φ
at fixed N separates density effects from size effects, and a control measures the elastic
collision frequency of the same starts against Enskog's ω (it tests g(σ), the starts and the
engine, leaving inelasticity as the only difference).

*First Sonine correction.*  The cooling state is not Maxwellian: its kurtosis is
a₂ = ⟨c⁴⟩/⟨c⁴⟩_Maxwell − 1 = 16(1 − ξ)(1 − 2ξ²)/(9 + 24d − ξ(41 − 8d) + 30ξ²(1 − ξ))
(van Noije & Ernst, Granular Matter 1, 57 (1998); d = 2), and the cooling rate becomes
ζ = ζ₀ (1 + 3a₂/16), so τ_S = τ/(1 + 3a₂/16) (``haff_tau(..., sonine=True)``); at ξ = 0.9
a₂ = −0.0269 and T(3τ) rises by 0.8 %.

*Temperature relative to the local flow.*  E/N counts the kinetic energy of any mean flow as
heat.  :func:`local_temperature` takes the mass-weighted mean velocity u_c of each cell of a
k × k grid out, T_loc = Σ ½ m |v − u_c|² / Σ_c (n_c − 1) (each cell's mean removes one disk's
two degrees of freedom, so T_loc is unbiased for independent Maxwellian velocities on any
grid); :func:`flow_cells` makes the cells ``FLOW_CELL_MFP`` = 6.5 Enskog mean free paths
λ = 1/(2√2 n σ g(σ)) wide, so the grid is the same in units of λ at every N.

Measured at the full sizes (engine.reports.worktime, φ = 0.1, 150 000 disks per point; ±
one standard error): T/T_Haff at t = 3τ, ξ = 0.9, with T = E/N against τ is 1.033, 1.044,
1.053, 1.056, 1.053 (± 0.002) at N = 300, 600, 1000, 2000, 8000 — it grows with N — and with
the local flow out against τ_S 1.019, 1.021, 1.023, 1.022, 1.018 (± 0.002): the N dependence
is the flow energy of the shear mode, unstable in boxes wider than ≈ 25 λ (Goldhirsch &
Zanetti 1993).  ξ = 0.8: 1.074 … 1.096 (E/N, τ) and 1.035 … 1.044 (local, τ_S).  The part
that remains (≈ 2 % at ξ = 0.9, ≈ 4 % at 0.8) grows with density (1.007, 1.012, 1.021, 1.028
at φ = 0.02, 0.05, 0.1, 0.2, N = 3000) while the elastic collision frequency agrees with
Enskog–Henderson to ≤ 0.5 %: velocity correlations beyond molecular chaos (Pöschel,
Brilliantov & Schwager, IJMPC 13, 1263 (2002); Nakanishi, PRE 67, 010301 (2003); Kawahara &
Nakanishi, cond-mat/0309130).  The flow-subtracted value depends on the grid (N = 300, τ:
1.039, 1.034, 1.030, 1.025, 1.022 on k = 1, 2, 3, 4, 6): the correlations reach over a few
λ, and a finer grid removes part of them.  Over t ≤ 10τ, E/N departs by 5–15 % (ξ = 0.9) and
15–29 % (ξ = 0.8), growing with N (clustering).
"""

from __future__ import annotations

import math

import numpy as np

#: side of the cells on which the local flow is taken out, in Enskog mean free paths
FLOW_CELL_MFP = 6.5


def henderson_g(phi):
    """Contact value of the hard-disk pair correlation, g(σ) = (1 − 7φ/16)/(1 − φ)²
    (Henderson 1975, from Z = (1 + φ²/8)/(1 − φ)² = 1 + 2φ g(σ))."""
    phi = np.asarray(phi, dtype=np.float64)
    return (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2


def enskog_frequency(n, sigma, phi, T, m=1.0):
    """Enskog collision frequency of a disk, ω = 2 σ n g(σ) √(π T/m) (2D hard disks)."""
    return 2.0 * sigma * n * henderson_g(phi) * np.sqrt(np.pi * np.asarray(T) / m)


def haff_B(xi, n, sigma, phi, m=1.0):
    """B of dT/dt = −B T^{3/2}: B = (1 − ξ²) n σ g(σ) √(π/m) (module doc)."""
    return (1.0 - xi * xi) * n * sigma * henderson_g(phi) * math.sqrt(math.pi / m)


def haff_tau(xi, n, sigma, phi, T0=1.0, m=1.0, sonine=False):
    """Haff's time τ = 2/(B √T0), T(t) = T0/(1 + t/τ)²; with ``sonine`` the first Sonine
    correction of the cooling rate, τ_S = τ/(1 + 3a₂/16) (:func:`sonine_factor`)."""
    tau = 2.0 / (haff_B(xi, n, sigma, phi, m) * math.sqrt(T0))
    return tau / float(sonine_factor(xi)) if sonine else tau


def haff_temperature(t, T0, tau):
    """Haff's law T(t) = T0/(1 + t/τ)²."""
    return T0 / (1.0 + np.asarray(t, dtype=np.float64) / tau) ** 2


def sonine_a2(xi, d=2):
    """First non-trivial Sonine coefficient (kurtosis) of the homogeneous cooling state,
    a₂ = 16 (1 − ξ)(1 − 2ξ²) / (9 + 24d − ξ(41 − 8d) + 30 ξ²(1 − ξ))
    (T. P. C. van Noije & M. H. Ernst, Granular Matter 1, 57 (1998), eq. for a₂ in d
    dimensions; d = 2: 16(1 − ξ)(1 − 2ξ²)/(57 − 25ξ + 30ξ²(1 − ξ)), e.g. a₂ = −0.0269 at
    ξ = 0.9, −0.0219 at ξ = 0.8).  It vanishes at ξ = 1 and ξ = 1/√2."""
    xi = np.asarray(xi, dtype=np.float64)
    return (
        16.0
        * (1.0 - xi)
        * (1.0 - 2.0 * xi * xi)
        / (9.0 + 24.0 * d - xi * (41.0 - 8.0 * d) + 30.0 * xi * xi * (1.0 - xi))
    )


def sonine_factor(xi, d=2):
    """The first Sonine correction of the cooling rate, ζ/ζ₀ = 1 + 3a₂/16 (van Noije & Ernst
    1998; Brilliantov & Pöschel 2004, ch. 7): 0.9950 at ξ = 0.9, 0.9959 at ξ = 0.8."""
    return 1.0 + 3.0 * sonine_a2(xi, d) / 16.0


def flow_cells(n_disks, phi, box=1.0, cell_mfp=FLOW_CELL_MFP):
    """Cells per side k of the grid on which the local flow is taken out: cells of side
    ≈ ``cell_mfp`` mean free paths, k = max(1, round(L / (cell_mfp λ))), with the Enskog
    mean free path λ = ⟨|v|⟩/ω = 1/(2√2 n σ g(σ)) of equal disks (σ = 2r, r² = φ L²/(πN))."""
    n = n_disks / (box * box)
    sigma = 2.0 * math.sqrt(phi * box * box / (math.pi * n_disks))
    lam = 1.0 / (2.0 * math.sqrt(2.0) * n * sigma * float(henderson_g(phi)))
    return max(1, int(round(box / (cell_mfp * lam))))


def local_temperature(x, y, vx, vy, mass, box, cells):
    """Temperature relative to the local flow on a ``cells`` × ``cells`` grid (module doc):
    u_c = Σ m v / Σ m over the disks in cell c, and
    T_loc = Σ_i ½ m_i |v_i − u_c(i)|² / Σ_c (n_c − 1)
    (each cell's mean takes one disk's two degrees of freedom, so for independent Maxwellian
    velocities T_loc is unbiased on any grid).  Returns (T_loc, flow energy Σ_c ½ M_c |u_c|²).
    """
    W, H = float(box[0]), float(box[1])
    k = int(cells)
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    vx = np.asarray(vx, dtype=np.float64)
    vy = np.asarray(vy, dtype=np.float64)
    m = np.broadcast_to(np.asarray(mass, dtype=np.float64), x.shape)
    ix = np.minimum((np.mod(x, W) / W * k).astype(np.int64), k - 1)
    iy = np.minimum((np.mod(y, H) / H * k).astype(np.int64), k - 1)
    c = ix * k + iy
    M = np.bincount(c, m, k * k)
    cnt = np.bincount(c, None, k * k)
    safe = np.where(M > 0, M, 1.0)
    ux = np.bincount(c, m * vx, k * k) / safe
    uy = np.bincount(c, m * vy, k * k) / safe
    e = 0.5 * m * ((vx - ux[c]) ** 2 + (vy - uy[c]) ** 2)
    dof = float(np.sum(np.maximum(cnt - 1, 0)))
    if dof <= 0:
        raise ValueError("local_temperature needs a cell with at least two disks")
    return float(e.sum() / dof), float(0.5 * np.sum(M * (ux * ux + uy * uy)))

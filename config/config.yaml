# The paper's five experiments (Lauten, "Event-driven simulations of particles in a box").
#
# Checked against workflow/schemas/config.schema.yaml: an unknown key or a bad value stops the
# workflow before any job runs.  The `params` of an experiment go to its scene unchanged
# (`python -m engine scene NAME --set key=value`, see `python -m engine scene NAME --params`
# for every parameter and its default); the other keys shape the pipeline: ensemble members,
# seeds, sweeps.  Member k of an experiment runs with (seed, member = k): its own random
# stream, the same start whatever else changes.

outdir: results          # everything goes below this folder (cached beds: results/packings)
formats: [png, pdf]      # figure formats (the crater animation is a GIF)
reports: true            # `all` includes rule `reports` (reports.smk); or a mapping of
                         # the reports' settings, e.g. {worktime: {quick: true}}
# The studies beyond the paper are targets of their own, left out of `all` to keep the first
# run short (their cost on 2 cores: docs/performance.md, "The pipeline"):
#   snakemake --cores 2 science    # figure 6b: N = 5000 beds and the fixed-energy mass scan
#   snakemake --cores 2 gravity    # figure 7: craters in beds settled under gravity
# List them here to put them in `all`.
in_all: []

# Figure 1 (paper §3.1): a light disk (r2 = 0.001, m2 = 1, v = (1, 0)) hits a heavy one
# (r1 = 0.1, m1 = 1e6) at rest.  One job runs every impact parameter b: b_inside values
# evenly over [0, R12] (R12 = r1 + r2, both ends included) and b_beyond x R12 (no collision).
scattering:
  b_inside: 41
  b_beyond: [1.01, 1.05, 1.1, 1.2, 1.4]
  params: {r1: 0.1, m1: 1.0e+6, r2: 0.001, m2: 1, v: 1}

# Figure 2 (paper §3.2): 1000 equal disks (m = 1, r = 0.001) at speed 1 in random directions,
# run to 50 collisions per disk (the 2D Maxwell-Boltzmann law is reached after ~10);
# "the system ran 15 times".
gas:
  members: 15
  seed: 1000
  params: {n: 1000, radius: 0.001, v0: 1, mean_collisions: 50}

# Figure 3 (paper §3.3): the same with half the disks (at random) of mass 4 m0; 5 runs.
mixture:
  members: 80           # standard error of <E> per species <= 0.005 (config/README.md)
  seed: 2000
  params: {n: 1000, radius: 0.001, v0: 1, mass_ratio: 4, fraction_heavy: 0.5,
           mean_collisions: 50}

# Figure 4 (paper §3.4): mean kinetic energy of each species over time for each xi (TC model
# with tc where xi < 1), sampled at `samples` times in [0, t_end]; members give error bars.
energy_decay:
  xi: [1, 0.9, 0.8]
  members: 5
  seed: 3000
  params: {n: 1000, radius: 0.001, v0: 1, mass_ratio: 4, fraction_heavy: 0.5, t_end: 20,
           samples: 201, tc: 1.0e-8}

# Figures 5, 6 (paper §3.5): a projectile of mass M = mass_ratio m and radius R = radius_ratio r,
# speed v0 = 5 downward from (0.5, 0.75), hits a bed of n = 1000 disks at rest (phi = 1/2 in
# the lower half, r = (4 pi n)^-1/2) with restitution xi, until 10 % of the energy is left.
# Three one-dimensional sweeps around the paper's point (M = 25 m, R = 5 r, xi = 0.5); the
# point joins every sweep and runs once.  Member k of every sweep point falls into the same
# bed (cached by rule packing under results/packings), so the sweeps compare like with like.
# The projectile must fit between the bed and the lid: R < 0.25, i.e. R/r < 28 at n = 1000.
crater:
  members: 100          # beds per point: standard error of the crater size <= 0.003
  seed: 0
  point: {mass_ratio: 25, radius_ratio: 5, xi: 0.5}
  sweeps:
    mass_ratio: [1, 2, 4, 7, 10, 15, 20, 30, 40, 50]
    radius_ratio: [1, 2, 3, 4, 7, 10, 13, 16, 20, 24, 27]
    xi: [0.1, 0.3, 0.7, 0.9]
    # Beyond the paper (figure 6b, workflow/rules/science.smk; README, "The crater beyond the
    # paper").  The paper's other size, 5000 bed disks: r = (4 pi 5000)^-1/2 = 3.99e-3, the bed
    # 124 r deep, and R/r up to 30 fits (R < 0.25).
    n5000_radius:
      vary: radius_ratio
      values: [1, 2, 3, 5, 7, 10, 13, 16, 20, 24, 27, 30]
      params: {n: 5000}
      members: 18
    n5000_mass:
      vary: mass_ratio
      values: [1, 2, 4, 7, 10, 15, 20, 25, 30, 40, 50, 100]
      params: {n: 5000}
      members: 18
    # fixed energy: 1/2 M v0^2 of the paper's point (M = 25 m, v0 = 5), so v0 = 5 sqrt(25/M)
    # (hard disks without gravity have no time scale: this equals the fixed-speed scan up to
    # the TC contact time, README)
    energy_mass:
      vary: mass_ratio
      values:
        - {mass_ratio: 1, v0: 25.0}
        - {mass_ratio: 2, v0: 17.6776695297}
        - {mass_ratio: 4, v0: 12.5}
        - {mass_ratio: 7, v0: 9.4491118252}
        - {mass_ratio: 10, v0: 7.9056941504}
        - {mass_ratio: 15, v0: 6.4549722437}
        - {mass_ratio: 20, v0: 5.5901699437}
        - {mass_ratio: 25, v0: 5.0}
        - {mass_ratio: 30, v0: 4.5643546459}
        - {mass_ratio: 40, v0: 3.9528470752}
        - {mass_ratio: 50, v0: 3.5355339059}
        - {mass_ratio: 100, v0: 2.5}
      members: 16
  animation: {member: 0, snapshots: 80, fps: 16}   # the GIF: the paper's point
  params: {n: 1000, v0: 5, energy_fraction: 0.1, tc: 1.0e-6}

# Figure 7 (`snakemake --cores 2 gravity`): a projectile (R = 4 r, the bed's density) falls
# into a bed of n disks (1:1.4, half and half) poured and settled under gravity in a box
# periodic in x and W = width r wide; one point per impact energy E / (m g r) (m, r: the small
# disks'), members beds per point, each member of each energy on its own bed (cached under
# results/packings).
gravity_crater:
  members: 8
  seed: 7000
  energies: [100, 316.2278, 1000, 3162.278, 10000]
  independent_beds: true
  params: {n: 2000, width: 150, radius_ratio: 4}

# The gravity study (`snakemake --cores 2 gravity_study`; never in `all`, hours: its cost is
# on the docs' Gravity page): a box 300 r wide (four times the widest crater), 20 beds per
# point, each energy its own beds, three projectile sizes (the sizes at one energy share
# those beds).
gravity_study:
  members: 20
  seed: 9000
  energies: [100, 316.2278, 1000, 3162.278, 10000]
  radius_ratios: [2, 4, 8]
  independent_beds: true
  # an 8 r projectile (M = 64 m) gains about 230 m g r falling from its start (1 r above the
  # highest disk under it) to the mean surface: E = 100 m g r is below that, not a point
  leave_out: [{energy: 100, radius_ratio: 8}]
  params: {n: 4000, width: 300}

# Small sizes for CI and tests, through the same rules as config/config.yaml (which this file
# overrides key by key):  snakemake --cores 2 --configfile config/quick.yaml
# Everything goes to results/quick, so the quick run never replaces the paper's figures.

outdir: results/quick
formats: [png]
reports: {worktime: {quick: true}, stability: {quick: true}}
in_all: [science, gravity]     # at these sizes every study fits in `all`

scattering:
  b_inside: 11
  b_beyond: [1.1]

gas:
  members: 2
  params: {n: 150, mean_collisions: 20}

mixture:
  members: 2
  params: {n: 150, mean_collisions: 20}

energy_decay:
  members: 2
  params: {n: 150, t_end: 10, samples: 51}

# a bed of 200 disks has r = (4 pi 200)^-1/2 = 0.020: the projectile fits for R/r < 12.5
crater:
  members: 2
  sweeps:
    # two values a sweep, the paper's point one of them: four points for the three sweeps
    mass_ratio: [25, 50]
    radius_ratio: [5, 10]
    xi: [0.5, 0.8]
    # the named sweeps of config.yaml at quick sizes (same rules)
    n5000_radius: {vary: radius_ratio, values: [5, 10], params: {n: 500}, members: 2}
    n5000_mass: {vary: mass_ratio, values: [5, 25], params: {n: 500}, members: 2}
    energy_mass:
      vary: mass_ratio
      values: [{mass_ratio: 4, v0: 12.5}, {mass_ratio: 25, v0: 5.0}]
      members: 2
  animation: {member: 0, snapshots: 20, fps: 10}
  params: {n: 200}

# figure 7 at quick sizes: 200 bed disks 40 r wide, two energies, two beds each
gravity_crater:
  members: 2
  energies: [100, 1000]
  params: {n: 200, width: 40, track_samples: 60}

# the gravity study at quick sizes (not in `all`): two sizes, two energies, two beds each
gravity_study:
  members: 2
  energies: [100, 1000]
  radius_ratios: [2, 4]
  leave_out: []
  params: {n: 200, width: 40, track_samples: 60}

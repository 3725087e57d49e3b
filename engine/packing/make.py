"""Make a packing: sizes, labels, positions, velocities, the final check and the
provenance (see :mod:`engine.packing`)."""

from __future__ import annotations

import hashlib
import math
import time

import numpy as np

from ..build import __version__, process_source_hash
from ..cells import closest_pair, outside
from ..errors import InputError
from ..limits import check_memory
from ..state import make_state
from ..tolerances import PACK_BYTES_PER_DISK, WALL_TOL
from .fire import INFLATION, dense_positions
from .request import (
    DEFAULT_TIME_BUDGET,
    VELOCITIES,
    bidisperse_radii,
    check_box,
    check_fit,
    check_region,
    finite,
    integer,
    packing_spec,
)
from .rsa import rsa_positions

GENERATOR = (
    "numpy.random.default_rng(PCG64) on SeedSequence(seed).spawn(4): "
    "positions, size labels, mass labels, velocities"
)


def labels(n, count, rng, assign) -> np.ndarray:
    """Exactly ``count`` of ``n`` labels set to 1: a random subset, or evenly spread."""
    lab = np.zeros(n, dtype=np.int32)
    if count == 0:
        return lab
    if assign == "random":
        lab[rng.permutation(n)[:count]] = 1
    else:
        i = np.arange(n, dtype=np.int64)
        lab[:] = ((i + 1) * count) // n - (i * count) // n
    return lab


def seeded_streams(seed):
    """Independent generators for positions, size labels, mass labels, velocities."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(4)]


def initial_velocities(kind, mass, rng, v0=1.0, kT=1.0):
    """Velocities (vx, vy): ``rest``; ``speed``: v0 (cos θ, sin θ) with θ uniform in [0, 2π)
    (the paper's start); ``maxwell``: each component normal with variance kT/m_i (2D
    Maxwell–Boltzmann, mean kinetic energy kT per disk)."""
    mass = np.asarray(mass, dtype=np.float64)
    n = mass.shape[0]
    if kind not in VELOCITIES:
        raise InputError(f"velocities must be one of {', '.join(VELOCITIES)}, got {kind!r}")
    if kind == "rest":
        return np.zeros(n), np.zeros(n)
    if kind == "speed":
        v0 = finite(v0, "v0")
        if v0 < 0:
            raise InputError(f"v0 must not be negative, got {v0:g}")
        theta = rng.uniform(0.0, 2.0 * np.pi, n)
        return v0 * np.cos(theta), v0 * np.sin(theta)
    kT = finite(kT, "kT")
    if kT < 0:
        raise InputError(f"kT must not be negative, got {kT:g}")
    s = np.sqrt(kT / mass)
    return s * rng.standard_normal(n), s * rng.standard_normal(n)


# ============================================================================= checks


def check_packing(x, y, radius, region, what="packing"):
    """Raise :class:`InputError` unless every disk lies in ``region`` and no two overlap.

    Returns (min pair ratio d_ij/(r_i + r_j) over neighbouring disks, min wall gap ratio
    h_i/r_i); the pair search is :func:`engine.cells.closest_pair`.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    xa, xb, yc, yd = region
    h = np.minimum.reduce([x - xa, xb - x, y - yc, yd - y]) / radius
    out = outside(x, y, radius, region, WALL_TOL * max(xb - xa, yd - yc)) | ~np.isfinite(h)
    if out.any():
        i = int(np.flatnonzero(out)[0])
        raise InputError(
            f"{what}: disk {i} at ({x[i]:.6g}, {y[i]:.6g}) with radius "
            f"{radius[i]:.6g} is not inside the region ({xa:g}, {xb:g}) x "
            f"({yc:g}, {yd:g})"
        )
    if x.shape[0] < 2:
        return math.inf, float(h.min())
    i, j, ratio = closest_pair(x, y, radius, region)
    if i >= 0 and ratio <= 1.0:
        raise InputError(
            f"{what}: disks {i} and {j} overlap (distance {ratio:.12g} of their contact distance)"
        )
    return ratio, float(h.min())


def content_hash(x, y, radius, region) -> str:
    """SHA-256 (hex) of what :func:`check_packing` checks: the region and the float64 bytes
    of x, y and radius.  A packing file records it when made (``content_sha256``), after the
    check passed; a file whose arrays hash to the same value needs no check again."""
    h = hashlib.sha256(b"region,x,y,radius float64 v1")
    h.update(np.asarray(region, dtype=np.float64).tobytes())
    for a in (x, y, radius):
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()


# ============================================================================= packings


def make_packing(
    n,
    phi,
    region=None,
    method="auto",
    seed=0,
    *,
    radii=None,
    time_budget=DEFAULT_TIME_BUDGET,
    **options,
):
    """Make a packing; return (State, attrs), attrs being the provenance for the state file.

    ``options`` as :func:`packing_spec` (box, size_ratio, fraction_large, mass, mass_ratio,
    fraction_heavy, assign, velocities, v0, kT).  ``radii`` (an array) replaces n and the
    size options: with ``phi=None`` the radii are used as given, else scaled by one common
    factor to area fraction phi; ``n`` may then be None.
    """
    t_start = time.perf_counter()
    time_budget = finite(time_budget, "time_budget")
    if time_budget <= 0:
        raise InputError(f"time_budget must be positive, got {time_budget:g} s")
    streams = seeded_streams(integer(seed, "seed", 0))
    if radii is not None:
        radius = np.array(radii, dtype=np.float64).reshape(-1)
        if radius.size == 0 or not np.all(np.isfinite(radius)) or np.any(radius <= 0):
            raise InputError("radii must be a non-empty array of positive finite numbers")
        if n is not None and integer(n, "n (number of disks)", 1) != radius.size:
            raise InputError(f"n = {n} but {radius.size} radii were given")
        n = radius.size
        if options.get("size_ratio", 1.0) != 1.0:
            raise InputError("give either radii or size_ratio, not both")
        box = check_box(options.get("box", (1.0, 1.0)))
        reg = check_region(region, box)
        area = (reg[1] - reg[0]) * (reg[3] - reg[2])
        if phi is not None:
            phi = finite(phi, "phi")
            if phi <= 0:
                raise InputError(f"phi must be positive, got {phi:g}")
            radius = radius * math.sqrt(phi * area / (math.pi * float(np.sum(radius**2))))
        phi_req = float(np.pi * np.sum(radius**2) / area)
        spec = packing_spec(n, phi_req, reg, method, seed, **options)
        check_fit(float(radius.max()), reg)
        large = np.zeros(n, dtype=np.int32)
    else:
        spec = packing_spec(n, phi, region, method, seed, **options)
        r_small, r_large, n_large = bidisperse_radii(
            spec.n, spec.phi, spec.region, spec.size_ratio, spec.fraction_large
        )
        large = labels(spec.n, n_large, streams[1], spec.assign)
        radius = np.where(large == 1, r_large, r_small)
    n = spec.n
    check_memory(n * PACK_BYTES_PER_DISK, f"a packing of {n} disks")
    if spec.method == "rsa":
        x, y, info = rsa_positions(radius, spec.region, streams[0], time_budget, t_start)
        method_info = {"rsa_trials": info["trials"], "rsa_restarts": info["restarts"]}
    else:
        x, y, info = dense_positions(radius, spec.region, streams[0], time_budget, t_start)
        method_info = {
            "dense_inflation": INFLATION,
            "dense_attempts": info["attempts"],
            "dense_jammed_attempts": info["jammed_attempts"],
            "dense_fire_steps": info["fire_steps"],
        }
    n_heavy = int(round(spec.fraction_heavy * n)) if spec.mass_ratio != 1.0 else 0
    heavy = labels(n, n_heavy, streams[2], spec.assign)
    mass = np.where(heavy == 1, spec.mass * spec.mass_ratio, spec.mass)
    species = heavy if spec.mass_ratio != 1.0 else large
    vx, vy = initial_velocities(spec.velocities, mass, streams[3], spec.v0, spec.kT)
    pair_ratio, wall_ratio = check_packing(x, y, radius, spec.region)
    st = make_state(
        x, y, vx, vy, radius, mass, species, spec.box[0], spec.box[1], boundary="walls", check=False
    )
    area = (spec.region[1] - spec.region[0]) * (spec.region[3] - spec.region[2])
    attrs = {
        "made_by": "engine.packing.make_packing",
        "packing_name": spec.name if radii is None else "",
        "n": n,
        "phi": spec.phi,
        "phi_actual": float(np.pi * np.sum(radius**2) / area),
        "region": np.array(spec.region, dtype=np.float64),
        "method": spec.method,
        "seed": spec.seed,
        "radii_given": int(radii is not None),
        "radius_min": float(radius.min()),
        "radius_max": float(radius.max()),
        "size_ratio": spec.size_ratio,
        "fraction_large": spec.fraction_large,
        "n_large": int(large.sum()),
        "mass_light": spec.mass,
        "mass_ratio": spec.mass_ratio,
        "fraction_heavy": spec.fraction_heavy,
        "n_heavy": n_heavy,
        "assign": spec.assign,
        "species_marks": "heavy" if spec.mass_ratio != 1.0 else "large",
        "velocities": spec.velocities,
        "v0": spec.v0,
        "kT": spec.kT,
        "generator": GENERATOR,
        "numpy_version": np.__version__,
        "content_sha256": content_hash(x, y, radius, spec.region),
        "min_contact_ratio": pair_ratio,
        "min_wall_gap_ratio": wall_ratio,
        "generation_seconds": time.perf_counter() - t_start,
        "engine_version": __version__,
        "engine_source_hash": process_source_hash(),
        **method_info,
    }
    return st, attrs

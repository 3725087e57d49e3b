"""The seed paper's five experiments as scenes: build the start, run, write one netCDF file.

A scene is one point of an experiment (one ensemble member, one sweep point): it builds its
start (with :mod:`engine.configs`), runs :func:`engine.run` with only the features it needs,
and returns an :class:`xarray.Dataset` holding what its figure needs plus provenance.  Files
of many members or sweep points are merged by :mod:`engine.merge`.

    from engine import scenes
    ds = scenes.run_scene("gas", n=400, member=3)        # or scenes.gas(n=400, member=3)
    scenes.write_scene("crater", "out.nc", mass_ratio=50)

    python -m engine scene gas --set n=400 --set member=3 --out gas_3.nc
    python -m engine scene crater --params               # list parameters and defaults
    python -m engine show gas_3.nc

========================  =====================================================  ==========
scene                     seed experiment                                        ensemble
========================  =====================================================  ==========
``scattering``            §3.1, fig. 1: θ(b) of a light disk off a heavy one     --
``gas``                   §3.2, fig. 2: speed distribution of 1000 equal disks   15 members
``mixture``               §3.3, fig. 3: speeds of a 1:4 mass mixture             5 members
``energy_decay``          §3.4, fig. 4: ⟨E⟩(t) of the mixture at ξ = 1, 0.9, 0.8  per ξ
``crater``                §3.5, figs. 5–6: crater of a projectile in a bed       sweeps
========================  =====================================================  ==========

Parameters
----------
Every parameter has the paper's default and is overridden by keyword (Python) or
``--set key=value`` (command line); an unknown key or a bad value raises
:class:`engine.errors.InputError` before anything runs (exit status 2, nothing written).
Lists (``b``) are comma-separated numbers or ``start:stop:count`` (numpy.linspace).  Every
scene takes ``seed`` and ``member``; the random generator's seed is
``seed_used = SeedSequence([seed, member]).generate_state(1)[0]`` (:func:`member_seed`), so
members are independent streams and a (seed, member) pair always gives the same start
(the gas, mixture and energy-decay scenes of one pair share positions and directions; the
crater's bed is the cached packing of that seed).

Provenance
----------
Global attributes: ``scene``, every parameter under its own name (``xi_wall`` resolved to
the value used), ``seed``, ``member``, ``seed_used``, ``engine_version``,
``engine_source_hash``, ``git_commit`` (``git rev-parse HEAD`` of the source tree,
``-dirty`` when engine/ differs from it, ``unknown`` outside git), ``wall_seconds`` (event
loops, compilation excluded), ``events``, ``pp_collisions``, ``wall_collisions``,
``energy_error`` = |E_final/E_initial − 1| where no collision dissipates (else
``energy_fraction_final`` = E_final/E_initial), ``stop_reason``, ``created`` (UTC).
Variables carry ``units`` and ``long_name``.  Units are the simulation's reduced units: box
side 1, light-disk mass 1, time such that speeds are box lengths per time unit.

Files are described variable by variable in README.md (section "Scenes").
"""

from __future__ import annotations

from .impact import crater_bed_file
from .params import Param
from .provenance import git_commit, member_seed
from .registry import SCENES, Scene, parse_sets, resolve, run_scene, write_scene
from .show import show
from .speeds import speed_start


def scattering(**kw):
    return run_scene("scattering", **kw)


def gas(**kw):
    return run_scene("gas", **kw)


def mixture(**kw):
    return run_scene("mixture", **kw)


def energy_decay(**kw):
    return run_scene("energy_decay", **kw)


def crater(**kw):
    return run_scene("crater", **kw)


for _name in SCENES:
    globals()[_name].__doc__ = SCENES[_name].func.__doc__


__all__ = [
    "SCENES",
    "Param",
    "Scene",
    "resolve",
    "parse_sets",
    "run_scene",
    "write_scene",
    "member_seed",
    "crater_bed_file",
    "git_commit",
    "show",
    "speed_start",
    "scattering",
    "gas",
    "mixture",
    "energy_decay",
    "crater",
]

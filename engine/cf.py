"""CF-1.8 metadata of every netCDF file the project writes: units, long names, and the global
``Conventions``, ``title``, ``source``, ``history`` and ``references``.

Units
-----
The simulation works in reduced units: lengths in box lengths (the box side is 1 unless a
state says otherwise), masses in mass units (the light disk of a scene has mass 1) and time in
time units (speeds are box lengths per time unit; a scene's disks start at speed ``v0``).
A reduced quantity is a pure number, so its CF ``units`` is ``"1"`` (UDUNITS reads it) and its
``long_name`` says what it is measured in, e.g. ``"x position (in box lengths)"``.  The only
physical units are seconds of wall-clock time (``"s"``) and angles (``"rad"``).

    from engine import cf
    cf.var_attrs(cf.LENGTH, "x position")  # units '1', long_name 'x position (in box lengths)'
    ds.attrs.update(cf.global_attrs("hard-disk scene gas", "engine.scenes", refs=("maxwell",)))

History
-------
``history`` is one line per program that made or changed the file, oldest first, each
``<UTC time>: <command>``; the command is the command line when the file was written by the
``hardisks`` command (:func:`set_command`, called by :func:`engine.cli.main`) and the Python
call otherwise.  A file made from other files (a merge, a continued run) starts with the
history of its input.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import shlex

import netCDF4
import numpy as np

from .build import __version__, process_source_hash

CONVENTIONS = "CF-1.8"


@dataclasses.dataclass(frozen=True)
class Quantity:
    """A kind of quantity: its UDUNITS ``units`` string and the phrase the long name ends
    with (what a reduced, dimensionless value is measured in)."""

    units: str
    phrase: str = ""


LENGTH = Quantity("1", "in box lengths")
VELOCITY = Quantity("1", "in box lengths per time unit")
TIME = Quantity("1", "in time units, in which speeds are box lengths per time unit")
MASS = Quantity("1", "in mass units")
ENERGY = Quantity("1", "in mass units times squared box lengths per time unit")
#: counts, fractions, ratios, flags, indices, seeds
NUMBER = Quantity("1")
SECONDS = Quantity("s", "wall-clock")
ANGLE = Quantity("rad")


def var_attrs(q: Quantity, long_name: str, **extra) -> dict:
    """``units`` and ``long_name`` (ending with what the quantity is measured in) plus extra."""
    name = f"{long_name} ({q.phrase})" if q.phrase else long_name
    return {"units": q.units, "long_name": name, **extra}


# ----------------------------------------------------------------------- references

_REFS = {
    "paper": "O. Lauten, Event-Driven Simulations of Particles in a Box, Department of "
    "Physics, NTNU, Trondheim (the paper this project reproduces)",
    "engine": "M. N. Bannerman, S. Strobl, A. Formella and T. Poeschel, Stable algorithm for "
    "event detection in event-driven particle dynamics, Comput. Part. Mech. 1, 191 "
    "(2014); S. Luding and S. McNamara, How to handle the inelastic collapse of a "
    "dissipative hard-sphere gas with the TC model, Granular Matter 1, 113 (1998); "
    "S. McNamara and W. R. Young, Inelastic collapse in two dimensions, Phys. Rev. E "
    "50, R28 (1994)",
    "scattering": "L. D. Landau and E. M. Lifshitz, Mechanics, 3rd ed., sections 16-18 "
    "(two-body scattering)",
    "maxwell": "2D Maxwell-Boltzmann speed distribution f(v) = (m v / kT) exp(-m v^2 / 2kT); "
    "A. Kolmogorov, G. Ist. Ital. Attuari 4, 83 (1933) (KS distance)",
    "haff": "P. K. Haff, Grain flow as a fluid-mechanical phenomenon, J. Fluid Mech. 134, 401 "
    "(1983); D. Henderson, Mol. Phys. 30, 971 (1975) (2D equation of state)",
    "mixture": "V. Garzo and J. W. Dufty, Homogeneous cooling state for a granular mixture, "
    "Phys. Rev. E 60, 5706 (1999)",
    "packing": "J. Feder, Random sequential adsorption, J. Theor. Biol. 87, 237 (1980); "
    "C. S. O'Hern, L. E. Silbert, A. J. Liu and S. R. Nagel, Phys. Rev. E 68, "
    "011306 (2003); E. Bitzek, P. Koskinen, F. Gaehler, M. Moseler and P. Gumbsch, "
    "Structural relaxation made simple, Phys. Rev. Lett. 97, 170201 (2006)",
}

#: the references of each scene's file (after the paper and the engine)
SCENE_REFS = {
    "scattering": ("scattering",),
    "gas": ("maxwell", "packing"),
    "mixture": ("maxwell", "packing"),
    "energy_decay": ("haff", "packing"),
    "crater": ("packing",),
}


def references(*keys) -> str:
    """The ``references`` attribute: the paper, the engine's algorithms, then the theory
    sources named by ``keys`` (of ``seed, engine, scattering, maxwell, haff, mixture,
    packing``), one per line."""
    out = []
    for k in ("paper", "engine") + tuple(keys):
        if _REFS[k] not in out:
            out.append(_REFS[k])
    return "\n".join(out)


# ----------------------------------------------------------------------------- history

_command: str | None = None


def set_command(argv) -> None:
    """Record the command line (``hardisks ARGS``) that history lines name until
    ``set_command(None)``; called by :func:`engine.cli.main` only."""
    global _command
    _command = None if argv is None else "hardisks " + shlex.join(str(a) for a in argv)


def now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds").replace("+00:00", "Z")


def history_line(what: str) -> str:
    """``<UTC time>: <command line, or what>``."""
    return f"{now()}: {_command if _command is not None else what}"


def history(what: str, previous: str | None = None) -> str:
    """The history of a file made by ``what`` from a file whose history was ``previous``."""
    line = history_line(what)
    prev = (previous or "").rstrip("\n")
    return f"{prev}\n{line}" if prev else line


def source() -> str:
    h = process_source_hash()
    return f"hardisks {__version__} (engine source {h}), event-driven hard disks"


def global_attrs(title: str, what: str, refs=(), previous_history: str | None = None) -> dict:
    """``Conventions``, ``title``, ``source``, ``history`` and ``references`` of a file."""
    return {
        "Conventions": CONVENTIONS,
        "title": title,
        "source": source(),
        "history": history(what, previous_history),
        "references": references(*refs),
    }


def read_history(path) -> str:
    """The ``history`` attribute of a netCDF file ('' when it has none or cannot be read)."""
    try:
        with netCDF4.Dataset(path, "r") as ds:
            return str(getattr(ds, "history", ""))
    except OSError:
        return ""


# ----------------------------------------------------------------------------- checks


def problems(ds, parse_units=None) -> list[str]:
    """What keeps an :class:`xarray.Dataset` (read with ``decode_times=False``) from the
    project's CF profile: a missing global attribute, a variable without ``long_name``, a
    numeric variable without ``units``, and (with ``parse_units``, a callable returning
    whether UDUNITS reads a string) units that do not parse.  Empty when all is well."""
    out = []
    for k in ("Conventions", "title", "history", "references"):
        if not str(ds.attrs.get(k, "")).strip():
            out.append(f"global attribute {k} missing")
    if ds.attrs.get("Conventions") not in (None, CONVENTIONS):
        out.append(f"Conventions is {ds.attrs.get('Conventions')!r}, not {CONVENTIONS!r}")
    for name, v in list(ds.coords.items()) + list(ds.data_vars.items()):
        if not str(v.attrs.get("long_name", "")).strip():
            out.append(f"{name}: no long_name")
        numeric = np.asarray(v.values).dtype.kind in "biuf"
        if numeric and "units" not in v.attrs:
            out.append(f"{name}: no units")
        u = v.attrs.get("units")
        if u is not None and parse_units is not None and not parse_units(str(u)):
            out.append(f"{name}: units {u!r} are not UDUNITS")
    return out


# ------------------------------------------------------- attributes that become variables

#: what the scenes' per-file attributes are, for a merge that turns those that differ
#: between files into variables over the merge dimensions
ATTRIBUTES = {
    "wall_seconds": (SECONDS, "time in the event loops, compilation excluded"),
    "compile_seconds": (SECONDS, "time compiling or loading the kernels"),
    "events": (NUMBER, "events processed"),
    "pp_collisions": (NUMBER, "pair collisions"),
    "wall_collisions": (NUMBER, "wall collisions"),
    "seed_used": (NUMBER, "seed of the member's random generators"),
    "seed": (NUMBER, "base seed of the experiment"),
    "member": (NUMBER, "ensemble member"),
    "energy_error": (NUMBER, "largest |E_final / E_initial - 1| of the runs"),
    "energy_fraction_final": (NUMBER, "E_final / E_initial"),
    "time_final": (TIME, "time at the end of the run"),
    "mean_collisions_final": (NUMBER, "pair collisions per disk at the end of the run"),
    "samples_recorded": (NUMBER, "sample times recorded"),
    "bed_radius": (LENGTH, "radius of the bed disks"),
    "projectile_mass": (MASS, "projectile mass"),
    "projectile_radius": (LENGTH, "projectile radius"),
    "runs": (NUMBER, "engine runs"),
    "frames_same_run": (NUMBER, "1: the frames are of the measured run"),
    "stop_reason": (None, "why the run stopped"),
    "created": (None, "when the file was made (UTC)"),
    "git_commit": (None, "git commit of the engine that made the file"),
    "bed_file": (None, "cached bed the run started from"),
}


def attribute_var_attrs(name: str, numeric: bool) -> dict:
    """``units`` (numbers only) and ``long_name`` of a variable made from the attribute
    ``name`` of each merged file."""
    q, long_name = ATTRIBUTES.get(name, (NUMBER, f"{name} of each merged file (attribute)"))
    if not numeric:
        return {"long_name": long_name}
    return var_attrs(q if q is not None else NUMBER, long_name)

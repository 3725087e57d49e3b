"""Scene parameters: their type, check and default (see :mod:`engine.scenes`)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import InputError

#: default impact parameters of the scattering scene: 0 to 0.12 in steps of 0.001 (R12 = 0.101)
B_DEFAULT = tuple(float(v) for v in np.round(np.linspace(0.0, 0.12, 121), 12))


@dataclasses.dataclass(frozen=True)
class Param:
    """One scene parameter: name, paper default, kind (int, float, floats, float_or_none,
    str), a check on the value (a predicate and the phrase saying what it must be), help."""

    name: str
    default: object
    kind: str
    help: str
    ok: object = None
    must: str = ""

    def convert(self, value, scene):
        """The value as this parameter's type, from a string (``--set``) or a Python value."""
        where = f"scene {scene}: parameter {self.name}"
        text = value if isinstance(value, str) else None
        try:
            if self.kind == "int":
                if isinstance(value, bool):
                    raise ValueError
                f = float(value)
                if not (math.isfinite(f) and f.is_integer()):
                    raise ValueError
                v = int(f)
            elif self.kind == "float":
                if isinstance(value, bool):
                    raise ValueError
                v = float(value)
                if not math.isfinite(v):
                    raise ValueError
            elif self.kind == "float_or_none":
                if value is None or (text is not None and text.strip().lower() in ("", "none")):
                    v = None
                else:
                    v = float(value)
                    if not math.isfinite(v):
                        raise ValueError
            elif self.kind == "floats":
                v = parse_floats(value)
            elif self.kind == "str":
                if not isinstance(value, str) or not value:
                    raise ValueError
                v = value
            else:  # pragma: no cover - a programming error in the tables below
                raise AssertionError(self.kind)
        except (TypeError, ValueError):
            what = {
                "int": "an integer",
                "float": "a finite number",
                "float_or_none": "a finite number or 'none'",
                "floats": "comma-separated finite numbers or start:stop:count",
                "str": "a non-empty string",
            }[self.kind]
            raise InputError(f"{where} must be {what}, got {value!r}") from None
        if self.ok is not None and v is not None and not self.ok(v):
            raise InputError(f"{where} must be {self.must}, got {param_text(v)}")
        return v


def parse_floats(value) -> tuple:
    if isinstance(value, str):
        parts = value.split(":")
        if len(parts) == 3:
            a, b, k = float(parts[0]), float(parts[1]), float(parts[2])
            if not (k.is_integer() and k >= 1):
                raise ValueError
            vals = np.linspace(a, b, int(k))
        else:
            vals = np.array([float(s) for s in value.split(",")])
    else:
        vals = np.atleast_1d(np.asarray(value, dtype=np.float64))
    if vals.ndim != 1 or vals.size == 0 or not np.all(np.isfinite(vals)):
        raise ValueError
    return tuple(float(v) for v in vals)


def param_text(v) -> str:
    if isinstance(v, tuple):
        return (
            ",".join(f"{x:g}" for x in v) if len(v) <= 8 else f"{len(v)} values {v[0]:g}..{v[-1]:g}"
        )
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


POSITIVE = (lambda v: v > 0, "positive")
NONNEG = (lambda v: v >= 0, ">= 0")
UNIT = (lambda v: 0.0 <= v <= 1.0, "in [0, 1]")
OPEN_UNIT = (lambda v: 0.0 < v < 1.0, "in (0, 1)")
COUNT0 = (lambda v: v >= 0, "an integer >= 0")


def P(name, default, kind, help, check=None):
    ok, must = check if check is not None else (None, "")
    return Param(name, default, kind, help, ok, must)


def common_params():
    return [
        P("seed", 0, "int", "base seed of the experiment", COUNT0),
        P("member", 0, "int", "ensemble member (its own random stream)", COUNT0),
    ]


def gas_params(mass_ratio):
    ps = [
        P("n", 1000, "int", "number of disks", (lambda v: v >= 2, "an integer >= 2")),
        P("radius", 0.001, "float", "disk radius r", POSITIVE),
        P("mass", 1.0, "float", "mass m (of the light disks, m0)", POSITIVE),
    ]
    if mass_ratio is not None:
        ps += [
            P("mass_ratio", mass_ratio, "float", "heavy/light mass", (lambda v: v >= 1, ">= 1")),
            P("fraction_heavy", 0.5, "float", "fraction of heavy disks", OPEN_UNIT),
        ]
    ps += [P("v0", 1.0, "float", "initial speed of every disk (random directions)", POSITIVE)]
    return ps

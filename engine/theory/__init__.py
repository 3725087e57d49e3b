"""Theory and measures the scenes, the reports and the figures compare against.

One module per law: :mod:`.maxwell` (the 2D Maxwell–Boltzmann law, temperatures),
:mod:`.scattering` (two-body scattering of hard disks), :mod:`.kinetic` (Enskog's collision
frequency, Haff's law), :mod:`.garzo_dufty` (homogeneous cooling of a binary mixture),
:mod:`.fit` (Kolmogorov–Smirnov goodness of fit) and :mod:`.crater` (crater measures).  Plain
numpy and scipy; no engine import.
"""

from __future__ import annotations

from .crater import crater_size, displaced
from .fit import KS_MEAN, ks_distance, ks_pvalue, ks_uniform
from .garzo_dufty import cooling_rates, hcs_temperature_ratio
from .kinetic import enskog_frequency, haff_B, haff_tau, haff_temperature, henderson_g
from .maxwell import (
    equipartition_kT,
    mb_mean_energy,
    mb_mean_speed,
    mb_speed_cdf,
    mb_speed_pdf,
    species_means,
    temperature,
)
from .scattering import scattering_angle, theta_exact, theta_two_body

__all__ = [
    "mb_speed_pdf",
    "mb_speed_cdf",
    "mb_mean_speed",
    "mb_mean_energy",
    "temperature",
    "species_means",
    "equipartition_kT",
    "ks_distance",
    "ks_pvalue",
    "ks_uniform",
    "KS_MEAN",
    "theta_exact",
    "theta_two_body",
    "scattering_angle",
    "displaced",
    "crater_size",
    "henderson_g",
    "enskog_frequency",
    "haff_B",
    "haff_tau",
    "haff_temperature",
    "cooling_rates",
    "hcs_temperature_ratio",
]

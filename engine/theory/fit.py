"""Goodness of fit: Kolmogorov–Smirnov distances and p-values (scipy.stats)."""

from __future__ import annotations

import math

import numpy as np

from .maxwell import mb_speed_cdf

#: ⟨√n D_n⟩ → √(π/2) ln 2 for a sample of the law itself (mean of Kolmogorov's distribution)
KS_MEAN = math.sqrt(math.pi / 2.0) * math.log(2.0)


def ks_distance(speeds, mass=1.0, kT=1.0):
    """Kolmogorov–Smirnov distance D = sup_v |F_n(v) − F(v)| of a speed sample to the 2D
    Maxwell–Boltzmann law F(v) = 1 − exp(−m v²/2kT) (Kolmogorov 1933), by
    ``scipy.stats.ks_1samp``.

    For a sample of the law itself √n D follows Kolmogorov's distribution (⟨√n D⟩ ≈ 0.87), so
    D ≈ 0.87/√n is the floor that sampling noise alone gives.
    """
    from scipy import stats

    v = np.asarray(speeds, dtype=np.float64).reshape(-1)
    if v.size == 0:
        raise ValueError("ks_distance needs at least one speed")
    return float(stats.ks_1samp(v, mb_speed_cdf, args=(mass, kT), method="asymp").statistic)


def ks_pvalue(d, n):
    """P(D_n ≥ d) for a sample of size n from the law itself: the exact distribution of the
    one-sample KS statistic (``scipy.stats.kstwo``; Simard & L'Ecuyer 2011), which tends to
    Kolmogorov's Q(√n d) = 2 Σ_{k≥1} (−1)^{k−1} exp(−2 k² n d²) for large n."""
    from scipy import stats

    return float(stats.kstwo.sf(d, n))


def ks_uniform(u):
    """Kolmogorov–Smirnov distance of a sample u (already put through the law's CDF) to the
    uniform law on [0, 1] (``scipy.stats.ks_1samp``)."""
    from scipy import stats

    u = np.asarray(u, dtype=np.float64).reshape(-1)
    return float(stats.ks_1samp(u, stats.uniform.cdf, method="asymp").statistic)

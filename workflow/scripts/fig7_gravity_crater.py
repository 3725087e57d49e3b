"""Figure 7: craters under gravity against the impact energy E / (m g r), per projectile size.

Four panels, log-log: crater width, crater depth, excavated area and the projectile's
penetration depth, in units of r (area in r²; engine.theory.gravity_crater).  Per projectile
size R (the sizes set a little apart in E so that their beds do not hide each other): small
dots, the single beds; points, the mean over beds with its standard error (members whose
crater is not resolved left out, their count written beside the point); filled points are in
the fit, open ones are not (after saturation, or with a member unresolved); a solid line over
the fitted energies, the power law fitted before saturation, with its exponent ± standard
error (from the points' errors), χ²/dof and p in the legend (engine.scenes.gravity_sweep,
read from the merged file; the points of the fit by its own fit_points).  Guides, through the
first fitted size's middle: the 2D lifting argument (width and depth ∝ E^1/3, area ∝ E^2/3),
the 2D strength law (E^1/2, area ∝ E) and the 3D laboratory law D ∝ E^1/4 (Uehara et al.
2003, Walsh et al. 2003); the penetration against Uehara's d ∝ H^1/3.

The log (the rule's log file) gets the fits as a Markdown table: per measure and size the
exponent b ± its standard error from the points' errors, that error scaled by √(χ²/dof) when
χ²/dof > 1, the fitted energies, χ²/dof and p, the fit of every usable point's χ²/dof and p,
and b's distance from 1/3, 1/2 and 1/4 in (scaled) standard errors (the area's from 2/3, 1
and 1/2; the penetration's from 1/3, 1/2 and Uehara's 1/3)."""

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    import numpy as np
    import plotting as P
    import xarray as xr

    from engine.scenes.gravity_crater import FIT_MEASURES
    from engine.scenes.gravity_sweep import fit_points, member_stats
    from engine.theory.gravity_crater import AXIS_LABELS

    #: slopes of the guides per measure
    GUIDES = {
        "crater_width": ((1 / 3, "E^1/3 (2D lifting)"), (1 / 2, "E^1/2 (2D strength)"),
                         (1 / 4, "E^1/4 (3D)")),
        "crater_depth": ((1 / 3, "E^1/3 (2D lifting)"), (1 / 2, "E^1/2 (2D strength)"),
                         (1 / 4, "E^1/4 (3D)")),
        "crater_area": ((2 / 3, "E^2/3 (2D lifting)"), (1.0, "E (2D strength)")),
        "penetration_depth": ((1 / 3, "E^1/3 (Uehara, 3D)"),),
    }  # fmt: skip
    STYLES = ("--", "-.", ":")
    #: the laws the log compares each exponent with: lifting, strength (2D), 3D
    LAWS = {"crater_area": (2 / 3, 1.0, 1 / 2), "penetration_depth": (1 / 3, 1 / 2, 1 / 3)}
    rows = [
        "| measure | R / r | b | s.e. | s.e. × √(χ²/dof) | E fitted | χ²/dof | p | all: χ²/dof |"
        " all: p | (b − lift)/s.e. | (b − strength)/s.e. | (b − 3D)/s.e. |",
        "|---" * 13 + "|",
    ]

    P.setup()
    import matplotlib.pyplot as plt

    ds = xr.load_dataset(snakemake.input[0])
    E = ds["energy"].values.astype(float)
    radii = ds["radius_ratio"].values.astype(float)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    # the sizes side by side: a factor 1.08 in E between neighbours, centred on E
    shift = 1.08 ** (np.arange(radii.size) - 0.5 * (radii.size - 1))
    fig, axes = plt.subplots(2, 2, figsize=(10.5, 8.2), squeeze=False)
    for ax, m in zip(axes.flat, FIT_MEASURES):
        mid = None
        for i, R in enumerate(radii):
            c = colors[i % len(colors)]
            s = ds[m].sel(radius_ratio=R).transpose("energy", "member").values.astype(float)
            mean, err, cnt = member_stats(s)
            _, fitted = fit_points(s)
            x = E * shift[i]
            ax.plot(np.repeat(x, s.shape[1]), s.ravel(), ".", color=c, alpha=0.3, ms=2.5, zorder=1)
            label = f"R = {R:g} r"
            b = float(ds[f"{m}_exponent"].sel(radius_ratio=R))
            if np.isfinite(b) and fitted.any():
                se = float(ds[f"{m}_exponent_se"].sel(radius_ratio=R))
                A = float(ds[f"{m}_prefactor"].sel(radius_ratio=R))
                chi2 = float(ds[f"{m}_chi2"].sel(radius_ratio=R))
                dof = int(ds[f"{m}_dof"].sel(radius_ratio=R))
                p = float(ds[f"{m}_p"].sel(radius_ratio=R))
                lo, hi = E[fitted].min(), E[fitted].max()
                xx = np.geomspace(lo, hi, 30)
                ax.plot(xx * shift[i], A * xx**b, "-", color=c, lw=1.2)
                label += (
                    f": E^({b:.2f} ± {se:.2f}) for E = {lo:.3g}–{hi:.3g}, "
                    f"χ²/dof = {chi2:.1f}/{dof}, p = {p:.2g}"
                )
                if mid is None:
                    mid = (np.sqrt(lo * hi), A * np.sqrt(lo * hi) ** b)
                scaled = se * np.sqrt(max(1.0, chi2 / dof)) if dof > 0 else np.nan
                dist = [f"{(b - law) / scaled:+.1f}" for law in LAWS.get(m, (1 / 3, 1 / 2, 1 / 4))]
                chi2_all = float(ds[f"{m}_chi2_all"].sel(radius_ratio=R))
                dof_all = int(ds[f"{m}_dof_all"].sel(radius_ratio=R))
                rows.append(
                    f"| {m} | {R:g} | {b:.3f} | {se:.3f} | {scaled:.3f} | {lo:.4g}–{hi:.4g} "
                    f"({int(fitted.sum())}) | {chi2:.2f}/{dof} | {p:.3g} | "
                    f"{chi2_all:.2f}/{dof_all} | {float(ds[f'{m}_p_all'].sel(radius_ratio=R)):.3g}"
                    f" | {' | '.join(dist)} |"
                )
            else:
                label += ": no fit (fewer than 3 points before saturation)"
                rows.append(f"| {m} | {R:g} | no fit |" + " |" * 10)
            ax.errorbar(x[fitted], mean[fitted], yerr=err[fitted], fmt="o", color=c, ms=4,
                        label=label, zorder=3)  # fmt: skip
            rest = ~fitted & np.isfinite(mean)
            ax.errorbar(x[rest], mean[rest], yerr=err[rest], fmt="o", mfc="white", color=c,
                        ms=4, zorder=3)  # fmt: skip
            for e, y, n_un in zip(x, mean, s.shape[1] - cnt):
                if n_un and np.isfinite(y):
                    ax.annotate(f"{n_un} unres.", (e, y), fontsize=7, color=c, xytext=(4, -8),
                                textcoords="offset points")  # fmt: skip
        if mid is not None:
            xx = np.geomspace(E.min(), E.max(), 30)
            for (slope, label), style in zip(GUIDES[m], STYLES):
                ax.plot(xx, mid[1] * (xx / mid[0]) ** slope, style, color="0.35", lw=0.9,
                        label=label)  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("impact energy E / (m g r)")
        ax.set_ylabel(AXIS_LABELS[m])
        ax.legend(loc="upper left", fontsize=6.5)
    n = int(ds.attrs.get("n", 0))
    w = float(ds.attrs.get("width", 0))
    # a seed that differs between energies is a variable of the merge, not an attribute
    indep = "each energy its own beds" if "seed" not in ds.attrs else "the same beds at every E"
    fig.suptitle(
        f"Fig. 7: craters under gravity, {n} disks (1:{float(ds.attrs.get('size_ratio', 1.4)):g})"
        f" settled in a box periodic in x, W = {w:g} r; {ds.sizes['member']} beds per point "
        f"({indep}); filled: in the fit before saturation; open: not",
        fontsize=9,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    P.save(fig, snakemake.output)
    print("\n".join(rows))

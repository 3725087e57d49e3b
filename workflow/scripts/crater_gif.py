"""Animation of one crater impact (the paper's point) from the frames that only the animation
run records (scene crater with snapshots=K): disks to scale, a disk coloured once it has moved
more than 0.1 r from its start; GIF through matplotlib's PillowWriter."""

from logs import logged

snakemake = globals()["snakemake"]

with logged(snakemake):
    import numpy as np
    import plotting as P
    import xarray as xr

    P.setup()
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    ds = xr.load_dataset(snakemake.input[0])
    fx, fy = ds.frame_x.values, ds.frame_y.values
    ft = ds.frame_time.values
    r = ds.radius.values
    proj = ds.is_projectile.values.astype(bool)
    r_bed = float(r[~proj][0])
    x0, y0 = fx[0], fy[0]
    grey = np.array([0.78, 0.78, 0.78, 1.0])
    hit = np.array(plt.get_cmap("tab10")(1))
    black = np.array([0.1, 0.1, 0.1, 1.0])

    fig, ax = plt.subplots(figsize=(4.6, 4.8), dpi=80)
    P.box_axes(ax, float(ds.attrs.get("box_width", 1.0)), float(ds.attrs.get("box_height", 1.0)))
    colors = np.tile(grey, (r.size, 1))
    colors[proj] = black
    coll = P.draw_disks(ax, x0, y0, r, colors, edgecolors="none")
    title = ax.set_title("")
    affected = np.zeros(r.size, bool)

    def frame(k):
        moved = np.hypot(fx[k] - x0, fy[k] - y0) > 0.1 * r_bed
        affected[:] = moved & ~proj
        c = np.tile(grey, (r.size, 1))
        c[affected] = hit
        c[proj] = black
        coll.set_offsets(np.column_stack([fx[k], fy[k]]))
        coll.set_facecolors(c)
        title.set_text(
            f"M = {ds.attrs['mass_ratio']:g} m, R = {ds.attrs['radius_ratio']:g} r, "
            f"ξ = {ds.attrs['xi']:g}: t = {ft[k]:.3f} τ\n"
            f"displaced > 0.1 r: {affected.sum() / (~proj).sum():.3f} of the bed"
        )
        return coll, title

    fig.tight_layout()
    anim = FuncAnimation(fig, frame, frames=fx.shape[0], blit=False)
    anim.save(snakemake.output[0], writer=PillowWriter(fps=int(snakemake.params.fps)))
    plt.close(fig)
    print(f"{fx.shape[0]} frames, t in [{ft[0]:g}, {ft[-1]:g}]")

#!/usr/bin/python3
"""Figures of `shearcell analyze`, laid out like the paper's (Figs. 2-6), from the CSV files
in a run's analysis/ directory.

usage: /usr/bin/python3 tools/plots/plot_analysis.py RUN/analysis
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection
from matplotlib.colors import LogNorm

from plot_common import X_LABEL, num, save, summary, table, title  # noqa: F401


def main(out):
    p = table(os.path.join(out, "profiles.csv"))
    s = summary(os.path.join(out, "summary.toml"))
    x = p["x_d"]

    # nu(x), the paper's Fig. 4.
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ax.errorbar(x, p["nu"], yerr=p["nu_err"], fmt="o-", ms=5, capsize=2, label=r"$\nu(x)$")
    plateau, bw = num(s, "nu_plateau"), num(s, "band_width_density_d")
    if plateau:
        ax.axhline(plateau, color="grey", ls=":", label=f"outer plateau {plateau:.3f}")
    if bw is not None:
        ax.axvline(bw, color="tab:red", ls="--", label=f"band edge (density) {bw:.2f} d")
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(r"packing fraction $\nu$")
    ax.set_title(title(s))
    ax.legend(loc="lower right")
    save(fig, out, "density.png")

    # v_theta/(Omega R), semi-log with the fit, the paper's Fig. 5.
    fig, ax = plt.subplots(figsize=(8, 5.5))
    v, ve = p["v_theta_norm"], p["v_theta_norm_err"]
    ok = v > 0
    ax.errorbar(x[ok], v[ok], yerr=ve[ok], fmt="o", ms=5, capsize=2, label="simulation")
    v0, lam = num(s, "v0"), num(s, "lambda_d")
    if v0 and lam:
        a, b = [float(t) for t in s["fit_range_d"].split(":")]
        xx = np.linspace(0, b, 100)
        ax.plot(xx, v0 * np.exp(-xx / lam), "k--",
                label=rf"$v_0 e^{{-x/\lambda}}$: $v_0$ = {v0:.3f} ± {float(s['v0_err']):.3f}, "
                      rf"$\lambda$ = {lam:.2f} ± {float(s['lambda_d_err']):.2f} d")
    bwv = num(s, "band_width_velocity_d")
    if bwv is not None:
        ax.axvline(bwv, color="tab:red", ls=":", label=f"band width (1% of $v_0$) {bwv:.2f} d")
    ax.set_yscale("log")
    if ok.any():  # a stated floor: bins at rest cannot stretch the axis to 1e-30
        ax.set_ylim(max(1e-4, 0.5 * np.nanmin(v[ok])), 1.5)
    if not (v > 1e-4).any():
        ax.text(0.5, 0.5, r"every bin below $10^{-4}\,\Omega R$: the grains are at rest",
                transform=ax.transAxes, ha="center", fontsize=13, color="dimgrey")
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(r"$v_\theta / (\Omega R)$")
    ax.set_title(title(s))
    ax.legend(loc="upper right", fontsize=11)
    save(fig, out, "velocity.png")

    # S d/(Omega D), the paper's Fig. 5 (bottom).
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ax.errorbar(x, p["spin_norm"], yerr=p["spin_norm_err"], fmt="o-", ms=5, capsize=2)
    ax.axhline(0, color="grey", lw=1)
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(r"spin $S d / (\Omega D)$")
    ax.set_title(title(s))
    save(fig, out, "spin.png")

    # Distributions for 0 < x < 1, semi-log, the paper's Fig. 6.
    d = table(os.path.join(out, "distributions.csv"))
    q = d["quantity"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, name, label in ((axes[0], "v_theta_norm", r"$v_\theta/(\Omega R)$"),
                            (axes[1], "spin_norm", r"$S d / (\Omega D)$")):
        sel = q == name
        mid = 0.5 * (d["lo"][sel] + d["hi"][sel])
        dens = d["density"][sel]
        ax.semilogy(mid[dens > 0], dens[dens > 0], "o-", ms=4)
        ax.set_xlabel(label)
        ax.set_ylabel("probability density")
    fig.suptitle(r"next to the wheel, $0 < x < 1$: " + title(s), fontsize=14)
    save(fig, out, "distributions.png")

    # Joint distribution in grey scale with the no-slip line.
    sel = q == "joint"
    vs = np.unique(d["lo"][sel])
    ss = np.unique(d["lo2"][sel])
    grid = d["density"][sel].reshape(len(vs), len(ss)).T
    fig, ax = plt.subplots(figsize=(7.5, 6))
    pos = grid[grid > 0]
    if pos.size:
        edges_v = np.append(vs, d["hi"][sel].max())
        edges_s = np.append(ss, d["hi2"][sel].max())
        m = ax.pcolormesh(edges_v, edges_s, np.where(grid > 0, grid, np.nan), cmap="Greys",
                          norm=LogNorm(vmin=pos.min(), vmax=pos.max()))
        fig.colorbar(m, ax=ax, label="probability density")
    vv = np.linspace(vs.min(), d["hi"][sel].max(), 10)
    ax.plot(vv, vv - 1, "r--", label=r"no slip: $v_\theta/(\Omega R) = 1 + S d/(\Omega D)$")
    ax.set_xlim(vs.min(), d["hi"][sel].max())
    ax.set_ylim(ss.min(), d["hi2"][sel].max())
    ax.set_xlabel(r"$v_\theta/(\Omega R)$")
    ax.set_ylabel(r"$S d / (\Omega D)$")
    ax.set_title(r"joint distribution, $0 < x < 1$")
    ax.legend(loc="lower right", fontsize=11)
    save(fig, out, "joint.png")

    # Density evolution from the start of shear, the paper's Fig. 2.
    e = table(os.path.join(out, "density_evolution.csv"))
    fig, ax = plt.subplots(figsize=(8, 5.5))
    times = np.unique(e["time_s"])
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(times)))
    for t, c in zip(times, colours):
        sel = e["time_s"] == t
        ax.plot(e["x_d"][sel], e["nu"][sel], "-", color=c, label=f"t = {t:.0f} s")
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(r"packing fraction $\nu$")
    ax.set_title(r"$\nu(x)$ in time, " + rf"$\bar\nu$ = {float(s['nu_check']):.3f}")
    ax.legend(loc="lower right", ncol=2, fontsize=11)
    save(fig, out, "density_evolution.png")

    # The cell at the last frame, disks coloured by v_theta/(Omega R).
    c = table(os.path.join(out, "cell.csv"))
    fig, ax = plt.subplots(figsize=(8.5, 7.5))
    free = c["kind"] == 0
    offsets = np.column_stack([c["x_m"], c["y_m"]])
    col = EllipseCollection(2 * c["radius_m"][free], 2 * c["radius_m"][free], 0, units="xy",
                            offsets=offsets[free], transOffset=ax.transData, cmap="plasma",
                            edgecolors="none")
    col.set_array(np.clip(c["v_theta_norm"][free], 0, 1))
    col.set_clim(0, 1)
    ax.add_collection(col)
    walls = EllipseCollection(2 * c["radius_m"][~free], 2 * c["radius_m"][~free], 0, units="xy",
                              offsets=offsets[~free], transOffset=ax.transData, facecolors="k")
    ax.add_collection(walls)
    lim = 1.05 * np.abs(offsets).max()
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.colorbar(col, ax=ax, label=r"$v_\theta/(\Omega R)$ (clipped to 0..1)")
    ax.set_title(r"the cell at the last frame, " + rf"$\bar\nu$ = {float(s['nu_check']):.3f}")
    save(fig, out, "cell.png")

    if os.path.exists(os.path.join(out, "stress.csv")):
        import plot_mechanics
        plot_mechanics.main(out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

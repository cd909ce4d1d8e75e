#!/usr/bin/python3
"""Profiles of several analysed runs in one figure each (the paper's Figs. 4 and 5: several
nu-bar in one plot), from their analysis/ directories.

usage: /usr/bin/python3 tools/plots/plot_compare.py OUT RUN1/analysis RUN2/analysis ...
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import X_LABEL, summary, table  # noqa: E402

plt.rcParams.update({"font.size": 14, "axes.labelsize": 16, "legend.fontsize": 12,
                     "lines.linewidth": 2})


V_FLOOR = 1e-4  # of Omega R: the velocity plots' lower limit


def main(out, dirs):
    runs = []
    for d in dirs:
        s = summary(os.path.join(d, "summary.toml"))
        runs.append((float(s["nu_check"]), s, table(os.path.join(d, "profiles.csv"))))
    runs.sort(key=lambda r: (r[0], float(r[1]["omega_rad_s"])))
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(runs)))
    for name, col, ylabel, log in (("compare_density.png", "nu", r"packing fraction $\nu$", False),
                                   ("compare_velocity.png", "v_theta_norm", r"$v_\theta/(\Omega R)$", True),
                                   ("compare_spin.png", "spin_norm", r"spin $S d/(\Omega D)$", False)):
        many = len(runs) > 6  # then a colour bar of nu-bar instead of a legend
        fig, ax = plt.subplots(figsize=(9 if many else 8, 5.5))
        nu_lo, nu_hi = runs[0][0], runs[-1][0]
        cmap = plt.cm.viridis
        for (nu, s, p), c in zip(runs, colours):
            y, e = p[col], p[col + "_err"]
            ok = y > 0 if log else np.isfinite(y)
            if many:
                c = cmap(0.9 * (nu - nu_lo) / max(nu_hi - nu_lo, 1e-12))
                ax.plot(p["x_d"][ok], y[ok], "o-", ms=3, lw=1.5, color=c)
            else:
                ax.errorbar(p["x_d"][ok], y[ok], yerr=e[ok], fmt="o-", ms=4, capsize=2, color=c,
                            label=rf"$\bar\nu$ = {nu:.3f}, $\Omega$ = {s['omega_rad_s']} ({s['regime']})")
        if log:
            # A stated range: a member at rest (v below 1e-4 of the wheel's) sits under the
            # floor, and cannot stretch the axis down to its 1e-30s and flatten the others.
            ax.set_yscale("log")
            ax.set_ylim(V_FLOOR, 1.5)
            ax.text(0.01, 0.01, f"floor {V_FLOOR:g}: lower values not shown", transform=ax.transAxes,
                    fontsize=10, color="dimgrey")
        ax.set_xlabel(X_LABEL)
        ax.set_ylabel(ylabel)
        if many:
            sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(nu_lo, nu_lo + (nu_hi - nu_lo) / 0.9))
            fig.colorbar(sm, ax=ax, label=r"global packing fraction $\bar\nu$")
            ax.set_title(f"{len(runs)} runs, " + rf"$\Omega$ = {runs[0][1]['omega_rad_s']} s$^{{-1}}$, "
                         f"t = {runs[0][1]['window_s']} s", fontsize=13)
        else:
            ax.legend(loc="best")
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])

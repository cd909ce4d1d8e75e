#!/usr/bin/python3
"""Figures of a sweep's summary.csv: v0 and lambda against the packing fraction with the
paper's regime boundaries and Table II's labels; for an Omega scan, against Omega.

usage: /usr/bin/python3 tools/plot_sweep.py DIR/summary.csv OUTDIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

plt.rcParams.update({"font.size": 14, "axes.labelsize": 16, "legend.fontsize": 12})
# The paper's regime boundaries (Table II, section 3): sub-critical below 0.793, blocked
# from 0.810 on.
NU_C, NU_B = 0.793, 0.810
MARKERS = {"sub-critical": "v", "shear flow": "o", "blocked": "s"}


def paper_regime(nu):
    return "sub-critical" if nu < NU_C else ("blocked" if nu >= NU_B else "shear flow")


def f(x):
    try:
        return float(x)
    except ValueError:
        return np.nan


def main(path, out):
    rows = [r for r in csv.DictReader(open(path)) if r["regime"]]
    if not rows:
        return
    omegas = sorted({f(r["omega_rad_s"]) for r in rows})
    nus = sorted({round(f(r["nu_check"]), 4) for r in rows})
    fig, axes = plt.subplots(2, 1, figsize=(8.5, 8), sharex=True)
    for ax, key, label in ((axes[0], "v0", r"$v_0$"), (axes[1], "lambda_d", r"$\lambda$ ($d$)")):
        for regime, marker in MARKERS.items():
            sel = [r for r in rows if r["regime"] == regime]
            if sel:
                ax.errorbar([f(r["nu_check"]) for r in sel], [f(r[key]) for r in sel],
                            yerr=[f(r[key + "_err"]) for r in sel], fmt=marker, ms=8, capsize=3,
                            label=f"measured: {regime}")
        ax.axvspan(min(nus + [NU_C]) - 0.002, NU_C, color="tab:blue", alpha=0.08)
        ax.axvspan(NU_B, max(nus + [NU_B]) + 0.002, color="tab:red", alpha=0.08)
        for x in (NU_C, NU_B):
            ax.axvline(x, color="grey", ls="--", lw=1)
        ax.set_ylabel(label)
    axes[0].text(NU_C - 0.001, axes[0].get_ylim()[1], "paper: sub-critical", ha="right", va="top",
                 fontsize=11, color="tab:blue")
    axes[0].text(NU_B + 0.001, axes[0].get_ylim()[1], "paper: blocked", ha="left", va="top",
                 fontsize=11, color="tab:red")
    axes[0].legend(loc="lower right")
    axes[1].set_xlabel(r"global packing fraction $\bar\nu$")
    fig.suptitle("shear band against density (labels: measured; shading: Table II)", fontsize=14)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep_v0_lambda.png"), dpi=110)
    plt.close(fig)
    with open(os.path.join(out, "regimes.txt"), "w") as t:
        t.write("member  nu  measured  table_II\n")
        for r in rows:
            t.write(f"{r['member']}  {f(r['nu_check']):.4f}  {r['regime']}  "
                    f"{paper_regime(f(r['nu_check']))}\n")
    if len(omegas) > 1:
        fig, axes = plt.subplots(2, 1, figsize=(8.5, 8), sharex=True)
        for ax, key, label in ((axes[0], "v0", r"$v_0$"), (axes[1], "lambda_d", r"$\lambda$ ($d$)")):
            for nu in nus:
                sel = sorted([r for r in rows if round(f(r["nu_check"]), 4) == nu],
                             key=lambda r: f(r["omega_rad_s"]))
                ax.errorbar([f(r["omega_rad_s"]) for r in sel], [f(r[key]) for r in sel],
                            yerr=[f(r[key + "_err"]) for r in sel], fmt="o-", capsize=3,
                            label=rf"$\bar\nu$ = {nu:.3f}")
            ax.set_xscale("log")
            ax.set_ylabel(label)
        axes[1].set_xlabel(r"wheel rate $\Omega$ (s$^{-1}$)")
        axes[0].legend()
        fig.suptitle("rate (in)dependence", fontsize=14)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "sweep_omega.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

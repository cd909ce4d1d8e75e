#!/usr/bin/python3
"""Separation of two shearcell runs against time (semi-log), from `shearcell diff --csv`.

usage: /usr/bin/python3 tools/plots/plot_diff.py DIFF.csv OUT.png
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main(csv_path, png_path):
    meta = {}
    header = []
    with open(csv_path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            header.append(line[1:].strip())
            if "=" in line and line.count("=") >= 1:
                key, _, rest = line[1:].partition("=")
                meta[key.strip()] = rest.strip()
    with open(csv_path) as f:
        lines = [l for l in f if not l.startswith("#")]
    names = lines[0].strip().split(",")
    table = np.genfromtxt(lines[1:], delimiter=",", ndmin=2)
    data = {name: table[:, k] for k, name in enumerate(names)}
    t = data["time_s"]
    units = next((h for h in header if h.startswith("units:")), "")
    length = "d" if "position in d " in units else "diameter"
    fig, (ax, ax_rate) = plt.subplots(2, 1, figsize=(8, 8), dpi=120, sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    for col, label, style in (("rms_position_sep", "RMS over free disks", "-"),
                              ("max_position_sep", "largest (one disk)", "--")):
        y = np.atleast_1d(data[col])
        ok = y > 0
        ax.semilogy(t[ok], y[ok], style, lw=2, label=label)
    if "growth_rate_per_s" in meta:
        rate = float(meta["growth_rate_per_s"].split(",")[0])
        fit = meta["growth_rate_per_s"]
        t0, t1 = [float(v) for v in fit.split("fit ")[1].split(" s")[0].split(" to ")]
        y = np.atleast_1d(data["rms_position_sep"])
        sel = (t >= t0) & (t <= t1) & (y > 0)
        if sel.sum() >= 2:
            b = np.mean(np.log(y[sel]) - rate * t[sel])
            tt = np.linspace(t0, t1, 50)
            err = meta.get("growth_rate_err_per_s", "")
            pm = f" ± {float(err):.2g}" if err else ""
            ax.semilogy(tt, np.exp(b + rate * tt), "-", color="k", lw=3, alpha=0.6,
                        label=f"fit $\\propto e^{{\\lambda t}}$ over its steady range: "
                              f"$\\lambda$ = {rate:.3g}{pm} s$^{{-1}}$")
            ax_rate.axhline(rate, color="k", lw=2, alpha=0.6)
            ax_rate.axvspan(t0, t1, color="grey", alpha=0.15, label="fit range")
    if "saturation_time_s" in meta:
        ts = float(meta["saturation_time_s"])
        ax.axvline(ts, color="grey", lw=1)
        ax.text(ts, 0.04, f" saturates\n at {ts:.3g} s", color="dimgrey", fontsize=12,
                transform=ax.get_xaxis_transform(), va="bottom", ha="right")
    if "local_rate_per_s" in data:
        r = np.atleast_1d(data["local_rate_per_s"])
        ok = np.isfinite(r)
        ax_rate.plot(t[ok], r[ok], "o-", ms=3, lw=1, label=r"local $d\ln s/dt$ between frames")
        fin = r[ok]
        if fin.size:
            hi = np.percentile(fin, 98)
            ax_rate.set_ylim(min(0.0, np.percentile(fin, 2)), 1.2 * hi if hi > 0 else 1.0)
        ax_rate.axhline(0, color="grey", lw=1)
        ax_rate.set_ylabel("rate (s$^{-1}$)", fontsize=14)
        ax_rate.legend(fontsize=10, loc="upper right")
    ax_rate.set_xlabel("simulated time $t$ (s)", fontsize=15)
    ax.set_ylabel(f"position separation ({length})", fontsize=15)
    ax.tick_params(labelsize=13)
    ancestry = next((h for h in header if h.startswith("ancestry:")), "")
    ax.set_title("Separation of two trajectories", fontsize=15)
    if ancestry:
        words, lines, line = ancestry.split(), [], ""
        for w in words:
            if len(line) + len(w) > 125:
                lines.append(line)
                line = ""
            line += w + " "
        lines.append(line)
        fig.text(0.01, 0.01, "\n".join(lines[:3]), fontsize=8, color="dimgrey")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=12, loc="center right")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(png_path)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

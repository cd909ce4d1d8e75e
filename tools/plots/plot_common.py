#!/usr/bin/python3
"""What the figures of `shearcell analyze` share (tools/plots/plot_analysis.py and
plot_mechanics.py): the style, the CSV and summary readers, the title and saving."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

plt.rcParams.update({"font.size": 14, "axes.labelsize": 16, "axes.titlesize": 15,
                     "legend.fontsize": 13, "lines.linewidth": 2})
X_LABEL = r"distance from the wheel $x = (r - R)/d$"


def table(path):
    """A CSV with '#' comment lines and one header line, as a dict of columns."""
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    names = lines[0].strip().split(",")
    rows = [l.rstrip("\n").split(",") for l in lines[1:]]
    cols = {}
    for k, n in enumerate(names):
        vals = [r[k] for r in rows]
        try:
            cols[n] = np.array([float(v) if v != "" else np.nan for v in vals])
        except ValueError:
            cols[n] = np.array(vals)
    return cols


def summary(path):
    out = {}
    with open(path) as f:
        for line in f:
            if "=" in line and not line.startswith("#"):
                k, _, v = line.partition("=")
                out[k.strip()] = v.strip().strip('"')
    return out


def num(s, key):
    try:
        return float(s.get(key, ""))
    except ValueError:
        return None


def title(s):
    t0, t1 = (float(t) for t in s["window_s"].split(":"))
    return (rf"$\bar\nu$ = {float(s['nu_check']):.3f}, $\Omega$ = {s['omega_rad_s']} s$^{{-1}}$, "
            rf"t = {t0:.1f}–{t1:.1f} s")


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)



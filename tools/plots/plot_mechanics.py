#!/usr/bin/python3
"""The mechanics figures of `shearcell analyze` (README "Mechanics"), from stress.csv,
wall_series.csv and summary.toml in a run's analysis/ directory: stress.png (the stress
across the gap, mu_eff(x), T(r) against the wheel's torque) and wall_torque.png (the walls'
torques and pressures against time).

usage: /usr/bin/python3 tools/plots/plot_mechanics.py RUN/analysis
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from plot_common import X_LABEL, num, save, summary, table, title


def stress_figure(out, s):
    t = table(os.path.join(out, "stress.csv"))
    x = t["x_d"]
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.2))
    ax = axes[0]
    for key, label in (("sigma_rr", r"$\sigma_{rr}$"), ("sigma_tt", r"$\sigma_{\theta\theta}$"),
                       ("sigma_rt", r"$\sigma_{\theta r}$"), ("pressure", "$p$")):
        ax.errorbar(x, 1e3 * t[key], yerr=1e3 * t[key + "_err"], fmt="o-", ms=4, capsize=2,
                    label=label)
    ax.axhline(0, color="grey", lw=1)
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel("stress (mN/m, compression > 0)")
    ax.legend(loc="upper right")
    ax = axes[1]
    ok = np.isfinite(t["mu_eff"]) & (t["pressure"] > 0)
    ax.errorbar(x[ok], t["mu_eff"][ok], yerr=t["mu_eff_err"][ok], fmt="o-", ms=4, capsize=2,
                label=r"$\mu_{\rm eff} = \sigma_{\theta r}/p$")
    mu_w = num(s, "mu_eff_wheel")
    if mu_w is not None and np.isfinite(mu_w):
        ax.axhline(mu_w, color="tab:red", ls="--", label=f"at the wheel (its walls) {mu_w:.3f}")
    lo, hi = np.nanmin(t["mu_eff"][ok] - t["mu_eff_err"][ok]), np.nanmax(t["mu_eff"][ok] + t["mu_eff_err"][ok])
    ax.set_ylim(min(0.0, lo), max(0.6, hi))  # a stated range: a noisy outer bin cannot flatten it
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(r"effective friction $\mu_{\rm eff}$")
    ax.legend(loc="upper right", fontsize=11)
    ax = axes[2]
    wheel, werr = num(s, "wheel_torque_Nm"), num(s, "wheel_torque_Nm_err")
    xt, ok = t["torque_x_d"], np.isfinite(t["torque_Nm"])
    ax.errorbar(xt[ok], 1e6 * t["torque_Nm"][ok], yerr=1e6 * t["torque_Nm_err"][ok], fmt="o", ms=4,
                capsize=2, label=r"$T(r)$ across the circle $r$")
    ax.plot(xt[ok], 1e6 * t["torque_expected_Nm"][ok], "k-", label="wheel + bottom inside $r$")
    if wheel is not None:
        ax.axhspan(1e6 * (wheel - werr), 1e6 * (wheel + werr), color="tab:red", alpha=0.2,
                   label=f"wheel: {1e6 * wheel:.3g} ± {1e6 * werr:.2g} µN m")
    ax.axhline(0, color="grey", lw=1)
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(r"torque (µN m)")
    res = num(s, "torque_balance_residual")
    ax.set_title(f"largest residual {res:.2g} σ" if res is not None else "")
    ax.legend(loc="lower left", fontsize=11)
    fig.suptitle("stress across the gap: " + title(s), fontsize=15)
    save(fig, out, "stress.png")


def wall_figure(out, s):
    w = table(os.path.join(out, "wall_series.csv"))
    time = w["time_s"]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True)
    ax = axes[0]
    for key, label in (("wheel_torque_Nm", "wheel"), ("ring_torque_Nm", "ring"),
                       ("bottom_torque_Nm", "bottom")):
        ax.plot(time, 1e6 * w[key], "-", lw=1.2, label=label)
    ax.axhline(0, color="grey", lw=1)
    t0, t1 = (float(v) for v in s["window_s"].split(":"))
    in_window = (time >= t0 - 1e-9) & (time <= t1 + 1e-9)
    for a in axes:
        a.axvspan(t0, t1, color="grey", alpha=0.12)

    def window_range(a, keys, scale):
        # The y range the window's values need: the compression's peak would flatten them.
        v = np.concatenate([scale * w[k][in_window] for k in keys])
        v = v[np.isfinite(v)]
        if v.size:
            lo, hi = min(0.0, v.min()), max(0.0, v.max())
            pad = 0.15 * (hi - lo) if hi > lo else 1.0
            a.set_ylim(lo - pad, hi + pad)
    window_range(ax, ("wheel_torque_Nm", "ring_torque_Nm", "bottom_torque_Nm"), 1e6)
    ax.set_ylabel("torque on the grains (µN m)")
    ax.legend(loc="upper left", ncol=3, fontsize=11)
    ax = axes[1]
    for key, label in (("wheel_pressure_N_m", "on the wheel"), ("ring_pressure_N_m", "on the ring")):
        ax.plot(time, 1e3 * w[key], "-", lw=1.2, label=label)
    window_range(ax, ("wheel_pressure_N_m", "ring_pressure_N_m"), 1e3)
    ax.set_ylabel("pressure (mN/m)")
    ax.set_xlabel("time (s); shaded: the analysis window, whose values set the y ranges")
    ax.legend(loc="upper left", ncol=2, fontsize=11)
    fig.suptitle("the walls against time: " + title(s), fontsize=14)
    save(fig, out, "wall_torque.png")


def main(out):
    s = summary(os.path.join(out, "summary.toml"))
    stress_figure(out, s)
    wall_figure(out, s)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

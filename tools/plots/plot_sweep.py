#!/usr/bin/python3
"""Figures of a sweep's summary.csv: v0 and lambda against the packing fraction with the
paper's regime boundaries and Table II's labels; for an Omega scan, against Omega.

usage: /usr/bin/python3 tools/plots/plot_sweep.py DIR/summary.csv OUTDIR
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
COLOURS = {"sub-critical": "tab:blue", "shear flow": "tab:orange", "blocked": "tab:red"}


def eb(ax, x, y, e, **kw):
    """errorbar over the finite points only (a window may have no band width)."""
    x, y, e = (np.asarray(v, dtype=float) for v in (x, y, e))
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.any():
        ax.errorbar(x[ok], y[ok], yerr=np.where(np.isfinite(e[ok]), e[ok], 0.0), **kw)


# The regimes from mechanics (README "Mechanics"), stated before the data. The bottom
# friction can resist the wheel with at most T_slide = mu_b g M R_o (the whole packing
# sliding over the plate at the ring's radius); a wheel that needs more than T_slide is held
# by stress that the packing carries elastically to the ring: blocked (a motor of limit
# T_slide would stall). Sub-critical: the wheel carries under 1e-3 T_slide (no grain
# presses on it); shear flow between.
def mechanical_regime(r):
    t, slide = f(r.get("wheel_torque_Nm", "")), f(r.get("bottom_slide_torque_Nm", ""))
    if not (np.isfinite(t) and np.isfinite(slide) and slide > 0):
        return ""
    return "blocked" if t > slide else ("sub-critical" if t < 1e-3 * slide else "shear flow")


def paper_regime(nu, member=""):
    """Table II's label: by the row's nominal density when the member is named after it
    (nu0810: 0.810, whose built cell has 0.8097), else by the measured one."""
    digits = "".join(c for c in member[2:6]) if member.startswith("nu") else ""
    if len(digits) == 4 and digits.isdigit():
        nu = int(digits) / 1000.0
    return "sub-critical" if nu < NU_C - 1e-9 else ("blocked" if nu >= NU_B - 1e-9 else "shear flow")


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
                eb(ax, [f(r["nu_check"]) for r in sel], [f(r[key]) for r in sel],
                            [f(r[key + "_err"]) for r in sel], fmt=marker, ms=8, capsize=3,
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
    mechanics(rows, out)
    mech = {r["member"]: mechanical_regime(r) for r in rows}
    with open(os.path.join(out, "regimes.txt"), "w") as t:
        t.write("member  nu  kinematics  mechanics  table_II  wheel_torque_Nm\n")
        for r in rows:
            t.write(f"{r['member']}  {f(r['nu_check']):.4f}  {r['regime']}  "
                    f"{mech.get(r['member'], '') or '-'}  {paper_regime(f(r['nu_check']), r['member'])}  "
                    f"{r.get('wheel_torque_Nm', '') or '-'}\n")
    if len(omegas) > 1:
        omega_figure(rows, nus, out)


def omega_figure(rows, nus, out):
    """v0, lambda, the first bin's velocity and the wheel's torque against Omega. A member
    without flow (no fit) is drawn at a stated floor of the log panels, marked."""
    floor_v, floor_t = 1e-4, 1e-8  # of Omega R; N m
    fig, axes = plt.subplots(2, 2, figsize=(13, 8.5), sharex=True)
    panels = ((axes[0, 0], "v0", "v0_err", r"$v_0$", None, 1.0),
              (axes[0, 1], "lambda_d", "lambda_d_err", r"$\lambda$ ($d$)", None, 1.0),
              (axes[1, 0], "first_bin_v_theta_norm", None, r"first-bin $v_\theta/(\Omega R)$", floor_v, 1.0),
              (axes[1, 1], "wheel_torque_Nm", "wheel_torque_Nm_err", "wheel torque (N m)", floor_t, 1.0))
    for ax, key, err, label, floor, scale in panels:
        for nu in nus:
            sel = sorted([r for r in rows if round(f(r["nu_check"]), 4) == nu],
                         key=lambda r: (f(r["omega_rad_s"]), r["window_s"]))
            x = np.array([f(r["omega_rad_s"]) for r in sel])
            y = np.array([f(r.get(key, "")) for r in sel])
            e = np.array([f(r.get(err, "")) for r in sel]) if err else np.zeros_like(y)
            if floor is not None:
                low = ~(y > floor)
                y = np.where(low, floor, y)
                e = np.where(low, 0.0, e)
                ax.set_yscale("log")
                if low.any():
                    ax.plot(x[low], y[low], "v", ms=11, color="tab:blue",
                            label="at rest (below the floor)" if ax is axes[1, 0] else None)
            eb(ax, x, y, e, fmt="o-", capsize=3, label=rf"$\bar\nu$ = {nu:.3f}")
            for r, xi, yi in zip(sel, x, y):
                if r["regime"] == "sub-critical" and floor is None:
                    ax.annotate("sub-critical", (xi, ax.get_ylim()[0]), fontsize=9,
                                color="tab:blue", rotation=90, va="bottom", ha="center")
        ax.set_xscale("log")
        ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel(r"wheel rate $\Omega$ (s$^{-1}$)")
    axes[1, 0].legend(fontsize=10, loc="upper left")
    fig.suptitle("rate (in)dependence: each member's window (the base run at Omega = 0.1 too)",
                 fontsize=14)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep_omega.png"), dpi=110)
    plt.close(fig)


def mechanics(rows, out):
    """The cell as a rheometer against the density: wheel torque, ring pressure, mu_eff at
    the wheel and the mean coordination, with Table II's regimes shaded."""
    rows = [r for r in rows if r.get("wheel_torque_Nm", "") not in ("", None)]
    if not rows:
        return
    rows = sorted(rows, key=lambda r: f(r["nu_check"]))
    nu = np.array([f(r["nu_check"]) for r in rows])
    fig, axes = plt.subplots(2, 2, figsize=(13, 8.5), sharex=True)
    panels = ((axes[0, 0], "wheel_torque_Nm", "wheel_torque_Nm_err", 1e6, r"wheel torque (µN m)", True),
              (axes[0, 1], "ring_pressure_N_m", None, 1e3, r"pressure on the ring (mN/m)", True),
              (axes[1, 0], "mu_eff_wheel", None, 1.0, r"$\mu_{\rm eff}$ at the wheel", False),
              (axes[1, 1], "z_mean", None, 1.0, r"contacts per disk $z$", False))
    for ax, key, err, scale, label, log in panels:
        y = scale * np.array([f(r[key]) for r in rows])
        e = scale * np.array([f(r[err]) for r in rows]) if err else np.zeros_like(y)
        floor = None
        if log:
            pos = y[np.isfinite(y) & (y > 0)]
            if pos.size:
                # Zeros (no grain on the wheel) at a stated floor below the smallest value.
                floor = 0.3 * pos.min()
                zero = np.isfinite(y) & (y <= 0)
                y = np.where(zero, floor, y)
                e = np.where(zero, 0.0, e)
                ax.set_yscale("log")
        for regime, marker in MARKERS.items():  # by the mechanical rule (mechanical_regime)
            sel = np.array([mechanical_regime(r) == regime for r in rows])
            if sel.any():
                eb(ax, nu[sel], y[sel], e[sel], fmt=marker, ms=8, capsize=3, color=COLOURS[regime],
                   label=f"mechanics: {regime}")
        ax.plot(nu, y, "-", color="grey", lw=1, zorder=0)
        if floor is not None and (y == floor).any():
            ax.axhline(floor, color="grey", ls=":", lw=1)
            ax.text(nu.min(), floor * 1.6, "0: no grain presses on the wheel",
                    fontsize=9, color="dimgrey")
        if key == "wheel_torque_Nm":
            slide = scale * np.nanmean([f(r.get("bottom_slide_torque_Nm", "")) for r in rows])
            if np.isfinite(slide):
                ax.axhline(slide, color="tab:red", ls="--", lw=1.2,
                           label=r"$T_{\rm slide} = \mu_b g M R_o$: blocked above")
        ax.axvspan(min(list(nu) + [NU_C]) - 0.002, NU_C, color="tab:blue", alpha=0.08)
        ax.axvspan(NU_B, max(list(nu) + [NU_B]) + 0.002, color="tab:red", alpha=0.08)
        ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel(r"global packing fraction $\bar\nu$")
    axes[0, 0].legend(loc="upper left", fontsize=10)
    fig.suptitle("the cell as a rheometer against density (markers: the mechanical regime; shading: "
                 "Table II's)", fontsize=14)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep_mechanics.png"), dpi=110)
    plt.close(fig)


def relaxation(out):
    """The shear band and the stress in consecutive windows over each long run: is the run
    still relaxing? Each point is a window's mean, its error bar the window's block error;
    windows that `analyze` calls sub-critical are shaded, and their band is not drawn."""
    path = os.path.join(out, "relaxation.csv")
    if not os.path.exists(path):
        return
    rows = list(csv.DictReader(open(path)))
    if not rows:
        return
    col = lambda sel, key, scale=1.0: [scale * f(r.get(key, "")) for r in sel]
    fig, axes = plt.subplots(3, 2, figsize=(13, 11), sharex=True)
    for i, member in enumerate(sorted({r["member"] for r in rows})):
        colour = f"C{i % 10}"
        sel = [r for r in rows if r["member"] == member]
        rot = col(sel, "rotations")
        # Windows start at the compression's end: rotations grow in proportion to t - t_c.
        t_c = f(sel[0]["window_start_s"])
        flowing = [r.get("regime", "") != "sub-critical" for r in sel]
        for r, end, ok in zip(sel, rot, flowing):
            if not ok:
                t0, t1 = f(r["window_start_s"]), f(r["window_end_s"])
                for ax in axes.flat:
                    ax.axvspan(end * (t0 - t_c) / (t1 - t_c), end, color="0.92", zorder=0, lw=0)
        band = [v if ok else np.nan for v, ok in zip(col(sel, "band_width_velocity_d"), flowing)]
        eb(axes[0, 0], rot, band, col(sel, "band_width_velocity_d_err"), fmt="o-", capsize=3,
           color=colour, label="from the velocity")
        eb(axes[0, 0], rot, col(sel, "band_width_density_d"), col(sel, "band_width_density_d_err"),
           fmt="s--", capsize=3, color=colour, mfc="white", label="from the density")
        eb(axes[0, 1], rot, col(sel, "lambda_d"), col(sel, "lambda_d_err"), fmt="o-", capsize=3,
           color=colour)
        log_with_floor(axes[1, 0], rot, col(sel, "first_bin_v_theta_norm"), [0.0] * len(sel),
                       1e-4, fmt="o-", color=colour, label="first bin")
        eb(axes[1, 0], rot, col(sel, "v0"), col(sel, "v0_err"), fmt="s--", capsize=3,
           color=colour, mfc="white", label=r"$v_0$ of the fit")
        log_with_floor(axes[1, 1], rot, col(sel, "wheel_torque_Nm", 1e6),
                       col(sel, "wheel_torque_Nm_err", 1e6), 1e-3, fmt="o-", capsize=3,
                       color=colour)
        log_with_floor(axes[2, 0], rot, col(sel, "ring_pressure_N_m", 1e3),
                       col(sel, "ring_pressure_N_m_err", 1e3), 1e-4, fmt="o-", capsize=3,
                       color=colour)
        eb(axes[2, 1], rot, col(sel, "z_mean"), [0.0] * len(sel), fmt="o-", color=colour)
    labels = ((axes[0, 0], r"band width ($d$)"), (axes[0, 1], r"$\lambda$ ($d$)"),
              (axes[1, 0], r"$v_\theta/(\Omega R)$ at the wheel"),
              (axes[1, 1], "wheel torque (µN m)"), (axes[2, 0], "pressure on the ring (mN/m)"),
              (axes[2, 1], r"contacts per disk $z$"))
    for ax, label in labels:
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1, 0].set_ylim(top=3.0)  # v / (Omega R) <= 1, with room for the legend
    for ax in (axes[0, 0], axes[1, 0], axes[1, 1]):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=10, loc="upper right")
    for ax in axes[2]:
        ax.set_xlabel("wheel rotations at the end of the window")
    members = ", ".join(sorted({r["member"] for r in rows}))
    fig.suptitle(f"relaxation of {members}: consecutive windows (grey: sub-critical)", fontsize=15)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep_relaxation.png"), dpi=110)
    plt.close(fig)


def log_with_floor(ax, x, y, e, floor, **kw):
    """y on a log axis; values at or below `floor` (0: nothing measured) drawn at the floor
    as open triangles, so a window where the quantity vanished cannot flatten the others."""
    x, y, e = (np.asarray(v, dtype=float) for v in (x, y, e))
    low = np.isfinite(y) & (y <= floor)
    eb(ax, x, np.where(low, np.nan, y), e, **kw)
    if low.any():
        ax.plot(x[low], np.full(low.sum(), floor), "v", mfc="white", color=kw.get("color"),
                ms=8, label=f"below {floor:g} (drawn at it)")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.5 * floor)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
    relaxation(sys.argv[2])

#!/usr/bin/python3
"""shearcell and LAMMPS side by side: the same compressed state sheared in both codes
(tools/lammps/cross_check.sh), their profiles v_theta(x), nu(x), spin(x) and the wheel's
torque compared bin by bin against the combined block errors.

usage: compare.py SHEARCELL_RUN OTHER START_CSV OUT_DIR --window T0:T1
  SHEARCELL_RUN  the shearcell run directory (frames with the walls' values)
  OTHER          where LAMMPS ran in.shearcell (free.dump, wheel.dump), or a second
                 shearcell run (e.g. a branch perturbed by 1e-12 d: how far two
                 trajectories of one code part in these statistics, the baseline)
  START_CSV      the state both started from (ids, diameters, masses, walls): final_state.csv
  OUT_DIR        gets cross_check.csv, cross_check.txt and cross_check.png

Both codes' frames go through the same estimators here (centre-binned means in bins of one
small diameter d; nu as the area of the disks centred in a bin over its area), so that what
differs is the physics, not the analysis. Errors: block averages, 10 blocks of the window.
"""
import argparse
import warnings
import csv
import glob
import os
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

BLOCKS = 10


def block_stats(series):
    """Mean over frames and block error, per column of a (frames, bins) array."""
    series = np.asarray(series, dtype=float)
    n = series.shape[0] // BLOCKS * BLOCKS
    blocks = np.nanmean(series[:n].reshape(BLOCKS, -1, *series.shape[1:]), axis=1)
    return np.nanmean(series, axis=0), np.nanstd(blocks, axis=0, ddof=1) / np.sqrt(BLOCKS)


class Cell:
    def __init__(self, start_csv, config):
        rows = list(csv.DictReader(open(start_csv)))
        self.radius = np.array([0.5 * float(r["diameter"]) for r in rows])
        self.mass = np.array([float(r["mass"]) for r in rows])
        self.fixed = np.array([r["fixed"] == "1" for r in rows])
        self.R = config["walls"]["wheel_radius"]
        self.R_o = config["walls"]["ring_radius"]
        self.d = config["disks"]["small_diameter"]
        self.omega = config["shear"]["omega"]
        self.nbins = int(np.ceil((self.R_o - self.R) / self.d))

    def profiles(self, x, y, vx, vy, spin, free):
        """nu, v_theta/(Omega R), S d/(Omega D) per bin for one frame of the free disks."""
        r = np.hypot(x, y)
        b = np.floor((r - self.R) / self.d).astype(int)
        ok = (b >= 0) & (b < self.nbins)
        vt = (x * vy - y * vx) / r / (self.omega * self.R)
        s = spin * self.d / (self.omega * 2 * self.R)
        area = np.pi * self.radius[free] ** 2
        edges = self.R + self.d * np.arange(self.nbins + 1)
        bin_area = np.pi * (np.minimum(edges[1:], self.R_o) ** 2 - edges[:-1] ** 2)
        count = np.bincount(b[ok], minlength=self.nbins).astype(float)
        with np.errstate(invalid="ignore", divide="ignore"):
            nu = np.bincount(b[ok], area[ok], self.nbins) / bin_area
            v = np.bincount(b[ok], vt[ok], self.nbins) / count
            sp = np.bincount(b[ok], s[ok], self.nbins) / count
        return nu, v, sp


def shearcell_frames(run, cell, t0, t1):
    free = ~cell.fixed
    prof, torque, times = [], [], []
    for path in sorted(glob.glob(os.path.join(run, "frames", "segment_*.h5"))):
        with h5py.File(path, "r") as f:
            for k, t in enumerate(f["time_s"][:]):
                if not (t0 - 1e-6 <= t <= t1 + 1e-6):
                    continue
                p, v, w = f["position"][k], f["velocity"][k], f["spin"][k]
                prof.append(cell.profiles(p[free, 0], p[free, 1], v[free, 0], v[free, 1], w[free], free))
                torque.append(f["mechanics"][k][0])  # the wheel's torque on the grains
                times.append(t)
    return prof, torque, times


def lammps_dump(path):
    """Frames of a LAMMPS custom dump: (step, {column: array}) sorted by id."""
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines) and lines[k].startswith("ITEM: TIMESTEP"):
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        data = np.array([l.split() for l in lines[k + 9:k + 9 + n]], dtype=float)
        yield step, dict(zip(cols, data.T))
        k += 9 + n


def lammps_frames(run, cell, t0, t1, t_start, dt):
    free = ~cell.fixed
    prof, torque, times = [], [], []
    wheel = {s: c for s, c in lammps_dump(os.path.join(run, "wheel.dump"))}
    for step, c in lammps_dump(os.path.join(run, "free.dump")):
        t = t_start + step * dt
        if not (t0 - 1e-6 <= t <= t1 + 1e-6):
            continue
        prof.append(cell.profiles(c["x"], c["y"], c["vx"], c["vy"], c["omegaz"], free))
        w = wheel[step]
        torque.append(-np.sum(w["x"] * w["fy"] - w["y"] * w["fx"] + w["tqz"]))
        times.append(t)
    return prof, torque, times


def main():
    warnings.simplefilter("ignore", RuntimeWarning)  # empty outer bins: NaN, not compared
    ap = argparse.ArgumentParser()
    ap.add_argument("shearcell_run")
    ap.add_argument("lammps_dir", metavar="OTHER")
    ap.add_argument("start_csv")
    ap.add_argument("out_dir")
    ap.add_argument("--window", required=True)
    a = ap.parse_args()
    t0, t1 = (float(v) for v in a.window.split(":"))
    with open(os.path.join(a.shearcell_run, "config.toml"), "rb") as f:
        config = tomllib.load(f)
    cell = Cell(a.start_csv, config)
    dt = config["time"]["dt"]
    start_step = round(config["compress"]["duration"] / dt)  # LAMMPS's step 0
    sc = shearcell_frames(a.shearcell_run, cell, t0, t1)
    twin = os.path.isdir(os.path.join(a.lammps_dir, "frames"))
    lm = (shearcell_frames(a.lammps_dir, cell, t0, t1) if twin
          else lammps_frames(a.lammps_dir, cell, t0, t1, start_step * dt, dt))
    other = "shearcell twin" if twin else "LAMMPS"
    x = 0.5 + np.arange(cell.nbins)
    names = ("nu", "v_theta_norm", "spin_norm")
    stats = {}
    for code, (prof, torque, times) in (("shearcell", sc), ("lammps", lm)):
        if len(prof) < 2 * BLOCKS:
            raise SystemExit(f"{code}: {len(prof)} frames in {a.window}: too few")
        arr = np.array(prof)  # frames, 3, bins
        stats[code] = {n: block_stats(arr[:, q, :]) for q, n in enumerate(names)}
        stats[code]["torque"] = block_stats(np.array(torque)[:, None])
        stats[code]["frames"] = len(prof)
    os.makedirs(a.out_dir, exist_ok=True)
    within = compared = 0
    lines = []
    with open(os.path.join(a.out_dir, "cross_check.csv"), "w") as f:
        f.write("quantity,x_d,shearcell,shearcell_err,lammps,lammps_err,z\n")
        for n in names + ("torque",):
            (m1, e1), (m2, e2) = stats["shearcell"][n], stats["lammps"][n]
            for k in range(len(m1)):
                err = np.hypot(e1[k], e2[k])
                z = (m1[k] - m2[k]) / err if err > 0 else np.nan
                if np.isfinite(z):
                    compared += 1
                    within += abs(z) <= 3
                xk = x[k] if n != "torque" else np.nan
                f.write(f"{n},{xk},{m1[k]:.6g},{e1[k]:.3g},{m2[k]:.6g},{e2[k]:.3g},{z:.3g}\n")
    (tw1, te1), (tw2, te2) = stats["shearcell"]["torque"], stats["lammps"]["torque"]
    lines.append(f"window {t0:g}-{t1:g} s: shearcell {stats['shearcell']['frames']} frames, "
                 f"{other} {stats['lammps']['frames']} frames")
    lines.append(f"wheel torque on the grains: shearcell {tw1[0]:.4g} ± {te1[0]:.2g} N m, "
                 f"{other} {tw2[0]:.4g} ± {te2[0]:.2g} N m")
    lines.append(f"bins within 3 combined sigma: {within} of {compared} compared")
    for n in names:
        z = [abs(float(r[6])) for r in csv.reader(open(os.path.join(a.out_dir, "cross_check.csv")))
             if r[0] == n and r[6] not in ("nan", "z")]
        lines.append(f"  {n}: {sum(v <= 3 for v in z)} of {len(z)}")
    with open(os.path.join(a.out_dir, "cross_check.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    figure(a.out_dir, x, stats, t0, t1, config, other)


def figure(out, x, stats, t0, t1, config, other):
    plt.rcParams.update({"font.size": 13, "axes.labelsize": 14, "legend.fontsize": 11})
    fig, axes = plt.subplots(1, 3, figsize=(17, 5))
    for ax, n, label, log in ((axes[0], "nu", r"packing fraction $\nu$", False),
                              (axes[1], "v_theta_norm", r"$v_\theta/(\Omega R)$", True),
                              (axes[2], "spin_norm", r"spin $S d/(\Omega D)$", False)):
        for code, fmt, colour in (("shearcell", "o-", "tab:blue"), ("lammps", "s--", "tab:orange")):
            m, e = stats[code][n]
            ok = np.isfinite(m) & ((m > 0) if (log or n == "nu") else True)  # empty bins: not drawn
            ax.errorbar(x[ok], m[ok], yerr=e[ok], fmt=fmt, ms=4, capsize=2, color=colour,
                        label="shearcell" if code == "shearcell" else
                        ("LAMMPS (pair granular)" if other == "LAMMPS" else other))
        if log:
            ax.set_yscale("log")
            ax.set_ylim(1e-4, 1.5)  # a stated floor: bins at rest cannot flatten the band
        ax.set_xlabel(r"$x = (r - R)/d$")
        ax.set_ylabel(label + (" (area of the disks centred in the bin)" if n == "nu" else ""),
                      fontsize=12 if n == "nu" else 14)
        ax.legend(loc="best")
    (tw1, te1), (tw2, te2) = stats["shearcell"]["torque"], stats["lammps"]["torque"]
    fig.suptitle(rf"the same compressed $\bar\nu$ = 0.804 state, $\Omega$ = {config['shear']['omega']} s$^{{-1}}$, "
                 rf"t = {t0:g}–{t1:g} s; wheel torque: shearcell {1e6 * tw1[0]:.3g} ± {1e6 * te1[0]:.2g}, "
                 rf"{other} {1e6 * tw2[0]:.3g} ± {1e6 * te2[0]:.2g} µN m", fontsize=13)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cross_check.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()

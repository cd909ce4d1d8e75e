#!/usr/bin/python3
"""Figures that survive real data (issue 29): every profile figure of `analyze`, its
comparison and the mechanics figures drawn from a sheared run, the same run at rest (every
velocity 1e-31 of Omega R: a sub-critical member) and a dense one whose band is a single
layer (v = 0.9 in the first bin, 1e-25 beyond), and the axis limits each chose checked: a
member at rest or blocked cannot stretch a log axis to its 1e-30s and flatten the others.

usage: check_plots.py SHEARCELL SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

SRC = sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "tools", "plots"))
import plot_analysis  # noqa: E402
import plot_compare  # noqa: E402
import plot_mechanics  # noqa: E402

failures = []
passed = 0


def check(ok, what):
    global passed
    if ok:
        passed += 1
    else:
        failures.append(what)
        print("FAIL: " + what)


drawn = {}


def capture(fig, out, name):  # plot_analysis.save without the file: keep the axes' limits
    drawn[(out, name)] = [(ax.get_yscale(), ax.get_ylim()) for ax in fig.axes]
    plt.close(fig)


def rewrite_velocity(src, dst, value_of_bin):
    shutil.copytree(src, dst)
    path = os.path.join(dst, "profiles.csv")
    lines = open(path).read().split("\n")
    head = next(k for k, l in enumerate(lines) if l.startswith("x_d,"))
    cols = lines[head].split(",")
    v = cols.index("v_theta_norm")
    for k in range(head + 1, len(lines)):
        if not lines[k]:
            continue
        cells = lines[k].split(",")
        cells[v] = repr(value_of_bin(k - head - 1))
        lines[k] = ",".join(cells)
    open(path, "w").write("\n".join(lines))


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="shearcell-plots-")
    try:
        run = os.path.join(tmp, "run")
        cell = os.path.join(SRC, "tests", "data", "small_cell.toml")
        for args in (["run", cell, "--out", run, "--until", "2.0", "--threads", "1"],
                     ["analyze", run, "--window", "1.2:2", "--no-plots"]):
            p = subprocess.run([binary] + args, capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"{args[0]} failed: {p.stderr}")
        sheared = os.path.join(run, "analysis")
        rest = os.path.join(tmp, "rest")
        dense = os.path.join(tmp, "dense")
        rewrite_velocity(sheared, rest, lambda k: 1e-31)
        rewrite_velocity(sheared, dense, lambda k: 0.9 if k == 0 else 1e-25)
        plot_analysis.save = capture
        plot_mechanics.save = capture
        for d in (sheared, rest, dense):
            plot_analysis.main(d)
            name = os.path.basename(os.path.dirname(d)) if d == sheared else os.path.basename(d)
            scale, (lo, hi) = drawn[(d, "velocity.png")][0]
            check(scale == "log", f"{name}: velocity.png is semi-log")
            check(lo >= 1e-4 and hi <= 1.5, f"{name}: velocity.png's axis {lo:.3g}..{hi:.3g} within 1e-4..1.5")
            for fig in ("stress.png", "wall_torque.png"):
                check((d, fig) in drawn, f"{name}: {fig} drawn")
            mu = drawn[(d, "stress.png")][1]
            check(mu[1][0] >= -1.0 and mu[1][1] <= 5.0, f"{name}: mu_eff axis {mu[1]} stated")
        # The comparison of the three: the velocity axis is the stated one, whatever they hold.
        out = os.path.join(tmp, "compare")
        os.makedirs(out)
        saved = plt.Figure.savefig
        limits = {}

        def keep(fig, path, **kw):
            limits[os.path.basename(path)] = [(ax.get_yscale(), ax.get_ylim()) for ax in fig.axes]
        plt.Figure.savefig = keep
        try:
            plot_compare.main(out, [sheared, rest, dense])
        finally:
            plt.Figure.savefig = saved
        scale, (lo, hi) = limits["compare_velocity.png"][0]
        check(scale == "log" and abs(lo - 1e-4) < 1e-12 and abs(hi - 1.5) < 1e-12,
              f"compare_velocity.png's axis {lo:.3g}..{hi:.3g} is the stated 1e-4..1.5")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"plots: {passed} passed, {len(failures)} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The regime table of a Table II sweep as Markdown (README "The regimes"): per member nu,
Table II's label, the kinematic and the mechanical regime, v0, lambda, both band widths,
the first bin's velocity, the wheel's torque, the ring's pressure, mu_eff at the wheel and
z; with a motor_rows.sh table, the torque-limited wheel's mean rate and stalled fraction.

usage: /usr/bin/python3 tools/plots/regime_table.py SWEEP_DIR [MOTOR_DIR]
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_sweep import f, mechanical_regime, paper_regime  # noqa: E402


def num(v, digits=3):
    x = f(v)
    return "" if x != x else f"{x:.{digits}g}"


def main(sweep, motor=None):
    rows = [r for r in csv.DictReader(open(os.path.join(sweep, "summary.csv"))) if r["regime"]]
    rows.sort(key=lambda r: f(r["nu_check"]))
    motors = {}
    if motor and os.path.exists(os.path.join(motor, "motor.csv")):
        motors = {r["member"]: r for r in csv.DictReader(open(os.path.join(motor, "motor.csv")))}
    head = ["member", "ν̄", "Table II", "kinematics", "mechanics", "v₀", "λ (d)",
            "band v (d)", "band ν (d)", "first-bin v", "wheel torque (µN m)", "ring p (mN/m)",
            "μ_eff wheel", "z"]
    if motors:
        head += ["motor: ω/Ω", "motor: stalled"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        torque = f(r["wheel_torque_Nm"]) * 1e6
        err = f(r["wheel_torque_Nm_err"]) * 1e6
        cells = [r["member"], f"{f(r['nu_check']):.4f}", paper_regime(f(r["nu_check"]), r["member"]),
                 r["regime"], mechanical_regime(r) or "", num(r["v0"]), num(r["lambda_d"]),
                 num(r["band_width_velocity_d"]), num(r["band_width_density_d"]),
                 num(r["first_bin_v_theta_norm"], 2),
                 f"{torque:.3g} ± {err:.2g}" if torque == torque else "",
                 num(str(f(r["ring_pressure_N_m"]) * 1e3)), num(r["mu_eff_wheel"]), num(r["z_mean"])]
        if motors:
            m = motors.get(r["member"])
            omega = f(r["omega_rad_s"])
            cells += [num(str(f(m["wheel_omega_mean_rad_s"]) / omega)) if m else "",
                      num(m["wheel_stalled_fraction"]) if m else ""]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])

#!/usr/bin/python3
"""Plot `shearcell accuracy` results: error against wall time per simulated second, one
curve per integrator. Usage: /usr/bin/python3 tools/plots/plot_accuracy.py DIR/accuracy.csv [OUT.png]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

path = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + ".png"
rows = list(csv.DictReader(open(path)))
panels = [("restitution_error", "restitution, relative error"),
          ("contact_duration_error", "contact duration, relative error"),
          ("energy_error", "undamped gas, max |dE/E|"),
          ("position_error_d", "shear cell, RMS position error / d"),
          ("profile_error", "shear cell, max |d v_theta/(Omega R)|")]
fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 3.6))
for ax, (key, title) in zip(axes, panels):
    for integrator in sorted({r["integrator"] for r in rows}):
        pts = sorted((float(r["wall_s_per_sim_s"]), float(r[key]), float(r["steps_per_contact"]))
                     for r in rows if r["integrator"] == integrator)
        ax.loglog([p[0] for p in pts], [max(p[1], 1e-16) for p in pts], "o-", label=integrator)
        for x, y, spc in pts:
            ax.annotate(f"t_c/{spc:.0f}", (x, max(y, 1e-16)), fontsize=6)
    ax.set_xlabel("wall time per simulated second [s]")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend()
fig.tight_layout()
fig.savefig(out, dpi=120)
print(out)

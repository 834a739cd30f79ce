#!/usr/bin/env python3
"""Measured vs simulated response per axis, from the CSV teleop-identify writes.

  plot_fit.py FIT.csv FIGURE.png

One column of six axes per side present in the CSV: the haptic side shows the handle twist
V_H (eq. 2), the vehicle side the pose error [e_p; e_R] (eq. 3). The simulation restarts from
the measured state at every segment start, as in the output-error fit.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXES = ["x", "y", "z", "roll", "pitch", "yaw"]
UNITS = {"haptic": ["m/s"] * 3 + ["rad/s"] * 3, "vehicle": ["m"] * 3 + ["rad"] * 3}
TITLES = {"haptic": "haptic: handle twist V_H (eq. 2)", "vehicle": "vehicle: pose error e_p, e_R (eq. 3)"}


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    data = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            d = data.setdefault(row["side"], {"t": [], **{f"{k}_{a}": [] for k in ("meas", "sim") for a in AXES}})
            d["t"].append(float(row["t_s"]))
            for a in AXES:
                for k in ("meas", "sim"):
                    d[f"{k}_{a}"].append(float(row[f"{k}_{a}"]))
    if not data:
        sys.stderr.write(f"plot_fit.py: {argv[1]} has no samples\n")
        return 1
    sides = [s for s in ("haptic", "vehicle") if s in data]
    fig, axs = plt.subplots(6, len(sides), figsize=(7 * len(sides), 12), squeeze=False, sharex="col")
    for c, side in enumerate(sides):
        d = data[side]
        for i, a in enumerate(AXES):
            ax = axs[i][c]
            ax.plot(d["t"], d[f"meas_{a}"], lw=0.8, label="measured")
            ax.plot(d["t"], d[f"sim_{a}"], lw=0.8, ls="--", label="identified model")
            ax.set_ylabel(f"{a} [{UNITS[side][i]}]")
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(TITLES[side])
                ax.legend(loc="upper right", fontsize=8)
        axs[5][c].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

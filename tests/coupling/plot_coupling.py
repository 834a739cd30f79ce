#!/usr/bin/python3
"""Figure of the decoupling evaluation: off-axis ratio per intended axis and method (mean and
std over seeds x trials), on-axis time to speed, and the diagonal task's direction error.

    /usr/bin/python3 plot_coupling.py DIR   (the pyenv python3 lacks matplotlib; DIR holds coupling_segments.csv, coupling_directions.csv from
                            coupling_eval; writes DIR/coupling.png)
"""
import csv
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXES = ["x", "y", "z", "roll", "pitch", "yaw"]


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def mean_std(values):
    if not values:
        return float("nan"), 0.0
    return statistics.fmean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    segs = read(f"{d}/coupling_segments.csv")
    dirs = read(f"{d}/coupling_directions.csv")
    methods = list(dict.fromkeys(r["method"] for r in segs))
    ratio = defaultdict(list)
    tts = defaultdict(list)
    for r in segs:
        key = (r["method"], int(r["axis"]))
        ratio[key].append(float(r["ratio_all"]))
        if float(r["time_to_speed"]) >= 0:
            tts[key].append(float(r["time_to_speed"]))
    angle = defaultdict(list)
    for r in dirs:
        angle[r["method"]].append(float(r["angle_deg"]))

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5), gridspec_kw={"width_ratios": [3, 3, 1.5]})
    width = 0.8 / len(methods)
    for k, m in enumerate(methods):
        xs = [a + (k - (len(methods) - 1) / 2) * width for a in range(6)]
        r = [mean_std(ratio[(m, a)]) for a in range(6)]
        t = [mean_std(tts[(m, a)]) for a in range(6)]
        ax[0].bar(xs, [v[0] for v in r], width, yerr=[v[1] for v in r], label=m, capsize=2)
        ax[1].bar(xs, [v[0] for v in t], width, yerr=[v[1] for v in t], label=m, capsize=2)
    for a, title, unit in ((ax[0], "off-axis ratio ||u_off|| / |u_on|", "[-]"),
                           (ax[1], "on-axis time to commanded speed", "[s]")):
        a.set_xticks(range(6))
        a.set_xticklabels(AXES)
        a.set_xlabel("intended axis")
        a.set_ylabel(unit)
        a.set_title(title)
        a.grid(axis="y", alpha=0.3)
    ax[0].set_yscale("log")
    ax[0].legend(fontsize=8)
    ms = [m for m in methods if angle[m]]
    ax[2].bar(range(len(ms)), [mean_std(angle[m])[0] for m in ms],
              yerr=[mean_std(angle[m])[1] for m in ms], capsize=3, color="gray")
    ax[2].axhline(5.0, color="r", ls="--", lw=1, label="5 deg")
    ax[2].set_xticks(range(len(ms)))
    ax[2].set_xticklabels(ms, rotation=30, ha="right", fontsize=8)
    ax[2].set_ylabel("[deg]")
    ax[2].set_title("diagonal task: direction error")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{d}/coupling.png", dpi=110)
    print(f"wrote {d}/coupling.png")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Figure of the stability suite: the maximum stable round trip against wall stiffness per
method and link condition (from the sweep CSV), and the contact force over time at chosen
round trips per method (from the traces CSV).

    build/tests/stability/stability_sweep --csv sweep.csv --traces traces.csv
    /usr/bin/python3 tests/stability/plot_stability.py traces.csv sweep.csv -o stability.png

(the system Python has matplotlib; a pyenv python3 on PATH may not.)
"""
import argparse
import csv
import sys
from collections import defaultdict

try:
    import matplotlib
except ImportError:
    sys.exit("plot_stability.py: matplotlib is missing for " + sys.executable +
             "; run it with /usr/bin/python3")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path, required):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    if not rows:
        sys.exit(f"{path}: no rows")
    missing = [k for k in required if k not in rows[0]]
    if missing:
        sys.exit(f"{path}: missing column(s) {', '.join(missing)}")
    return rows


def max_stable(rows):
    """(wall, method, condition) -> largest swept round trip up to which every point is stable [s]."""
    points = defaultdict(list)
    for r in rows:
        points[(float(r["wall_N_per_m"]), r["method"], r["condition"])].append(
            (float(r["rtt_s"]), r["stable"] == "1"))
    out = {}
    for key, pts in points.items():
        best = -1.0
        for rtt, stable in sorted(pts):
            if not stable:
                break
            best = rtt
        out[key] = best
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("traces", help="--traces output of stability_sweep")
    ap.add_argument("sweep", nargs="?", help="--csv output of stability_sweep (optional)")
    ap.add_argument("-o", "--output", default="stability.png")
    a = ap.parse_args()

    traces = defaultdict(lambda: ([], []))
    for r in read_csv(a.traces, ["rtt_s", "method", "t", "f_x"]):
        key = (float(r["rtt_s"]), r["method"])
        traces[key][0].append(float(r["t"]))
        traces[key][1].append(float(r["f_x"]))
    rtts = sorted({k[0] for k in traces})
    methods = sorted({k[1] for k in traces})

    n_plots = len(rtts) + (1 if a.sweep else 0)
    cols = 2
    rows_n = (n_plots + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(13, 4.0 * rows_n), squeeze=False)
    flat = [ax for row in axes for ax in row]
    k = 0
    if a.sweep:
        ax = flat[k]
        k += 1
        for (method, cond), pts in sorted(group_by_method(max_stable(read_csv(
                a.sweep, ["wall_N_per_m", "rtt_s", "condition", "method", "stable"]))).items()):
            pts.sort()
            ax.plot([p[0] / 1e3 for p in pts], [max(p[1], 0) * 1e3 for p in pts], marker="o",
                    ls={"clean": "-", "jitter": "--", "loss10": ":"}.get(cond, "-"), label=f"{method}, {cond}")
        ax.set_xscale("log")
        ax.set_xlabel("wall stiffness [kN/m]")
        ax.set_ylabel("max stable round trip [ms]")
        ax.set_title("maximum stable round trip (top of the sweep = stable everywhere)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    for rtt in rtts:
        ax = flat[k]
        k += 1
        for method in methods:
            t, f = traces[(rtt, method)]
            ax.plot(t, f, lw=0.9, label=method)
        ax.axhline(10.0, color="k", lw=0.6, ls="--")
        ax.set_title(f"contact force at {rtt * 1e3:.0f} ms round trip")
        ax.set_xlabel("t [s] (0 = armed)")
        ax.set_ylabel("push force on the wall [N]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    for ax in flat[k:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}")


def group_by_method(best):
    series = defaultdict(list)
    for (wall, method, cond), rtt in best.items():
        series[(method, cond)].append((wall, rtt))
    return series


if __name__ == "__main__":
    main()

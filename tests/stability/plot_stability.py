#!/usr/bin/python3
"""Figure of the stability suite: contact force vs time for chosen round-trip delays, without
and with the passivity stabilizer, plus the swept stability map.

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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("traces", help="--traces output of stability_sweep")
    ap.add_argument("sweep", nargs="?", help="--csv output of stability_sweep (optional)")
    ap.add_argument("-o", "--output", default="stability.png")
    a = ap.parse_args()

    traces = defaultdict(lambda: ([], []))
    for r in read_csv(a.traces, ["rtt_s", "stabilizer", "t", "f_x"]):
        key = (float(r["rtt_s"]), r["stabilizer"] == "1")
        traces[key][0].append(float(r["t"]))
        traces[key][1].append(float(r["f_x"]))
    rtts = sorted({k[0] for k in traces})

    n_rows = 2 if a.sweep else 1
    fig, axes = plt.subplots(n_rows, 2, figsize=(13, 4.2 * n_rows), squeeze=False)
    for col, pc in enumerate([False, True]):
        ax = axes[0][col]
        for rtt in rtts:
            t, f = traces[(rtt, pc)]
            ax.plot(t, f, lw=0.9, label=f"{rtt * 1e3:.0f} ms")
        ax.axhline(10.0, color="k", lw=0.6, ls="--")
        ax.set_title(f"contact force, stabilizer {'on' if pc else 'off'}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("push force on the wall [N]")
        ax.legend(title="round trip", fontsize=8)
        ax.grid(alpha=0.3)
    if a.sweep:
        rows = read_csv(a.sweep, ["rtt_s", "condition", "stabilizer", "stable", "overshoot"])
        for col, (metric, label) in enumerate([("overshoot", "force overshoot [-]"),
                                               ("observed_min_J", "min observed W [J]")]):
            ax = axes[1][col]
            series = defaultdict(list)
            for r in rows:
                series[(r["condition"], r["stabilizer"] == "1")].append(
                    (float(r["rtt_s"]), float(r[metric]), r["stable"] == "1"))
            for (cond, pc), pts in sorted(series.items()):
                pts.sort()
                x = [p[0] * 1e3 for p in pts]
                y = [p[1] for p in pts]
                line, = ax.plot(x, y, ls="-" if pc else ":", label=f"{cond}, pc {'on' if pc else 'off'}")
                ax.plot([p[0] * 1e3 for p in pts if not p[2]], [p[1] for p in pts if not p[2]], "x",
                        color=line.get_color())
            ax.set_xlabel("round-trip delay [ms]  (x = unstable)")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()

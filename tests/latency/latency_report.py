#!/usr/bin/env python3
"""Report of one run_latency_suite.sh run: table, ratios to the raw floor, histogram.

  latency_report.py OUT_DIR

Reads OUT_DIR/manifest.tsv and the logs/sample files it names; writes OUT_DIR/results.csv,
OUT_DIR/results.md and (if matplotlib is importable) OUT_DIR/rtt_hist.png, and prints the
markdown to stdout. Exit 1 if a run of ours produced no RTT numbers, 2 on a bad OUT_DIR.

All figures are round-trip times in microseconds. ddsperf prints one-way latency (= its
measured RTT / 2) per second of run; those are doubled here, and its percentiles over the
whole window are the count-weighted means of the per-second ones (ddsperf prints no raw
samples and no p99.9). fastdds_raw_pingpong prints percentiles per run only: its rounds are
merged the same way. Ours pools the samples of all rounds. Ratios ours/raw are taken per
round (both measured back to back, under the same machine load) and the median over rounds
is reported.
"""
import csv
import math
import os
import re
import sys

P50_TARGET = 1.10
P99_TARGET = 1.5
MODE_TITLE = {"paced": "paced 1 kHz", "flood": "back-to-back", "1kHz_loop": "1 kHz loops"}


def nearest_rank(sorted_values, q):
    if not sorted_values:
        return None
    k = max(0, min(len(sorted_values) - 1, math.ceil(q * len(sorted_values)) - 1))
    return sorted_values[k]


def read_samples(path):
    values = []
    with open(path) as f:
        next(f, None)  # header
        for line_no, line in enumerate(f, start=2):
            line = line.strip()
            if not line:
                continue
            try:
                values.append(float(line))
            except ValueError:
                sys.exit(f"latency_report: {path}:{line_no}: '{line}' is not a number")
    return values


def stats_of(values):
    v = sorted(values)
    return {
        "n": len(v),
        "p50": nearest_rank(v, 0.50),
        "p90": nearest_rank(v, 0.90),
        "p99": nearest_rank(v, 0.99),
        "p999": nearest_rank(v, 0.999),
        "max": v[-1] if v else None,
    }


def parse_ours(log_text):
    m = re.search(r"lost=([0-9.]+)%", log_text)
    return float(m.group(1)) if m else None


def parse_raw_fastdds(log_text):
    m = re.search(r"samples=(\d+) lost=(\d+) \(of (\d+)\)", log_text)
    p = re.search(r"rtt_us p50=([0-9.]+) p90=([0-9.]+) p99=([0-9.]+) p99\.9=([0-9.]+) max=([0-9.]+)",
                  log_text)
    if not (m and p):
        return None
    n, lost, sent = (int(g) for g in m.groups())
    s = dict(zip(["p50", "p90", "p99", "p999", "max"], (float(g) for g in p.groups())))
    s["n"] = n
    s["lost"] = 100.0 * lost / sent if sent else None
    return s


_UNIT = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
_DDSPERF = re.compile(
    r"^\[\d+\]\s+([0-9.]+)\s+\S+\s+size \d+ mean ([0-9.]+)(ns|us|ms|s) min ([0-9.]+)(ns|us|ms|s) "
    r"50% ([0-9.]+)(ns|us|ms|s) 90% ([0-9.]+)(ns|us|ms|s) 99% ([0-9.]+)(ns|us|ms|s) "
    r"max ([0-9.]+)(ns|us|ms|s) cnt (\d+)")


def parse_ddsperf(log_text, warmup_s):
    """Per-second one-way lines of one run -> its rows after the warm-up, in RTT [us]."""
    rows = []
    for line in log_text.splitlines():
        m = _DDSPERF.match(line)
        if not m:
            continue
        g = m.groups()
        val = lambda i: float(g[i]) * _UNIT[g[i + 1]] * 2.0  # one-way -> round trip
        rows.append({"t": float(g[0]), "p50": val(5), "p90": val(7), "p99": val(9),
                     "max": val(11), "cnt": int(g[13])})
    # A line covers the second before its stamp (since process start): keep those wholly
    # after the warm-up, and never the first line after matching (discovery, cold caches).
    rows = [r for r in rows if r["cnt"] > 0][1:]
    return [r for r in rows if r["t"] - 1.0 >= warmup_s - 0.05]


def merge_percentiles(parts):
    """Count-weighted mean of percentiles of parts [{n, p50, ...}] (no samples to pool)."""
    parts = [p for p in parts if p and p["n"]]
    total = sum(p["n"] for p in parts)
    if not total:
        return None
    out = {"n": total, "max": max(p["max"] for p in parts)}
    for k in ("p50", "p90", "p99", "p999"):
        out[k] = None if any(p[k] is None for p in parts) else sum(p[k] * p["n"] for p in parts) / total
    lost = [p.get("lost") for p in parts]
    out["lost"] = None if any(x is None for x in lost) else sum(
        x * p["n"] for x, p in zip(lost, parts)) / total
    return out


def ddsperf_stats(rows):
    return merge_percentiles([{"n": r["cnt"], "p50": r["p50"], "p90": r["p90"], "p99": r["p99"],
                               "p999": None, "max": r["max"], "lost": None} for r in rows])


def parse_inband(log_text):
    m = re.search(r"station: rtt_us n=(\d+) p50=([0-9.]+) p99=([0-9.]+) max=([0-9.]+)", log_text)
    if not m:
        return None
    return {"n": int(m.group(1)), "p50": float(m.group(2)), "p90": None, "p99": float(m.group(3)),
            "p999": None, "max": float(m.group(4)), "lost": None}


def fmt(x, digits=1):
    return "-" if x is None else f"{x:.{digits}f}"


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: latency_report.py OUT_DIR")
    out = sys.argv[1]
    manifest = os.path.join(out, "manifest.tsv")
    if not os.path.exists(manifest):
        print(f"latency_report: {manifest} does not exist (not a suite output folder?)",
              file=sys.stderr)
        return 2
    env_path = os.path.join(out, "environment.txt")
    env = open(env_path).read() if os.path.exists(env_path) else ""
    m = re.search(r"after ([0-9.]+) s warm-up", env)
    warmup_s = float(m.group(1)) if m else 0.0

    # One entry per run; runs of the same combination in several rounds are merged below.
    runs = []
    missing = []
    with open(manifest, newline="") as f:
        for rec in csv.DictReader(f, delimiter="\t"):
            log_path = os.path.join(out, rec["log"])
            text = open(log_path, errors="replace").read() if os.path.exists(log_path) else ""
            run = {"kind": rec["kind"], "ping": rec["ping"], "pong": rec["pong"], "mode": rec["mode"],
                   "round": int(rec.get("round") or 1), "stats": None}
            if run["kind"] == "ours":
                sp = os.path.join(out, rec["samples"])
                run["samples"] = read_samples(sp) if os.path.exists(sp) else []
                if run["samples"]:
                    run["stats"] = stats_of(run["samples"])
                    run["stats"]["lost"] = parse_ours(text)
                else:
                    missing.append(rec["log"])
            elif run["kind"] == "raw" and run["ping"] == "fastdds":
                run["stats"] = parse_raw_fastdds(text)
            elif run["kind"] == "raw":
                run["ddsperf_rows"] = parse_ddsperf(text, warmup_s)
                run["stats"] = ddsperf_stats(run["ddsperf_rows"])
            elif run["kind"] == "inband":
                run["stats"] = parse_inband(text)
            if run["stats"] is None and run["kind"] != "ours":
                print(f"latency_report: no numbers in {rec['log']}", file=sys.stderr)
            runs.append(run)

    # Merged rows, in first-seen order: ours pools its samples, ddsperf its per-second
    # lines, fastdds_raw_pingpong (percentiles only) is count-weighted.
    rows, samples, order = [], {}, []
    groups = {}
    for run in runs:
        key = (run["kind"], run["ping"], run["pong"], run["mode"])
        if key not in groups:
            groups[key] = []
            order.append(key)
        groups[key].append(run)
    for key in order:
        kind, ping, pong, mode = key
        g = [r for r in groups[key] if r["stats"] is not None]
        if not g:
            continue
        if kind == "ours":
            pooled = [v for r in g for v in r["samples"]]
            s_ = stats_of(pooled)
            s_["lost"] = merge_percentiles([r["stats"] for r in g])["lost"]
            samples[(ping, pong, mode)] = pooled
        elif kind == "raw" and ping.startswith("cyclonedds"):
            s_ = ddsperf_stats([x for r in g for x in r["ddsperf_rows"]])
        else:
            s_ = merge_percentiles([r["stats"] for r in g])
        rows.append(dict(kind=kind, ping=ping, pong=pong, mode=mode, rounds=len(g), **s_))

    raw_by_round = {(r["ping"], r["mode"], r["round"]): r["stats"] for r in runs
                    if r["kind"] == "raw" and r["stats"]}

    def floor_of(ping, pong, mode, rnd):
        # A mixed pair's RTT is one write + one read on each stack, i.e. half of each
        # vendor's own round trip: its floor is the mean of the two same-vendor floors.
        a, b = raw_by_round.get((ping, mode, rnd)), raw_by_round.get((pong, mode, rnd))
        if not (a and b):
            return None
        return {k: (a[k] + b[k]) / 2.0 for k in ("p50", "p99")}

    def median(xs):
        xs = sorted(xs)
        n = len(xs)
        return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])

    # Ratios are paired per round (ours and its floor measured minutes apart would see
    # different load), then the median over rounds is taken.
    ratios = []
    for key in order:
        kind, ping, pong, mode = key
        if kind != "ours":
            continue
        per_round = []
        for run in groups[key]:
            fl = floor_of(ping, pong, mode, run["round"])
            if run["stats"] and fl:
                per_round.append((run["stats"]["p50"] / fl["p50"], run["stats"]["p99"] / fl["p99"],
                                  run["stats"]["p50"], fl["p50"], run["stats"]["p99"], fl["p99"]))
        if not per_round:
            continue
        q50 = median([x[0] for x in per_round])
        q99 = median([x[1] for x in per_round])
        ratios.append(dict(pair=f"{ping}->{pong}", mode=mode, rounds=len(per_round),
                           ours_p50=median([x[2] for x in per_round]),
                           raw_p50=median([x[3] for x in per_round]),
                           ratio_p50=q50, ratio_p50_range=(min(x[0] for x in per_round), max(x[0] for x in per_round)),
                           ours_p99=median([x[4] for x in per_round]),
                           raw_p99=median([x[5] for x in per_round]),
                           ratio_p99=q99, ratio_p99_range=(min(x[1] for x in per_round), max(x[1] for x in per_round)),
                           ok=q50 <= P50_TARGET and q99 <= P99_TARGET))
    raw = {(r["ping"], r["mode"]): r for r in rows if r["kind"] == "raw"}

    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["kind", "ping_vendor", "pong_vendor", "mode", "n", "p50_us", "p90_us",
                    "p99_us", "p999_us", "max_us", "lost_pct", "ratio_p50", "ratio_p99", "rounds"])
        by_key = {(x["pair"], x["mode"]): x for x in ratios}
        for r in rows:
            q = by_key.get((f"{r['ping']}->{r['pong']}", r["mode"])) if r["kind"] == "ours" else None
            w.writerow([r["kind"], r["ping"], r["pong"], r["mode"], r["n"]] +
                       ["" if r[k] is None else f"{r[k]:.1f}" for k in ("p50", "p90", "p99", "p999", "max")] +
                       ["" if r.get("lost") is None else f"{r['lost']:.2f}",
                        "" if q is None else f"{q['ratio_p50']:.3f}",
                        "" if q is None else f"{q['ratio_p99']:.3f}", r["rounds"]])

    label = {"ours": "ours (teleop-linkcheck)", "raw": "raw floor", "inband": "in-band (station+vehicle)"}
    md = ["# Round-trip latency [us]", "", "```", env.strip(), "```", "",
          "| what | pair (ping -> pong) | mode | rounds | n | p50 | p90 | p99 | p99.9 | max | lost % |",
          "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        what = label[r["kind"]]
        if r["kind"] == "raw":
            what += {"cyclonedds": " (ddsperf, ping on a waitset, 2 x one-way)",
                     "cyclonedds_listener": " (ddsperf, ping in its listener: no wake-up, 2 x one-way)",
                     }.get(r["ping"], " (fastdds_raw_pingpong)")
        pair = r["ping"] if r["kind"] == "raw" else f"{r['ping']} -> {r['pong']}"
        md.append(f"| {what} | {pair} | {MODE_TITLE.get(r['mode'], r['mode'])} | {r['rounds']} | {r['n']} | "
                  f"{fmt(r['p50'])} | {fmt(r['p90'])} | {fmt(r['p99'])} | {fmt(r['p999'])} | "
                  f"{fmt(r['max'])} | {fmt(r.get('lost'), 2)} |")
    md += ["", f"## Ours / raw floor (targets: p50 <= {P50_TARGET}, p99 <= {P99_TARGET})", "",
           "Per round: ours / the floor measured right after it; shown: the median over rounds "
           "[min-max]. Mixed pairs are compared with the mean of the two vendors' floors. The "
           "Cyclone floor is ddsperf with the ping side on a waitset (a thread wake-up per pong, "
           "like Subscriber::wait); cyclonedds_listener rows show ddsperf's own listener mode "
           "for reference.", "",
           "| pair | mode | ours p50 | raw p50 | ratio p50 | ours p99 | raw p99 | ratio p99 | targets |",
           "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for q in ratios:
        a50, b50 = q["ratio_p50_range"]
        a99, b99 = q["ratio_p99_range"]
        md.append(f"| {q['pair']} | {MODE_TITLE[q['mode']]} | {q['ours_p50']:.1f} | {q['raw_p50']:.1f} | "
                  f"{q['ratio_p50']:.2f} [{a50:.2f}-{b50:.2f}] | {q['ours_p99']:.1f} | {q['raw_p99']:.1f} | "
                  f"{q['ratio_p99']:.2f} [{a99:.2f}-{b99:.2f}] | {'met' if q['ok'] else 'MISSED'} |")
    if not ratios:
        md.append("| (no raw floor in this run) | | | | | | | | |")
    text = "\n".join(md) + "\n"
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write(text)
    print(text)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("latency_report: matplotlib not importable; no rtt_hist.png", file=sys.stderr)
    else:
        modes = sorted({m for (_, _, m) in samples}, key=lambda m: m != "paced")
        if modes:
            fig, axes = plt.subplots(len(modes), 1, figsize=(9, 3.6 * len(modes)), squeeze=False)
            for ax, mode in zip(axes[:, 0], modes):
                all_v = [v for (a, b, m), vs in samples.items() if m == mode for v in vs]
                lo = max(1.0, min(all_v))
                hi = max(all_v)
                edges = [lo * (hi / lo) ** (i / 80) for i in range(81)] if hi > lo else [lo, lo * 2]
                for (a, b, m), vs in sorted(samples.items()):
                    if m != mode:
                        continue
                    # Fraction per log-spaced bin on a log axis: the tail stays visible.
                    ax.hist(vs, bins=edges, histtype="step", weights=[1.0 / len(vs)] * len(vs),
                            label=f"ours {a}->{b} (n={len(vs)})")
                for (v, m), r in sorted(raw.items()):
                    if m == mode:
                        src = "ddsperf" if v.startswith("cyclonedds") else "raw"
                        ax.axvline(r["p50"], ls="--", lw=1,
                                   color={"fastdds": "k", "cyclonedds": "0.5"}.get(v, "0.75"),
                                   label=f"{src} {v} p50 {r['p50']:.0f} us")
                ax.set_xscale("log")
                ax.set_xlabel("round-trip time [us]")
                ax.set_yscale("log")
                ax.set_ylabel("fraction of samples per bin")
                ax.set_title(f"RTT distribution, {MODE_TITLE[mode]} (loopback)")
                ax.legend(fontsize=7)
                ax.grid(True, which="both", alpha=0.3)
            fig.tight_layout()
            fig.savefig(os.path.join(out, "rtt_hist.png"), dpi=110)

    if missing:
        print("latency_report: no RTT samples from " + ", ".join(missing), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

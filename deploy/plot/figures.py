#!/usr/bin/env python3
"""Figures of a demo run, from CSV channels exported by `teleop-log export`.

  figures.py omni  --station-dir D --scenario S.yaml --out fig4_omnidirectional.png
  figures.py slide --station-dir D --vehicle-dir E --scenario S.yaml --out fig6_push_and_slide.png

Each *-dir holds one CSV per channel, named after the channel with '/' replaced by '_'.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402


def load(directory, channel):
    path = os.path.join(directory, channel.replace("/", "_") + ".csv")
    if not os.path.exists(path):
        sys.exit(f"figures.py: missing channel export {path}")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        sys.exit(f"figures.py: {path} has no samples")
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def columns(table, prefix, n):
    return np.stack([table[f"{prefix}[{i}]"] for i in range(n)], axis=1)


def scenario_timing(path):
    with open(path) as f:
        s = yaml.safe_load(f)
    return float(s["duration_s"]), float(s.get("rest_s", 0.0)), int(s.get("trials", 1)), s


def armed_time(station_dir):
    mode = load(station_dir, "station/mode")
    track = np.nonzero(mode["mode"] > 0)[0]
    if len(track) == 0:
        sys.exit("figures.py: the station never armed (no track mode in station/mode)")
    return mode["log_time_ns"][track[0]] * 1e-9


AXES = ["x", "y", "z", "roll", "pitch", "yaw"]
COLORS = ["tab:red", "tab:green", "tab:blue"]


def omni(args):
    duration, rest, trials, _ = scenario_timing(args.scenario)
    t0 = armed_time(args.station_dir)
    ref = load(args.station_dir, f"teleop/v{args.vehicle_id}/reference/sent")
    fb = load(args.station_dir, "station/feedback_total_M")
    t_ref = ref["log_time_ns"] * 1e-9 - t0
    t_fb = fb["log_time_ns"] * 1e-9 - t0
    u = np.hstack([columns(ref, "v_ref_Sref", 3), columns(ref, "w_ref_Sref", 3)])
    w = columns(fb, "wrench", 6)
    grid = np.arange(0.0, duration, 0.01)
    per_trial_u, per_trial_w = [], []
    for k in range(trials):
        start = k * (duration + rest)
        if t_ref[-1] < start + duration:
            break
        per_trial_u.append(np.stack([np.interp(grid + start, t_ref, u[:, i]) for i in range(6)], 1))
        per_trial_w.append(np.stack([np.interp(grid + start, t_fb, w[:, i]) for i in range(6)], 1))
    if not per_trial_u:
        sys.exit("figures.py: no complete trial in the log")
    U, W = np.array(per_trial_u), np.array(per_trial_w)
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    for row, (ax, title, unit, funit) in enumerate(
        zip(axes, ["translation", "rotation"], ["m/s", "rad/s"], ["N", "N m"])
    ):
        ax2 = ax.twinx()
        for j in range(3):
            i = 3 * row + j
            mean, std = U[:, :, i].mean(0), U[:, :, i].std(0)
            ax.plot(grid, mean, color=COLORS[j], label=f"ref {AXES[i]}")
            ax.fill_between(grid, mean - std, mean + std, color=COLORS[j], alpha=0.25)
            ax2.plot(grid, W[:, :, i].mean(0), color=COLORS[j], ls="--", lw=0.9)
        ax.set_ylabel(f"{title} reference [{unit}]")
        ax2.set_ylabel(f"feedback (dashed) [{funit}]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", ncol=3, fontsize=8)
    axes[1].set_xlabel("trial time [s]")
    fig.suptitle(f"Omnidirectional test: mean ± std over {len(U)} trials (reference velocities), "
                 f"dashed: mean total feedback wrench\nplant: {args.plant}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"figures.py: wrote {args.out} ({len(U)} trials)")


def slide(args):
    _, _, _, s = scenario_timing(args.scenario)
    t0 = armed_time(args.station_dir)
    fb = load(args.vehicle_dir, f"teleop/v{args.vehicle_id}/feedback/sent")
    pose = load(args.vehicle_dir, "vehicle/pose_W")
    t_fb = fb["log_time_ns"] * 1e-9 - t0
    t_p = pose["log_time_ns"] * 1e-9 - t0
    w = columns(fb, "wrench_ext_S", 6)
    p = columns(pose, "p", 3)
    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    for j in range(3):
        axes[0].plot(t_fb, w[:, j], color=COLORS[j], lw=0.8, label=f"f {AXES[j]}_S")
        axes[1].plot(t_fb, w[:, 3 + j], color=COLORS[j], lw=0.8, label=f"tau {AXES[j]}_S")
        axes[2].plot(t_p, p[:, j], color=COLORS[j], label=f"p {AXES[j]}_W")
    wall = s.get("world", {}).get("wall") if isinstance(s.get("world"), dict) else None
    if wall and "point_W" in wall and "normal_W" in wall:
        n = np.array(wall["normal_W"], dtype=float)
        pt = np.array(wall["point_W"], dtype=float)
        axis = int(np.argmax(np.abs(n)))
        tool = 0.6
        axes[2].axhline(pt[axis] - tool * np.sign(-n[axis]), color="k", ls=":",
                        label=f"CoM {AXES[axis]} at tool contact (wall at {pt[axis]:.2f} m)")
    axes[0].set_ylabel("contact force [N]")
    axes[1].set_ylabel("contact torque [N m]")
    axes[2].set_ylabel("vehicle position [m]")
    axes[2].set_xlabel("time since arming [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", ncol=4, fontsize=8)
    fig.suptitle("Push-and-slide: contact wrench at the CoM in S (Feedback), vehicle position, wall"
                 f"\nplant: {args.plant}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"figures.py: wrote {args.out}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("kind", choices=["omni", "slide"])
    ap.add_argument("--station-dir", required=True)
    ap.add_argument("--vehicle-id", type=int, default=1)
    ap.add_argument("--vehicle-dir")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--plant", default="analytic (platform.simulated)", help="the vehicle plant, named in the title")
    args = ap.parse_args()
    omni(args) if args.kind == "omni" else slide(args)


if __name__ == "__main__":
    main()

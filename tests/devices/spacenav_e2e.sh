#!/usr/bin/env bash
# End to end with a SpaceMouse and no hardware: a stand-in spacenavd (the real daemon's socket
# protocol, the real libspnav in the station) deflects the handle along device y at half scale
# and presses arm; the station (haptic.backend: spacenav) drives a vehicle (free flight) over
# real DDS. Checks: the station ran on the SpaceMouse without force rendering and armed; the
# vehicle moved along +y and not along x or z; after the stand-in exits the station counts
# device faults (hold).
#   spacenav_e2e.sh <build dir> <source dir> <work dir> <dds domain>
set -euo pipefail
build="$1" src="$2" work="$3" domain="$4"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "spacenav_e2e: FAIL: $*" >&2; exit 1; }

"$build/common/devices/spacenav/test/spacenavd_stand_in" "$work/spnav.sock" 2.5 1 175 > "$work/stand_in.out" 2>&1 &
stand_in=$!
while [ ! -S "$work/spnav.sock" ]; do kill -0 "$stand_in" || fail "stand-in died"; sleep 0.05; done
"$build/services/vehicle/teleop-vehicle" --config "$src/deploy/config/vehicle.yaml" --world "$src/deploy/worlds/free_flight.yaml" \
  --domain "$domain" --log "$work/vehicle.mcap" --summary "$work/vehicle.yaml" > "$work/vehicle.out" 2>&1 &
vehicle=$!
(cd "$src" && SPNAV_SOCKET="$work/spnav.sock" "$build/services/station/teleop-station" \
   --config deploy/config/station.yaml --config tests/devices/station_spacenav.yaml \
   --domain "$domain" --duration 4 --summary "$work/station.yaml") > "$work/station.out" 2>&1 ||
  { cat "$work/station.out"; kill "$vehicle"; fail "station exited $?"; }
kill -TERM "$vehicle"
wait "$vehicle" || { cat "$work/vehicle.out"; fail "vehicle exited $?"; }
wait "$stand_in" || fail "stand-in exited $?"

"$build/services/log/teleop-log" export "$work/vehicle.mcap" --channel vehicle/pose_W --csv --out "$work/pose.csv"
"$build/services/log/teleop-log" export "$work/vehicle.mcap" --channel vehicle/mode --csv --out "$work/mode.csv"
python3 - "$work/station.yaml" "$work/pose.csv" "$work/mode.csv" "$work/stand_in.out" <<'PY'
import csv, sys, yaml
station = yaml.safe_load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
modes = list(csv.DictReader(open(sys.argv[3])))
gone_ns = int(open(sys.argv[4]).read().split("gone_ns=")[1].split()[0])
# The vehicle's first hold after the daemon went: the station sees the hang-up at its next
# read, disarms and sends hold; the vehicle must hold within 100 ms + one 1 kHz period.
after = [int(r["log_time_ns"]) for r in modes if int(r["log_time_ns"]) >= gone_ns and r["mode"] == "0"]
hold_ms = (after[0] - gone_ns) / 1e6 if after else float("inf")
before = [r["mode"] for r in modes if int(r["log_time_ns"]) < gone_ns]
tracked = bool(before) and before[-1] == "1"  # tracking when the daemon went
col = lambda name: [float(r[name]) for r in rows]
px, py, pz = col("p[0]"), col("p[1]"), col("p[2]")  # vehicle/pose_W: CoM position in W [m]
dy, dx, dz = py[-1] - py[0], px[-1] - px[0], pz[-1] - pz[0]
# Half deflection: 0.025 m offset x v_max 1 /s = 0.025 m/s for the ~2 s armed -> ~0.05 m;
# 0.02 m allows for arming late and the impedance lag. Off-axis: a SpaceMouse axis has no
# cross-coupling, 0.005 m bounds the controller's transients.
checks = {
    "station on spacenav": station["device"]["backend"] == "spacenav",
    "renders no force": station["device"]["renders_force"] is False,
    "armed": station["arms"] >= 1,
    f"vehicle moved +y ({dy:.3f} m)": dy > 0.02,
    f"not along x/z ({dx:.4f}, {dz:.4f} m)": abs(dx) < 0.005 and abs(dz) < 0.005,
    f"faults after the daemon left ({station['device_faults']})": station["device_faults"] > 0,
    "vehicle tracking when the daemon went": tracked,
    f"vehicle held {hold_ms:.1f} ms after the daemon went": hold_ms <= 101.0,
}
print("spacenav_e2e: " + "; ".join(f"{k}: {'ok' if ok else 'FAIL'}" for k, ok in checks.items()))
sys.exit(0 if all(checks.values()) else 1)
PY

#!/usr/bin/env bash
# The main job: installs, builds, then runs the vehicle and the station as two separate
# processes talking over DDS on loopback, through the paper's two scenarios (five trials of
# the omnidirectional test; push-and-slide), stops both cleanly, prints a summary and writes
# figures into one folder. The vehicle is the MuJoCo tiltrotor OMAV (deploy/config/
# vehicle_mujoco.yaml: allocation, rotor lag, tilt servos, pose estimate, soft tip;
# docs/mujoco.md); --plant analytic runs the analytic plant of deploy/config/vehicle.yaml.
#
#   deploy/demo.sh [--vendor fastdds|cyclonedds] [--vehicle-vendor V] [--plant mujoco|analytic] [--out DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TELEOP_BUILD_DIR:-$here/build}"
out="$here/out/demo"
station_vendor=fastdds
vehicle_vendor=""
domain=42
plant=mujoco
while [ $# -gt 0 ]; do
  case "$1" in
    --vendor) station_vendor="$2"; shift 2 ;;
    --vehicle-vendor) vehicle_vendor="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --plant) plant="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
vehicle_vendor="${vehicle_vendor:-$station_vendor}"
case "$plant" in
  mujoco) plant_title="MuJoCo tiltrotor OMAV (deploy/config/vehicle_mujoco.yaml)" ;;
  analytic) plant_title="analytic (deploy/config/vehicle.yaml, platform.simulated)" ;;
  *) echo "demo.sh: --plant must be mujoco or analytic, not '$plant'" >&2; exit 2 ;;
esac
# Debian's interpreter, which has python3-matplotlib (a python3 earlier on PATH may not).
py=/usr/bin/python3

bash "$here/deploy/setup.sh"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)" --target teleop-station teleop-vehicle teleop-log
command -v fastdds >/dev/null 2>&1 && fastdds shm clean >/dev/null 2>&1 || true

rm -rf "$out"
mkdir -p "$out"
cd "$here"
cleanup() { kill -TERM "${station_pids[@]:-}" "${vehicle_pids[@]:-}" 2>/dev/null || true; }
trap cleanup EXIT

export_channels() {  # log dir channel...
  local log="$1" dir="$2"; shift 2
  mkdir -p "$dir"
  for ch in "$@"; do
    "$build/services/log/teleop-log" export "$log" --channel "$ch" --csv --every 10 --out "$dir/${ch//\//_}.csv"
  done
}

vehicle_configs() {  # dir structure: the vehicle's --config layers for the plant
  echo --config deploy/config/vehicle.yaml
  [ "$plant" = mujoco ] || return 0
  printf 'platform: {mujoco: {structure: %s}}\n' "$2" >"$1/structure.yaml"
  echo --config deploy/config/vehicle_mujoco.yaml --config "$1/structure.yaml"
}

start_pair() {  # name scenario world structure vehicle_id: starts vehicle then station in the background
  local name="$1" scenario="$2" world="$3" structure="$4" id="$5" dir="$out/$1"
  mkdir -p "$dir"
  echo "demo: $name -- vehicle $id ($vehicle_vendor, $plant) and station ($station_vendor), domain $domain"
  # shellcheck disable=SC2046  # the layers are words without spaces
  "$build/services/vehicle/teleop-vehicle" $(vehicle_configs "$dir" "$structure") --vendor "$vehicle_vendor" \
      --domain "$domain" --vehicle-id "$id" --world "$world" --log "$dir/vehicle.mcap" \
      --summary "$dir/vehicle_summary.yaml" >"$dir/vehicle.txt" 2>&1 &
  vehicle_pids+=($!)
  "$build/services/station/teleop-station" --config deploy/config/station.yaml --vendor "$station_vendor" \
      --domain "$domain" --vehicle-id "$id" --scenario "$scenario" --log "$dir/station.mcap" \
      --summary "$dir/station_summary.yaml" >"$dir/station.txt" 2>&1 &
  station_pids+=($!)
}

finish_pair() {  # index name vehicle_id: waits for the station (it ends with its scenario), stops the vehicle
  local i="$1" name="$2" id="$3" dir="$out/$2"
  wait "${station_pids[$i]}" || { echo "demo: station of $name failed:"; cat "$dir/station.txt"; exit 1; }
  kill -TERM "${vehicle_pids[$i]}"
  wait "${vehicle_pids[$i]}" || { echo "demo: vehicle of $name failed:"; cat "$dir/vehicle.txt"; exit 1; }
  export_channels "$dir/station.mcap" "$dir/station" "teleop/v$id/reference/sent" station/feedback_total_M station/mode
  export_channels "$dir/vehicle.mcap" "$dir/vehicle" "teleop/v$id/feedback/sent" vehicle/pose_W
}

# Both pairs at once on one domain (topics are namespaced by vehicle id, so they never cross).
start=$(date +%s)
vehicle_pids=()
station_pids=()
start_pair omnidirectional deploy/scenarios/omnidirectional.yaml deploy/worlds/free_flight.yaml deploy/mujoco/free_flight.xml 1
start_pair push_and_slide deploy/scenarios/push_and_slide.yaml deploy/worlds/whiteboard.yaml deploy/mujoco/whiteboard.xml 2
finish_pair 1 push_and_slide 2
finish_pair 0 omnidirectional 1

"$py" deploy/plot/figures.py omni --vehicle-id 1 --station-dir "$out/omnidirectional/station" \
    --scenario deploy/scenarios/omnidirectional.yaml --plant "$plant_title" --out "$out/fig4_omnidirectional.png"
"$py" deploy/plot/figures.py slide --vehicle-id 2 --station-dir "$out/push_and_slide/station" \
    --vehicle-dir "$out/push_and_slide/vehicle" --scenario deploy/scenarios/push_and_slide.yaml \
    --plant "$plant_title" --out "$out/fig6_push_and_slide.png"

echo
echo "==== demo summary ($(( $(date +%s) - start )) s of runs, plant: $plant_title) ===="
for name in omnidirectional push_and_slide; do
  echo "-- $name"
  grep -E "^station: (off-axis|rtt_us|loop|feedback|references|resources)" "$out/$name/station.txt" || true
  grep -E "^vehicle: (loop|reference|mode|resources)" "$out/$name/vehicle.txt" || true
done
echo "figures: $out/fig4_omnidirectional.png $out/fig6_push_and_slide.png"

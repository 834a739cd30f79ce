#!/usr/bin/env bash
# Interval coverage of teleop-identify on logs of the real services: teleop-vehicle and
# teleop-station over Fast DDS on loopback run the 34 s identification scenario
# (tests/identify/identification_ci.yaml) at parameter values other than the deployed ones,
# recording; teleop-identify fits both logs and its table says for each parameter whether the
# configured value lies inside the 95 % interval. Prints the per-run and total counts
# (12 haptic and 18 vehicle parameters per run). Run it inside tools that isolate DDS (a
# private network namespace) when other DDS jobs share the machine. ~45 s per run.
#
#   services/identify/coverage_on_services.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
out=${2:-$(mktemp -d /tmp/identify_coverage.XXXXXX)}
mkdir -p "$out"
cd "$src"
# name | haptic M | haptic D | vehicle M | vehicle D | vehicle K  (none of them the deployed values)
runs=(
  "a|[8, 12, 9, 0.8, 1.3, 0.7]|[4, 7, 6, 0.8, 1.5, 0.6]|[5.2, 3.8, 4.9, 0.35, 0.25, 0.4]|[30, 22, 28, 7.5, 6, 8]|[45, 35, 50, 35, 45, 38]"
  "b|[13, 7, 11, 1.2, 0.9, 1.4]|[6, 3.5, 8, 1.2, 0.7, 1.3]|[3.9, 5.0, 4.2, 0.28, 0.36, 0.32]|[24, 31, 25, 6.5, 7.8, 7]|[36, 48, 42, 42, 34, 46]"
)
total_h=0; total_v=0; inside_h=0; inside_v=0
for r in "${runs[@]}"; do
  IFS='|' read -r name hm hd vm vd vk <<<"$r"
  d="$out/$name"; mkdir -p "$d"
  printf 'haptic:\n  admittance:\n    M: %s\n    D: %s\n' "$hm" "$hd" >"$d/station.yaml"
  printf 'vehicle:\n  impedance:\n    M: %s\n    D: %s\n    K: %s\n' "$vm" "$vd" "$vk" >"$d/vehicle.yaml"
  common=(--vendor fastdds --domain 173)
  "$build/services/vehicle/teleop-vehicle" --config deploy/config/vehicle.yaml --config "$d/vehicle.yaml" "${common[@]}" \
    --world tests/identify/identification_ci.world.yaml --log "$d/vehicle.mcap" >"$d/vehicle.out" 2>&1 &
  vpid=$!
  "$build/services/station/teleop-station" --config deploy/config/station.yaml --config "$d/station.yaml" "${common[@]}" \
    --scenario tests/identify/identification_ci.yaml --log "$d/station.mcap" >"$d/station.out" 2>&1
  kill -INT "$vpid"; wait "$vpid"
  "$build/services/identify/teleop-identify" "$d/station.mcap" "$d/vehicle.mcap" --quiet \
    --compare "$d/station.yaml" --compare "$d/vehicle.yaml" --out "$d/identified.yaml" >"$d/identify.out" 2>&1 ||
    echo "run $name: teleop-identify exit $? (an axis not identifiable: see $d/identify.out)"
  # Rows: "<axis?> <par> value stderr low high configured error% yes|NO ..." per table.
  h=$(awk '/^haptic admittance/{s=1} /^vehicle impedance/{s=0} s' "$d/identify.out" | grep -cE ' (yes|NO)( |$)' || true)
  hi=$(awk '/^haptic admittance/{s=1} /^vehicle impedance/{s=0} s' "$d/identify.out" | grep -cE ' yes( |$)' || true)
  v=$(awk '/^vehicle impedance/{s=1} s' "$d/identify.out" | grep -cE ' (yes|NO)( |$)' || true)
  vi=$(awk '/^vehicle impedance/{s=1} s' "$d/identify.out" | grep -cE ' yes( |$)' || true)
  echo "run $name: haptic $hi of $h inside, vehicle $vi of $v inside ($d/identify.out)"
  total_h=$((total_h + h)); inside_h=$((inside_h + hi)); total_v=$((total_v + v)); inside_v=$((inside_v + vi))
done
echo "total: haptic $inside_h of $total_h, vehicle $inside_v of $total_v"

#!/usr/bin/env bash
# The Debian packages as a user gets them: cpack builds teleop-station and teleop-vehicle from
# this build tree, their contents and control data are checked (dpkg-deb), then the packaged
# binaries run from an extracted tree (dpkg-deb -x) against each other over real DDS, each
# with its packaged default config and data.
#   packages_test.sh <teleop build dir> <work dir> <dds domain>
set -euo pipefail
build="$1" work="$2" domain="$3"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "packages_test: FAIL: $*" >&2; exit 1; }

(cd "$work" && cpack --config "$build/CPackConfig.cmake" -B "$work/out" -D CPACK_COMPONENTS_ALL="station;vehicle") \
  > "$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
station_deb=$(ls "$work"/out/teleop-station_*.deb) || fail "no teleop-station_*.deb"
vehicle_deb=$(ls "$work"/out/teleop-vehicle_*.deb) || fail "no teleop-vehicle_*.deb"

# Contents: binary, default config in /etc/teleop, unit, data under /usr/share/teleop.
check_contents() {  # <deb> <service> <other service>
  local list; list=$(dpkg-deb -c "$1" | awk '{print $6}')
  for f in ./usr/bin/teleop-$2 ./etc/teleop/$2.yaml ./usr/lib/systemd/system/teleop-$2.service \
           ./usr/share/teleop/$2/figures.py ./usr/share/teleop/$2/deploy/scenarios/push_and_slide.yaml \
           ./usr/share/teleop/$2/deploy/worlds/whiteboard.yaml; do
    grep -qx "$f" <<<"$list" || fail "$(basename "$1") lacks $f"
  done
  ! grep -q "teleop-$3" <<<"$list" || fail "$(basename "$1") carries teleop-$3"
  dpkg-deb -I "$1" conffiles | grep -qx "/etc/teleop/$2.yaml" || fail "$(basename "$1"): config is no conffile"
  dpkg-deb -f "$1" Depends | grep -q libyaml-cpp || fail "$(basename "$1"): Depends lacks the shared libraries"
  dpkg-deb --fsys-tarfile "$1" | tar -xO ./usr/lib/systemd/system/teleop-$2.service |
    grep -qx "ExecStart=/usr/bin/teleop-$2 --config /etc/teleop/$2.yaml --log /var/log/teleop/$2.mcap" ||
    fail "$(basename "$1"): unit does not run the packaged binary on the packaged config"
}
check_contents "$station_deb" station vehicle
check_contents "$vehicle_deb" vehicle station

# Run the packaged pair from an extracted tree, each in its packaged working directory.
root="$work/root"
dpkg-deb -x "$station_deb" "$root" && dpkg-deb -x "$vehicle_deb" "$root"
(cd "$root/usr/share/teleop/vehicle" && exec "$root/usr/bin/teleop-vehicle" --config "$root/etc/teleop/vehicle.yaml" \
   --domain "$domain" --summary "$work/vehicle.yaml") > "$work/vehicle.out" 2>&1 &
vehicle_pid=$!
(cd "$root/usr/share/teleop/station" && "$root/usr/bin/teleop-station" --config "$root/etc/teleop/station.yaml" \
   --domain "$domain" --duration 3 --summary "$work/station.yaml") > "$work/station.out" 2>&1 ||
  { cat "$work/station.out"; kill "$vehicle_pid"; fail "packaged station exited $?"; }
kill -TERM "$vehicle_pid"  # SIGTERM: the vehicle stops cleanly and writes its summary
wait "$vehicle_pid" || { cat "$work/vehicle.out"; fail "packaged vehicle exited $?"; }

# The pair really ran against each other: references reached the vehicle, feedback the station.
python3 - "$work/station.yaml" "$work/vehicle.yaml" <<'PY'
import sys, yaml
station, vehicle = (yaml.safe_load(open(p)) for p in sys.argv[1:3])
checks = {
    "station sent references": station["references_sent"] > 0,
    "station armed": station["arms"] >= 1,
    "vehicle sent feedback": vehicle["feedback_sent"] > 0,
    "station accepted feedback": station["feedback"]["accepted"] > 0,
    "vehicle accepted references": vehicle["reference"]["accepted"] > 0,
}
bad = [k for k, ok in checks.items() if not ok]
print("packages_test: " + ", ".join(f"{k}: {'ok' if ok else 'FAIL'}" for k, ok in checks.items()))
sys.exit(1 if bad else 0)
PY
echo "packages_test: pass"

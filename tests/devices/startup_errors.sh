#!/usr/bin/env bash
# A device that cannot start stops the service with exit code 2 and one line naming the device,
# the file and the cause (the factory's DeviceError, as the services report it).
#   startup_errors.sh <build dir> <source dir> <work dir>
set -euo pipefail
build="$1" src="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
bin="$build/services"
abi99="$build/common/devices/plugin/test/libprobe_abi_99_plugin.so"
printf 'haptic:\n  backend: plugin\n  plugin: {path: /nonexistent/driver.so}\n' > "$work/plugin_missing.yaml"
printf 'haptic:\n  backend: spacenav\n' > "$work/spacenav.yaml"
printf 'platform:\n  backend: plugin\n  plugin: {path: %s}\n' "$abi99" > "$work/platform_abi99.yaml"

expect_exit_2() {  # <expected message> <command...>
  local expected="$1"; shift
  local rc=0 out
  out=$("$@" 2>&1) || rc=$?
  [ "$rc" -eq 2 ] || { echo "FAIL: exit $rc (want 2): $*"; echo "$out"; exit 1; }
  grep -qF -- "$expected" <<<"$out" || { echo "FAIL: message lacks '$expected':"; echo "$out"; exit 1; }
  echo "ok: exit 2: $expected"
}
cd "$src"
expect_exit_2 "teleop-station: haptic device 'plugin' (station.yaml, plugin /nonexistent/driver.so): cannot open the plugin file: No such file or directory" \
  "$bin/station/teleop-station" --config deploy/config/station.yaml --config "$work/plugin_missing.yaml" --duration 1
SPNAV_SOCKET="$work/nobody.sock" expect_exit_2 \
  "teleop-station: haptic device 'spacenav' (station.yaml): cannot connect to spacenavd at $work/nobody.sock (\$SPNAV_SOCKET): No such file or directory" \
  "$bin/station/teleop-station" --config deploy/config/station.yaml --config "$work/spacenav.yaml" --duration 1
expect_exit_2 "teleop-vehicle: vehicle platform 'plugin' (vehicle.yaml, plugin $abi99): ABI version 99, this host speaks 1" \
  "$bin/vehicle/teleop-vehicle" --config deploy/config/vehicle.yaml --config "$work/platform_abi99.yaml" --duration 1

#!/usr/bin/env bash
# ctest (label netns): one station + vehicle pair in two network namespaces joined by a veth
# (deploy/netns/two_hosts.sh) runs a short push-and-slide over the two-machine configs, and
# must arm, reach contact and reject nothing as invalid (netns_summary_check reads the typed
# exit summaries).
#
#   netns_pair_test.sh BUILD_DIR STATION_VENDOR VEHICLE_VENDOR DOMAIN [CONFIG_SUFFIX]
#
# CONFIG_SUFFIX "_xml" uses deploy/config/{station,vehicle}_two_machines_xml.yaml (network
# set up by the vendor XML in deploy/dds/ instead of dds.peers / dds.interfaces).
#
# Exit 77 (ctest SKIP_RETURN_CODE) only when network namespaces cannot be created: not
# root, or `ip netns` not permitted here. Every other problem fails.
set -uo pipefail

[[ $# -eq 4 || $# -eq 5 ]] ||
  { echo "usage: $0 BUILD_DIR STATION_VENDOR VEHICLE_VENDOR DOMAIN [CONFIG_SUFFIX]" >&2; exit 2; }
build_dir=$1 station_vendor=$2 vehicle_vendor=$3 domain=$4 suffix=${5:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
out=$(mktemp -d "/tmp/netns_${station_vendor}_${vehicle_vendor}.XXXXXX")

"$source_dir/deploy/netns/two_hosts.sh" --build-dir "$build_dir" \
  --station-vendor "$station_vendor" --vehicle-vendor "$vehicle_vendor" --domain "$domain" \
  --scenario tests/netns/push_slide_netns.yaml --world tests/netns/push_slide_netns.world.yaml --timeout 60 --out "$out" \
  --station-config "deploy/config/station_two_machines$suffix.yaml" \
  --vehicle-config "deploy/config/vehicle_two_machines$suffix.yaml"
rc=$?
if [[ $rc -eq 77 ]]; then
  echo "SKIPPED: network namespaces not available (needs root and 'ip netns')"
  exit 77
fi

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
show_logs() {
  echo "---- station.log"; cat "$out/station.log" 2>/dev/null
  echo "---- vehicle.log"; cat "$out/vehicle.log" 2>/dev/null
}
[[ $rc -eq 0 ]] || fail "two_hosts.sh exited $rc"

# The verdict from the typed exit summaries (two_hosts.sh --out writes them).
"$build_dir/tests/netns/netns_summary_check" "$out/station_summary.yaml" "$out/vehicle_summary.yaml" ||
  fail "the exit summaries do not show a tracked push without rejects (above)"

if (( failures > 0 )); then show_logs; exit 1; fi
echo "PASS: $station_vendor station <-> $vehicle_vendor vehicle over a veth (two_machines$suffix configs): armed, contact, no rejects"
rm -rf "$out"
exit 0

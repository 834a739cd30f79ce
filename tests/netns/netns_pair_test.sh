#!/usr/bin/env bash
# ctest (label netns): one station + vehicle pair in two network namespaces joined by a veth
# (deploy/netns/two_hosts.sh) runs a short push-and-slide over the two-machine configs, and
# must arm, reach contact and reject nothing.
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
st="$out/station.log" ve="$out/vehicle.log"

# "<name> accepted=N v1=N v2=N ... queue_overflow=N": every verdict but accepted is a reject.
check_stream() {  # log, prefix, what, min accepted
  local line accepted rejects
  line=$(grep -m1 "^$2 accepted=" "$1") || { fail "no '$2 accepted=' line in $(basename "$1")"; return; }
  accepted=$(sed -E 's/.* accepted=([0-9]+).*/\1/' <<<"$line")
  rejects=$(sed -E 's/ queue_overflow=[0-9]+//' <<<"$line" | grep -oE '[a-z_]+=[0-9]+' |
            grep -v '^accepted=' | awk -F= '{ s += $2 } END { print s + 0 }')
  echo "$3: accepted=$accepted rejected=$rejects"
  (( accepted >= $4 )) || fail "$3: only $accepted samples accepted (expected >= $4)"
  (( rejects == 0 )) || fail "$3: $rejects samples rejected: $line"
}
check_stream "$st" "station: feedback" "station feedback" 2000
check_stream "$st" "station: state" "station vehicle_state" 100
check_stream "$ve" "vehicle: reference" "vehicle reference" 2000

arms=$(sed -nE 's/.*arms=([0-9]+).*/\1/p' "$st" | head -1)
[[ -n $arms ]] && (( arms >= 1 )) || fail "the station never armed (arms='${arms:-missing}')"
# The push is 6 N: contact must show several newtons at both ends of the link.
for f in "$st" "$ve"; do
  force=$(sed -nE 's/.*max \|f_contact\|=([0-9.]+) N.*/\1/p' "$f" | head -1)
  awk -v f="${force:-0}" 'BEGIN { exit !(f >= 3.0) }' ||
    fail "$(basename "$f"): max contact force '${force:-missing}' N < 3 N (no contact reached)"
  echo "$(basename "$f" .log): max |f_contact| = ${force:-missing} N"
done
grep -h "station: rtt_us" "$st" || true

if (( failures > 0 )); then show_logs; exit 1; fi
echo "PASS: $station_vendor station <-> $vehicle_vendor vehicle over a veth (two_machines$suffix configs): armed $arms x, contact, no rejects"
rm -rf "$out"
exit 0

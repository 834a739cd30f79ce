#!/usr/bin/env bash
# Two hosts on one machine: the vehicle and the station each in their own network namespace,
# joined by a veth pair, talking DDS over it with the two-machine configs
# (deploy/config/{vehicle,station}.yaml with the overlays {vehicle,station}_two_machines.yaml:
# unicast peers, own interface only).
# Needs root (ip netns). Everything it creates is removed on exit, also on failure/Ctrl-C.
#
#   sudo deploy/netns/two_hosts.sh [--station-vendor fastdds] [--vehicle-vendor fastdds]
#        [--build-dir build] [--scenario deploy/scenarios/push_and_slide.yaml] [--world FILE]
#        [--domain 0] [--out DIR] [--timeout 120] [--vehicle-config OVERLAY] [--station-config OVERLAY]
#
#   vehicle namespace  teleop-veh-<pid>:  vh0 10.77.0.1/24 --+
#                                                            | veth
#   station namespace  teleop-sta-<pid>:  st0 10.77.0.2/24 --+
#
# The addresses exist only inside these two namespaces; nothing is routed anywhere else.
# Order: the veth carrier up (within 5 s), the vehicle up (its --ready file exists, within
# 20 s), then the station; both sides of every stream matched (each service's own view in its
# --ready file, within 30 s: discovery over the veth takes well under 1 s idle). Each of these
# fails loudly, naming what did not come.
# Output: DIR/vehicle.log, DIR/station.log (default: a fresh folder under /tmp), the typed
# exit summaries DIR/{vehicle,station}_summary.yaml, the ready files
# DIR/{vehicle,station}_ready.yaml, and a summary on stdout. Exit codes: 0 both services ran
# and exited 0, 1 a service failed, timed out or never matched, 2 bad arguments, 77 cannot
# create network namespaces (not root / not permitted) -- the netns ctest maps 77 to SKIP.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build_dir="$source_dir/build"
station_vendor=fastdds
vehicle_vendor=fastdds
scenario=deploy/scenarios/push_and_slide.yaml
world=deploy/worlds/whiteboard.yaml
domain=0
out_dir=""
timeout_s=120
vehicle_config=deploy/config/vehicle_two_machines.yaml
station_config=deploy/config/station_two_machines.yaml
vehicle_addr=10.77.0.1
station_addr=10.77.0.2

die() { echo "two_hosts: $*" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  [[ $# -ge 2 || $1 == -h || $1 == --help ]] || die "$1 needs a value"
  case "$1" in
    --station-vendor) station_vendor=$2; shift 2 ;;
    --vehicle-vendor) vehicle_vendor=$2; shift 2 ;;
    --build-dir) build_dir=$(cd "$2" 2>/dev/null && pwd) || die "--build-dir '$2' does not exist"; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --world) world=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --out) out_dir=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --vehicle-config) vehicle_config=$2; shift 2 ;;
    --station-config) station_config=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
for v in "$station_vendor" "$vehicle_vendor"; do
  [[ $v == fastdds || $v == cyclonedds ]] || die "vendor '$v' must be fastdds or cyclonedds"
done
[[ $domain =~ ^[0-9]+$ ]] && (( domain <= 232 )) || die "--domain '$domain' must be an integer in 0..232"
[[ $timeout_s =~ ^[0-9]+$ ]] && (( timeout_s > 0 )) || die "--timeout '$timeout_s' must be a positive integer [s]"
vehicle_bin="$build_dir/services/vehicle/teleop-vehicle"
station_bin="$build_dir/services/station/teleop-station"
[[ -x $vehicle_bin ]] || die "$vehicle_bin not built"
[[ -x $station_bin ]] || die "$station_bin not built"
# Relative paths are the repository's: the services run from the source folder.
for f in "$scenario" "$world" "$vehicle_config" "$station_config"; do
  [[ -f $f || -f $source_dir/$f ]] || die "'$f' does not exist"
done

if [[ $EUID -ne 0 ]]; then
  echo "two_hosts: SKIP: needs root for 'ip netns' (running as uid $EUID)" >&2
  exit 77
fi
command -v ip >/dev/null || { echo "two_hosts: SKIP: 'ip' (iproute2) not installed" >&2; exit 77; }

[[ -n $out_dir ]] || out_dir=$(mktemp -d /tmp/two_hosts.XXXXXX)
mkdir -p "$out_dir"

ns_vehicle="teleop-veh-$$"
ns_station="teleop-sta-$$"
vehicle_pid=""
station_pid=""
created=()
cleanup() {
  local rc=$? pid
  for pid in $station_pid $vehicle_pid; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in $station_pid $vehicle_pid; do
    for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  # Deleting a namespace also deletes its end of the veth pair (and so the pair).
  for ns in "${created[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if ! ip netns add "$ns_vehicle" 2>"$out_dir/netns.err"; then
  echo "two_hosts: SKIP: cannot create a network namespace: $(cat "$out_dir/netns.err")" >&2
  exit 77
fi
created+=("$ns_vehicle")
ip netns add "$ns_station"
created+=("$ns_station")
ip link add vh0 netns "$ns_vehicle" type veth peer name st0 netns "$ns_station"
setup_ns() {  # namespace, interface, address
  ip -n "$1" link set lo up
  ip -n "$1" addr add "$3/24" dev "$2"
  ip -n "$1" link set "$2" up
  # Multicast (SPDP's default group) leaves through the veth too, so the vendors' default
  # multicast discovery works here as on a LAN; the configs use unicast peers anyway.
  ip -n "$1" route add 224.0.0.0/4 dev "$2"
}
setup_ns "$ns_vehicle" vh0 "$vehicle_addr"
setup_ns "$ns_station" st0 "$station_addr"
carrier_up() { ip -n "$ns_station" link show st0 | grep -q "LOWER_UP" && ip -n "$ns_vehicle" link show vh0 | grep -q "LOWER_UP"; }
# The veth carrier comes up asynchronously (tens of ms); 5 s is a stalled kernel, not a slow one.
for _ in $(seq 50); do carrier_up && break; sleep 0.1; done  # poll interval
carrier_up || { echo "two_hosts: FAIL: the veth carrier (vh0 in $ns_vehicle, st0 in $ns_station) is not up after 5 s" >&2; exit 1; }
{
  echo "== $ns_vehicle"; ip -n "$ns_vehicle" -brief addr
  echo "== $ns_station"; ip -n "$ns_station" -brief addr
} >"$out_dir/namespaces.txt"

echo "two_hosts: vehicle ($vehicle_vendor) in $ns_vehicle at $vehicle_addr, station ($station_vendor)" \
     "in $ns_station at $station_addr, domain $domain, scenario $scenario"
cd "$source_dir"
vehicle_ready="$out_dir/vehicle_ready.yaml" station_ready="$out_dir/station_ready.yaml"
rm -f "$vehicle_ready" "$station_ready"
# wait_ready FILE WHO PID BOUND_S [matched]: polls FILE (services/common/ready_file.hpp) until it
# exists, or until it says every stream matched; fails naming WHO, the bound and, from the
# file, the streams not matched on that side.
wait_ready() {
  local file=$1 who=$2 pid=$3 bound=$4 want=${5:-up}
  for _ in $(seq $((bound * 20))); do
    if [[ -f $file ]] && { [[ $want == up ]] || grep -q '^all_matched: true' "$file"; }; then return 0; fi
    kill -0 "$pid" 2>/dev/null || { echo "two_hosts: FAIL: the $who exited before it was $want (log: $out_dir/$who.log)" >&2; exit 1; }
    sleep 0.05  # poll interval
  done
  if [[ ! -f $file ]]; then
    echo "two_hosts: FAIL: the $who was not up within $bound s (no ready file $file)" >&2
  else
    echo "two_hosts: FAIL: within $bound s, not matched on the $who's side:" \
         "$(grep 'matched: 0}' "$file" | sed -E 's/.*stream: "([^"]*)", side: ([a-z]*).*/\1 (\2)/' | paste -sd, -)" >&2
  fi
  exit 1
}
ip netns exec "$ns_vehicle" "$vehicle_bin" --config deploy/config/vehicle.yaml --config "$vehicle_config" \
  --vendor "$vehicle_vendor" --domain "$domain" --world "$world" --duration "$((timeout_s + 5))" \
  --ready "$vehicle_ready" --summary "$out_dir/vehicle_summary.yaml" >"$out_dir/vehicle.log" 2>&1 &
vehicle_pid=$!
# A cold start of a service on a loaded 2-core machine: under 1 s idle.
wait_ready "$vehicle_ready" vehicle "$vehicle_pid" 20
ip netns exec "$ns_station" "$station_bin" --config deploy/config/station.yaml --config "$station_config" --vendor "$station_vendor" \
  --domain "$domain" --scenario "$scenario" \
  --ready "$station_ready" --summary "$out_dir/station_summary.yaml" >"$out_dir/station.log" 2>&1 &
station_pid=$!
wait_ready "$station_ready" station "$station_pid" 30 matched
wait_ready "$vehicle_ready" vehicle "$vehicle_pid" 30 matched
echo "two_hosts: every stream matched on both sides"

station_rc=""
for _ in $(seq $((timeout_s * 10))); do
  if ! kill -0 "$station_pid" 2>/dev/null; then
    wait "$station_pid" && station_rc=0 || station_rc=$?
    break
  fi
  sleep 0.1
done
if [[ -z $station_rc ]]; then
  echo "two_hosts: station did not finish within ${timeout_s} s" >&2
  kill -TERM "$station_pid" 2>/dev/null || true
  wait "$station_pid" 2>/dev/null || true
  station_rc=124
fi
station_pid=""
kill -TERM "$vehicle_pid" 2>/dev/null || true
vehicle_rc=0
wait "$vehicle_pid" || vehicle_rc=$?
vehicle_pid=""

echo "two_hosts: station exit $station_rc, vehicle exit $vehicle_rc; logs in $out_dir"
grep -hE "^station: (rtt_us|feedback|state|references)" "$out_dir/station.log" | sed 's/^/  /' || true
grep -hE "^vehicle: (reference|mode=|feedback sent)" "$out_dir/vehicle.log" | sed 's/^/  /' || true
[[ $station_rc -eq 0 && $vehicle_rc -eq 0 ]] || exit 1
exit 0

#!/usr/bin/env bash
# Raw Cyclone latency floor on loopback, with the same domain settings our backend uses in
# its loopback profile (cyclonedds_xml.cpp): 127.0.0.1, AllowMulticast=false, unicast peer
# 127.0.0.1, ParticipantIndex auto, SHM off. Not a test: run by hand, read the numbers.
#
#   common/transport/test/cyclonedds/ddsperf_floor.sh [duration_s] [domain_id]
#
# Runs `ddsperf pong` and `ddsperf ping` as two processes, first paced at 1 kHz (our control
# rate), then back-to-back (next ping as soon as the pong is in). ddsperf prints one line per
# second per peer, e.g.
#   ... ping ... mean 21.3us min 15.2us 50% 19.9us 90% 26.1us 99% 60.2us max 310us cnt 1000
# where the latencies are ONE-WAY = round trip / 2 (ddsperf halves the measured RTT).
# Requires Debian's cyclonedds-tools (/usr/bin/ddsperf).
set -euo pipefail

duration=${1:-10}
domain=${2:-199}
command -v ddsperf >/dev/null || { echo "ddsperf not found (apt install cyclonedds-tools)" >&2; exit 2; }

export CYCLONEDDS_URI='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers><LeaseDuration>10 s</LeaseDuration></Discovery><SharedMemory><Enable>false</Enable></SharedMemory></Domain></CycloneDDS>'

run() {
  local label=$1; shift
  echo "== $label (domain $domain, ${duration} s, one-way = RTT/2) =="
  ddsperf -i "$domain" -D $((duration + 3)) pong >/dev/null &
  local pong=$!
  sleep 1
  # Summary lines only (per-second "ping" statistics); -Qminmatch makes a failed discovery
  # visible as exit status 1 instead of silence.
  ddsperf -i "$domain" -D "$duration" -Qminmatch:1 -Qinitwait:5 "$@" | grep -E " size [0-9]+ mean |timed out" || true
  wait "$pong" || true
}

run "paced at 1 kHz" ping 1000Hz
run "back-to-back" ping

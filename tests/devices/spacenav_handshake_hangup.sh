#!/usr/bin/env bash
# The station started on a SpaceMouse whose daemon accepts the connection and hangs up during
# the handshake, at each point of it: the station exits with code 2 and one line naming the
# socket and what happened (not SIGPIPE's silent 141: every service ignores SIGPIPE).
#   spacenav_handshake_hangup.sh <build dir> <source dir> <work dir>
set -euo pipefail
build="$1" src="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "spacenav_handshake_hangup: FAIL: $*" >&2; exit 1; }
stand_in="$build/common/devices/spacenav/test/spacenavd_stand_in"
printf 'haptic:\n  backend: spacenav\n' > "$work/spacenav.yaml"

for point in on_accept after_request mid_reply after_reply; do
  sock="$work/$point.sock"
  "$stand_in" --hang-up "$point" "$sock" > "$work/$point.stand_in.out" 2>&1 &
  daemon=$!
  # The stand-in is listening once its socket exists (bounded: it exits after 30 s alone).
  while [ ! -S "$sock" ]; do kill -0 "$daemon" 2>/dev/null || fail "$point: stand-in died"; sleep 0.02; done
  rc=0
  out=$(cd "$src" && SPNAV_SOCKET="$sock" "$build/services/station/teleop-station" \
          --config deploy/config/station.yaml --config "$work/spacenav.yaml" --duration 1 2>&1) || rc=$?
  wait "$daemon" || fail "$point: the stand-in saw no client"
  [ "$rc" -eq 2 ] || { echo "$out"; fail "$point: exit $rc (want 2)"; }
  case "$point" in after_reply) what="after granting protocol v1" ;; *) what="before answering the protocol request" ;; esac
  expected="teleop-station: haptic device 'spacenav' (station.yaml): spacenavd at $sock (\$SPNAV_SOCKET): the daemon accepted the connection and closed it during the handshake ($what"
  grep -qF -- "$expected" <<<"$out" || { echo "$out"; fail "$point: message lacks: $expected"; }
  echo "ok: $point: exit 2: $(grep -F 'teleop-station:' <<<"$out")"
done

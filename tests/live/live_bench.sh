#!/usr/bin/env bash
# Live-view load benchmark (not a ctest entry): the 1 kHz live_feed loop with 0, 1 and 3
# Foxglove clients (tests/tools/live_client.mjs, subscribed to every channel at the default
# 50 Hz), REPEAT runs each. Prints one line per run: clients, loop lateness p99/p99.9 [us],
# process CPU [% of one core], Message Data frames sent.
#   tests/live/live_bench.sh BUILD_DIR [SECONDS=20] [REPEAT=2]
set -euo pipefail
build="${1:?usage: live_bench.sh BUILD_DIR [SECONDS] [REPEAT]}"
seconds="${2:-20}"
repeat="${3:-2}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
feed="$build/tests/live/live_feed"
client="$here/tests/tools/live_client.mjs"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

printf "%-8s %-12s %-13s %-10s %s\n" clients late_p99_us late_p999_us cpu_pct frames_sent
for r in $(seq "$repeat"); do
  for n in 0 1 3; do
    "$feed" --duration "$seconds" --clients "$n" > "$out/feed" 2>/dev/null &
    feed_pid=$!
    until grep -q '^port ' "$out/feed" 2>/dev/null; do sleep 0.05; done
    port="$(awk '/^port /{print $2}' "$out/feed")"
    pids=()
    for i in $(seq "$n"); do
      node "$client" "ws://127.0.0.1:$port" --seconds "$((seconds + 30))" > /dev/null 2>&1 &
      pids+=($!)
    done
    wait "$feed_pid"
    for p in "${pids[@]}"; do wait "$p" || true; done
    python3 - "$n" "$out/feed" <<'PY'
import json, sys
n, path = sys.argv[1], sys.argv[2]
s = json.loads(open(path).read().splitlines()[-1])
print(f"{n:<8} {s['late_p99_us']:<12} {s['late_p999_us']:<13} {100 * s['cpu_s'] / s['wall_s']:<10.1f} {s['live']['messages_sent']}")
PY
  done
done

#!/usr/bin/env bash
# Latency suite: round-trip time through our transport (teleop-linkcheck) for every vendor
# pair, beside the raw vendor floor (Cyclone ddsperf, fastdds_raw_pingpong) measured in the
# same run, plus the in-band control RTT of a short station + vehicle run. A benchmark, not a
# CI test: it takes ~6 min and its numbers depend on the machine's load.
#
#   tests/latency/run_latency_suite.sh [--build-dir build] [--out DIR] [--duration 10]
#        [--rounds 5] [--warmup 1] [--pairs "fastdds:fastdds cyclonedds:cyclonedds ..."]
#        [--modes "paced flood"] [--no-raw] [--no-inband] [--inband-duration 8]
#        [--late skip|catchup] [--domain-base 205] [--quick]
#
# A pair is ping_vendor:pong_vendor ("fastdds:cyclonedds" = the pinging side, like the
# station, on Fast DDS and the answering side on Cyclone). Modes: paced = one ping per 1 ms
# (our control rate), flood = back-to-back (next ping as soon as the pong is in).
# Each combination is measured for --duration seconds in total, split into --rounds rounds
# (each after its own warm-up) that alternate ours and the raw floor. --late: what our paced
# pinger does when it wakes up late (teleop-linkcheck --late): skip the missed slots
# (default, a fixed-rate loop) or catch up after the pong in flight as fastdds_raw_pingpong
# does (see README.md, "paced p50").
# Results go to DIR (default build-dir/latency-<date>): results.csv, results.md, rtt_hist.png
# (if matplotlib is importable), the RTT samples of every run of ours, and every log.
# --quick: one pair (fastdds:fastdds), paced, 1 s after 0.5 s warm-up, one round, raw
# Fast DDS floor only, no in-band run -- what the ctest smoke test runs.
#
# Exit codes: 0 ok, 1 a run produced no numbers, 2 bad arguments / missing tools.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build_dir="$source_dir/build"
out_dir=""
duration=10
warmup=1
rounds=5
late=skip
pairs="fastdds:fastdds cyclonedds:cyclonedds fastdds:cyclonedds cyclonedds:fastdds"
modes="paced flood"
do_raw=1
raw_vendors="fastdds cyclonedds cyclonedds_listener"
do_inband=1
inband_duration=8
domain_base=205

die() { echo "run_latency_suite: $*" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir=$(cd "$2" && pwd) || die "--build-dir '$2' does not exist"; shift 2 ;;
    --out) out_dir=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --late) late=$2; shift 2 ;;
    --pairs) pairs=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    --no-raw) do_raw=0; shift ;;
    --no-inband) do_inband=0; shift ;;
    --inband-duration) inband_duration=$2; shift 2 ;;
    --domain-base) domain_base=$2; shift 2 ;;
    --quick) pairs="fastdds:fastdds"; modes="paced"; duration=1; warmup=0.5; rounds=1; raw_vendors="fastdds"
             do_inband=0; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$duration" =~ ^[0-9]+(\.[0-9]+)?$ ]] || die "--duration '$duration' must be a positive number of seconds"
[[ "$warmup" =~ ^[0-9]+(\.[0-9]+)?$ ]] || die "--warmup '$warmup' must be a number of seconds"
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || die "--rounds '$rounds' must be a positive integer"
[[ $late == skip || $late == catchup ]] || die "--late '$late' must be skip or catchup"
[[ "$domain_base" =~ ^[0-9]+$ ]] && (( domain_base + 24 <= 232 )) ||
  die "--domain-base '$domain_base' must be an integer <= 208 (the suite uses 24 domain ids)"
for mode in $modes; do
  [[ $mode == paced || $mode == flood ]] || die "--modes: '$mode' is not paced or flood"
done
for pair in $pairs; do
  [[ $pair =~ ^(fastdds|cyclonedds):(fastdds|cyclonedds)$ ]] ||
    die "--pairs: '$pair' must be ping_vendor:pong_vendor with vendors fastdds|cyclonedds"
done

linkcheck="$build_dir/services/linkcheck/teleop-linkcheck"
station="$build_dir/services/station/teleop-station"
vehicle="$build_dir/services/vehicle/teleop-vehicle"
raw_fastdds="$build_dir/common/transport/test/fastdds/fastdds_raw_pingpong"
[[ -x $linkcheck ]] || die "$linkcheck not built (ninja -C $build_dir teleop-linkcheck)"
if (( do_inband )); then
  [[ -x $station && -x $vehicle ]] || die "teleop-station / teleop-vehicle not built in $build_dir"
fi

[[ -n $out_dir ]] || out_dir="$build_dir/latency-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out_dir"
out_dir=$(cd "$out_dir" && pwd)
manifest="$out_dir/manifest.tsv"
printf 'kind\tping\tpong\tmode\tround\tlog\tsamples\n' >"$manifest"
{
  echo "date: $(date -Is)"
  echo "host: $(uname -n) $(uname -r), $(nproc) cores"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "git: $(git -C "$source_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "duration: ${duration} s in ${rounds} rounds, each after ${warmup} s warm-up; paced late policy of ours: $late"
} >"$out_dir/environment.txt"

# Every background process we start, so a failure or Ctrl-C never leaves one behind.
children=()
cleanup() {
  local pid
  for pid in "${children[@]}"; do stop_child "$pid"; done
}
trap cleanup EXIT
trap 'exit 130' INT TERM

stop_child() {  # pid: SIGTERM, then SIGKILL if it does not go within 3 s
  local pid=$1 i
  kill -TERM "$pid" 2>/dev/null || return 0
  for i in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

failures=0
# One domain id per measured combination, the same in every round (each run stops cleanly
# before the next starts).
declare -A domain_of
next_id=$domain_base
domain_for() {  # key -> $domain
  if [[ -z ${domain_of[$1]:-} ]]; then next_id=$((next_id + 1)); domain_of[$1]=$next_id; fi
  domain=${domain_of[$1]}
}
round_s=$(awk -v d="$duration" -v r="$rounds" 'BEGIN { printf "%.3f", d / r }')

run_ours() {  # ping_vendor pong_vendor mode round
  local ping_v=$1 pong_v=$2 mode=$3 r=$4 tag pong_pid
  domain_for "ours_${ping_v}_${pong_v}_${mode}"
  tag="ours_${ping_v}_${pong_v}_${mode}_r$r"
  "$linkcheck" --role pong --vendor "$pong_v" --domain "$domain" --loopback \
    >"$out_dir/$tag.pong.log" 2>&1 &
  pong_pid=$!; children+=("$pong_pid")
  if ! "$linkcheck" --role ping --vendor "$ping_v" --domain "$domain" --loopback \
       --mode "$mode" --rate 1000 --duration "$round_s" --warmup "$warmup" --late "$late" \
       --csv "$out_dir/$tag.csv" --label "$ping_v->$pong_v" >"$out_dir/$tag.log" 2>&1; then
    echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
  fi
  stop_child "$pong_pid"
  echo "   ours $ping_v->$pong_v $mode round $r: $(grep -ho 'n=.*p99=[0-9.]*' "$out_dir/$tag.log" | head -1)"
  printf 'ours\t%s\t%s\t%s\t%s\t%s\t%s\n' "$ping_v" "$pong_v" "$mode" "$r" "$tag.log" "$tag.csv" >>"$manifest"
}

# Cyclone floor: ddsperf with the loopback settings of our backend (cyclonedds_xml.cpp), best
# effort (-u) like our high-rate QoS, a 40-byte sample like our Ping. ddsperf prints
# per-second ONE-WAY percentiles (RTT/2); the report doubles them.
cyclone_loopback_uri='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers><LeaseDuration>10 s</LeaseDuration></Discovery><SharedMemory><Enable>false</Enable></SharedMemory></Domain></CycloneDDS>'
run_raw() {  # vendor mode round
  local v=$1 mode=$2 r=$3 tag pong_pid total raw_mode rate trigger
  domain_for "raw_${v}_${mode}"
  tag="raw_${v}_${mode}_r$r"
  if [[ $v == cyclonedds* ]]; then
    command -v ddsperf >/dev/null || return 0
    # ddsperf runs whole seconds; the report drops the lines of the warm-up and the first
    # line after matching. One more second for that line.
    total=$(awk -v d="$round_s" -v w="$warmup" 'BEGIN { printf "%d", d + w + 0.999 + 1 }')
    # "cyclonedds": the ping side takes the pongs on a waitset thread, i.e. wakes up a
    # thread per pong as our Subscriber::wait does (the pong answers from its listener, as
    # ours). "cyclonedds_listener": ddsperf's default, the ping side computes the RTT in its
    # listener with no thread wake-up -- the lower, not like-for-like floor.
    trigger=waitset; [[ $v == cyclonedds_listener ]] && trigger=listener
    CYCLONEDDS_URI=$cyclone_loopback_uri ddsperf -i "$domain" -D $((total + 4)) -u pong \
      >"$out_dir/$tag.pong.log" 2>&1 &
    pong_pid=$!; children+=("$pong_pid")
    # No pause for the pong to come up: the ping waits for it (-Qminmatch:1, within
    # -Qinitwait:10 s, else it fails).
    rate=(); [[ $mode == paced ]] && rate=(1000Hz)
    if ! CYCLONEDDS_URI=$cyclone_loopback_uri ddsperf -i "$domain" -D "$total" -u \
         -Qminmatch:1 -Qinitwait:10 ping "${rate[@]}" size 40 "$trigger" >"$out_dir/$tag.log" 2>&1; then
      echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
    fi
  else
    [[ -x $raw_fastdds ]] || return 0
    raw_mode=$mode; [[ $mode == flood ]] && raw_mode=backtoback
    "$raw_fastdds" --role pong --domain "$domain" >"$out_dir/$tag.pong.log" 2>&1 &
    pong_pid=$!; children+=("$pong_pid")
    if ! "$raw_fastdds" --role ping --domain "$domain" --mode "$raw_mode" \
         --seconds "$round_s" --warmup "$warmup" >"$out_dir/$tag.log" 2>&1; then
      echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
    fi
  fi
  stop_child "$pong_pid"
  echo "   raw $v $mode round $r done"
  printf 'raw\t%s\t%s\t%s\t%s\t%s\t-\n' "$v" "$v" "$mode" "$r" "$tag.log" >>"$manifest"
}

if (( do_raw )); then
  for v in $raw_vendors; do
    [[ $v == cyclonedds* ]] && ! command -v ddsperf >/dev/null &&
      echo "run_latency_suite: ddsperf not found (apt install cyclonedds-tools): no Cyclone floor" >&2
    [[ $v == fastdds && ! -x $raw_fastdds ]] &&
      echo "run_latency_suite: $raw_fastdds not built (benchmarks off?): no Fast DDS floor" >&2
  done
fi

# --- ours and the raw floor, interleaved ------------------------------------------------
# On a shared, loaded machine the load drifts over minutes; measuring ours and the raw
# floor in alternating short rounds puts both under the same load, and the report takes
# the ratio per round (median over rounds).
for r in $(seq "$rounds"); do
  for mode in $modes; do
    echo "== round $r/$rounds, $mode (${round_s} s each after ${warmup} s warm-up)"
    for pair in $pairs; do
      ping_v=${pair%%:*}; pong_v=${pair##*:}
      run_ours "$ping_v" "$pong_v" "$mode" "$r"
      if (( do_raw )) && [[ $ping_v == "$pong_v" ]] && [[ " $raw_vendors " == *" $ping_v "* ]]; then
        run_raw "$ping_v" "$mode" "$r"
      fi
    done
    # A floor whose same-vendor pair is not in --pairs is still needed by mixed pairs.
    if (( do_raw )); then
      for v in $raw_vendors; do
        [[ " $pairs " == *" $v:$v "* ]] || run_raw "$v" "$mode" "$r"
      done
    fi
  done
done

# --- in-band control RTT: station + vehicle over DDS -----------------------------------
# The station stamps each Reference, the vehicle echoes the last one in its Feedback; the
# RTT includes up to one 1 ms loop period on each side (samples are read once per tick).
if (( do_inband )); then
  for pair in $pairs; do
    station_v=${pair%%:*}; vehicle_v=${pair##*:}
    domain_for "inband_${station_v}_${vehicle_v}"
    tag="inband_${station_v}_${vehicle_v}"
    echo "== in-band station $station_v -> vehicle $vehicle_v, ${inband_duration} s (domain $domain)"
    (cd "$source_dir" && exec "$vehicle" --config deploy/config/vehicle.yaml --vendor "$vehicle_v" \
       --domain "$domain" --duration "$(awk -v d="$inband_duration" 'BEGIN { print d + 3 }')") \
      >"$out_dir/$tag.vehicle.log" 2>&1 &
    vehicle_pid=$!; children+=("$vehicle_pid")
    if ! (cd "$source_dir" && exec "$station" --config deploy/config/station.yaml \
            --vendor "$station_v" --domain "$domain" --duration "$inband_duration") \
         >"$out_dir/$tag.log" 2>&1; then
      echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
    fi
    stop_child "$vehicle_pid"
    grep -h "station: rtt_us" "$out_dir/$tag.log" | sed 's/^/   /' || true
    printf 'inband\t%s\t%s\t1kHz_loop\t1\t%s\t-\n' "$station_v" "$vehicle_v" "$tag.log" >>"$manifest"
  done
fi

echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >>"$out_dir/environment.txt"

# --- report ---------------------------------------------------------------------------
python=""
for p in "${TELEOP_PYTHON:-}" python3 /usr/bin/python3; do
  [[ -n $p ]] && command -v "$p" >/dev/null || continue
  [[ -z $python ]] && python=$p
  if "$p" -c 'import matplotlib' 2>/dev/null; then python=$p; break; fi
done
[[ -n $python ]] || die "no python3 found for the report"
report_status=0
"$python" "$here/latency_report.py" "$out_dir" || report_status=$?
echo "results in $out_dir"
if (( failures > 0 )); then echo "run_latency_suite: $failures run(s) failed" >&2; exit 1; fi
exit "$report_status"

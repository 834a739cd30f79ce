#!/usr/bin/env bash
# Latency suite: round-trip time through our transport (teleop-linkcheck) for every vendor
# pair, beside the raw vendor floor (Cyclone ddsperf, fastdds_raw_pingpong) measured in the
# same run, plus the in-band control RTT of a short station + vehicle run. A benchmark, not a
# CI test: it takes ~4 min and its numbers depend on the machine's load.
#
#   tests/latency/run_latency_suite.sh [--build-dir build] [--out DIR] [--duration 10]
#        [--warmup 2] [--pairs "fastdds:fastdds cyclonedds:cyclonedds ..."]
#        [--modes "paced flood"] [--no-raw] [--no-inband] [--inband-duration 8]
#        [--domain-base 205] [--quick]
#
# A pair is ping_vendor:pong_vendor ("fastdds:cyclonedds" = the pinging side, like the
# station, on Fast DDS and the answering side on Cyclone). Modes: paced = one ping per 1 ms
# (our control rate), flood = back-to-back (next ping as soon as the pong is in).
# Results go to DIR (default build-dir/latency-<date>): results.csv, results.md, rtt_hist.png
# (if matplotlib is importable), one rtt_*.csv of samples per run of ours, and every log.
# --quick: one pair (fastdds:fastdds), paced, 1 s after 0.5 s warm-up, raw Fast DDS floor
# only, no in-band run -- what the ctest smoke test runs.
#
# Exit codes: 0 ok, 1 a run produced no numbers, 2 bad arguments / missing tools.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build_dir="$source_dir/build"
out_dir=""
duration=10
warmup=2
pairs="fastdds:fastdds cyclonedds:cyclonedds fastdds:cyclonedds cyclonedds:fastdds"
modes="paced flood"
do_raw=1
raw_vendors="fastdds cyclonedds"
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
    --pairs) pairs=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    --no-raw) do_raw=0; shift ;;
    --no-inband) do_inband=0; shift ;;
    --inband-duration) inband_duration=$2; shift 2 ;;
    --domain-base) domain_base=$2; shift 2 ;;
    --quick) pairs="fastdds:fastdds"; modes="paced"; duration=1; warmup=0.5; raw_vendors="fastdds"
             do_inband=0; shift ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$duration" =~ ^[0-9]+(\.[0-9]+)?$ ]] || die "--duration '$duration' must be a positive number of seconds"
[[ "$warmup" =~ ^[0-9]+(\.[0-9]+)?$ ]] || die "--warmup '$warmup' must be a number of seconds"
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
printf 'kind\tping\tpong\tmode\tlog\tsamples\n' >"$manifest"
{
  echo "date: $(date -Is)"
  echo "host: $(uname -n) $(uname -r), $(nproc) cores"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "git: $(git -C "$source_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "duration: ${duration} s after ${warmup} s warm-up"
} >"$out_dir/environment.txt"

# Every background process we start, so a failure or Ctrl-C never leaves one behind.
children=()
cleanup() {
  local pid
  for pid in "${children[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  sleep 0.2
  for pid in "${children[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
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

domain=$domain_base
next_domain() { domain=$((domain + 1)); }
failures=0

# --- ours: teleop-linkcheck ------------------------------------------------------------
for pair in $pairs; do
  ping_v=${pair%%:*}; pong_v=${pair##*:}
  for mode in $modes; do
    next_domain
    tag="ours_${ping_v}_${pong_v}_${mode}"
    echo "== ours $ping_v -> $pong_v, $mode (domain $domain)"
    "$linkcheck" --role pong --vendor "$pong_v" --domain "$domain" --loopback \
      >"$out_dir/$tag.pong.log" 2>&1 &
    pong_pid=$!; children+=("$pong_pid")
    if ! "$linkcheck" --role ping --vendor "$ping_v" --domain "$domain" --loopback \
         --mode "$mode" --rate 1000 --duration "$duration" --warmup "$warmup" \
         --csv "$out_dir/$tag.csv" --label "$ping_v->$pong_v" >"$out_dir/$tag.log" 2>&1; then
      echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
    fi
    stop_child "$pong_pid"
    grep -h "rtt_us" "$out_dir/$tag.log" | sed 's/^/   /' || true
    printf 'ours\t%s\t%s\t%s\t%s\t%s\n' "$ping_v" "$pong_v" "$mode" "$tag.log" "$tag.csv" >>"$manifest"
  done
done

# --- raw vendor floor --------------------------------------------------------------------
# Cyclone: ddsperf with the loopback settings of our backend (cyclonedds_xml.cpp), best
# effort (-u) like our high-rate QoS, a 40-byte sample like our Ping. ddsperf prints
# per-second ONE-WAY percentiles (RTT/2); the report doubles them.
cyclone_loopback_uri='<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers><LeaseDuration>10 s</LeaseDuration></Discovery><SharedMemory><Enable>false</Enable></SharedMemory></Domain></CycloneDDS>'
if (( do_raw )); then
  for v in $raw_vendors; do
    for mode in $modes; do
      next_domain
      tag="raw_${v}_${mode}"
      if [[ $v == cyclonedds ]]; then
        if ! command -v ddsperf >/dev/null; then
          echo "   ddsperf not found (apt install cyclonedds-tools): no Cyclone floor" >&2; continue
        fi
        echo "== raw cyclonedds ddsperf, $mode (domain $domain)"
        total=$(awk -v d="$duration" -v w="$warmup" 'BEGIN { printf "%d", d + w + 0.999 }')
        CYCLONEDDS_URI=$cyclone_loopback_uri ddsperf -i "$domain" -D $((total + 4)) -u pong \
          >"$out_dir/$tag.pong.log" 2>&1 &
        pong_pid=$!; children+=("$pong_pid")
        sleep 0.5
        rate=(); [[ $mode == paced ]] && rate=(1000Hz)
        if ! CYCLONEDDS_URI=$cyclone_loopback_uri ddsperf -i "$domain" -D "$total" -u \
             -Qminmatch:1 -Qinitwait:10 ping "${rate[@]}" size 40 >"$out_dir/$tag.log" 2>&1; then
          echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
        fi
        stop_child "$pong_pid"
      else
        if [[ ! -x $raw_fastdds ]]; then
          echo "   $raw_fastdds not built (benchmarks off?): no Fast DDS floor" >&2; continue
        fi
        echo "== raw fastdds fastdds_raw_pingpong, $mode (domain $domain)"
        raw_mode=$mode; [[ $mode == flood ]] && raw_mode=backtoback
        "$raw_fastdds" --role pong --domain "$domain" >"$out_dir/$tag.pong.log" 2>&1 &
        pong_pid=$!; children+=("$pong_pid")
        if ! "$raw_fastdds" --role ping --domain "$domain" --mode "$raw_mode" \
             --seconds "$duration" --warmup "$warmup" >"$out_dir/$tag.log" 2>&1; then
          echo "   FAILED, see $out_dir/$tag.log" >&2; failures=$((failures + 1))
        fi
        stop_child "$pong_pid"
      fi
      printf 'raw\t%s\t%s\t%s\t%s\t-\n' "$v" "$v" "$mode" "$tag.log" >>"$manifest"
    done
  done
fi

# --- in-band control RTT: station + vehicle over DDS -----------------------------------
# The station stamps each Reference, the vehicle echoes the last one in its Feedback; the
# RTT includes up to one 1 ms loop period on each side (samples are read once per tick).
if (( do_inband )); then
  for pair in $pairs; do
    station_v=${pair%%:*}; vehicle_v=${pair##*:}
    next_domain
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
    printf 'inband\t%s\t%s\t1kHz_loop\t%s\t-\n' "$station_v" "$vehicle_v" "$tag.log" >>"$manifest"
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

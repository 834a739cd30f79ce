#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in their own build folder, seeds
# their corpora from valid inputs, replays the saved regressions, then fuzzes every target.
# Fails (exit 1) on any finding; exits 77 (ctest: skipped) if clang is missing.
#
#   tests/fuzz/run_fuzz.sh [--smoke]          fixed executions per target (the ctest fuzz_smoke):
#                                             10^6, 10^5 for the two YAML targets (see below)
#   tests/fuzz/run_fuzz.sh --long [SECONDS]   SECONDS per target (default 600), no run limit
#   options: --runs N          executions per target instead of the smoke figures
#            --build-dir DIR   clang build folder (default <source>/build-fuzz-clang)
#            --targets "a b"   subset, e.g. "config scenario"
#            --jobs N          targets fuzzed at once (default 2)
#
# Findings land in <build-dir>/artifacts/<target>/ (crash-*, leak-*, timeout-*); to keep one as
# a regression, copy it to tests/fuzz/regressions/<target>/ (see README.md).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/../.." && pwd)
mode=smoke
runs=""
# Smoke executions per target. 10^6 where the budget allows it; the YAML targets run about
# 2-3 thousand inputs per CPU second under ASan (yaml-cpp allocates a node per token), so
# 10^6 of them would take ~10 CPU minutes each: they get fewer here and time in --long.
declare -A smoke_runs=([cdr_validate]=1000000 [fastdds_deserialize]=1000000 [mcap_reader]=1000000
                       [config]=100000 [scenario]=100000)
seconds=600
build=""
targets="cdr_validate fastdds_deserialize config scenario mcap_reader"
jobs=2

while [[ $# -gt 0 ]]; do
  case "$1" in
    --smoke) mode=smoke; shift ;;
    --long) mode=long; shift
            if [[ $# -gt 0 && "$1" =~ ^[0-9]+$ ]]; then seconds=$1; shift; fi ;;
    --runs) runs=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --targets) targets=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "run_fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
build=${build:-$src/build-fuzz-clang}

if ! command -v clang++ >/dev/null || ! command -v clang >/dev/null; then
  echo "run_fuzz.sh: clang/clang++ not found: fuzzing skipped" >&2
  exit 77
fi

t_start=$(date +%s)
# ---- clang build (configured once; later runs are incremental) --------------------------
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only"
if [[ ! -f "$build/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S "$src" -B "$build" -G Ninja -Wno-dev \
    -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS="$san" \
    -DTELEOP_BUILD_FUZZERS=ON -DTELEOP_BUILD_TESTS=OFF -DTELEOP_BUILD_BENCHMARKS=OFF \
    -DCMAKE_PROJECT_teleop_INCLUDE="$here/project_hook.cmake" >"$build.configure.log" 2>&1 || {
      cat "$build.configure.log" >&2; echo "run_fuzz.sh: clang configure failed" >&2; exit 1; }
fi
ninja -C "$build" -j2 teleop_fuzzers >"$build/fuzz-ninja.log" 2>&1 || {
  tail -50 "$build/fuzz-ninja.log" >&2; echo "run_fuzz.sh: clang build failed" >&2; exit 1; }
t_built=$(date +%s)
echo "clang build: $((t_built - t_start)) s"

# ---- seeds ------------------------------------------------------------------------------
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds/config" "$seeds/scenario"
"$build/fuzz/teleop_fuzz_make_seeds" "$seeds"
# Comments stripped: mutations spent inside comments exercise nothing.
strip_comments() { sed -E 's/[[:space:]]+#.*$//; /^[[:space:]]*#/d; /^[[:space:]]*$/d' "$1" >"$2/$(basename "$1")"; }
for f in "$src"/deploy/config/*.yaml; do strip_comments "$f" "$seeds/config"; done
for f in "$src"/deploy/scenarios/*.yaml; do strip_comments "$f" "$seeds/scenario"; done

# ---- replay + fuzz ----------------------------------------------------------------------
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
run_target() {  # target -> log in $build/logs/<target>.log
  local t=$1 bin=$build/fuzz/fuzz_$1 log=$build/logs/$1.log
  local corpus=$build/corpus/$t artifacts=$build/artifacts/$t/
  mkdir -p "$corpus" "$artifacts" "$seeds/$t"
  local n=${runs:-${smoke_runs[$t]:-1000000}}
  echo "$n" >"$build/logs/$t.want"
  local limit=(-runs="$n")
  [[ $mode == long ]] && limit=(-max_total_time="$seconds")
  # -timeout: one input taking 10 s is a hang; rss 2 GB: these parsers need a few MB.
  set +e
  "$bin" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$corpus" "$seeds/$t" >"$log" 2>&1
  echo $? >"$build/logs/$t.rc"
}

mkdir -p "$build/logs"
present=()
for t in $targets; do
  if [[ ! -x "$build/fuzz/fuzz_$t" ]]; then
    echo "fuzz_$t: not built (see the configure log): skipped"
    continue
  fi
  present+=("$t")
  # Every saved finding must stay fixed; one process per file so each failure is named.
  reg=$here/regressions/$t
  for f in "$reg"/*; do
    [[ -f $f ]] || continue
    rlog=$build/logs/$t.regression.$(basename "$f").log
    if "$build/fuzz/fuzz_$t" -runs=1 "$f" >"$rlog" 2>&1; then
      echo "fuzz_$t: regression $(basename "$f") passes"
    else
      echo "fuzz_$t: REGRESSION FAILS: tests/fuzz/regressions/$t/$(basename "$f") (log: $rlog)"
      grep -m2 -E "FUZZ FINDING|ERROR: AddressSanitizer|runtime error" "$rlog" | cut -c1-300 || true
      status=1
    fi
  done
done

running=0
for t in "${present[@]}"; do
  if (( running >= jobs )); then wait -n || true; running=$((running - 1)); fi
  rm -f "$build/logs/$t.rc"
  run_target "$t" &
  running=$((running + 1))
done

wait
for t in "${present[@]}"; do
  rc=$(cat "$build/logs/$t.rc" 2>/dev/null || echo 99)
  log=$build/logs/$t.log
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 || true)
  if [[ $rc -ne 0 ]]; then
    echo "fuzz_$t: FINDING (exit $rc) after ${execs:-?} executions; log: $log"
    grep -m5 -E "FUZZ FINDING|ERROR: |runtime error|SUMMARY" "$log" || true
    ls "$build/artifacts/$t" 2>/dev/null | sed 's/^/    artifact: /'
    status=1
  else
    echo "fuzz_$t: ${execs:-?} executions, ${rate:-?} exec/s, $cov, no finding"
    want=$(cat "$build/logs/$t.want")
    if [[ $mode == smoke && ${execs:-0} -lt $want ]]; then
      echo "fuzz_$t: fewer than $want executions"; status=1
    fi
  fi
done
echo "total: $(( $(date +%s) - t_start )) s (build $((t_built - t_start)) s)"
exit $status

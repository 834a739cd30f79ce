#!/usr/bin/env bash
# ctest smoke test of the latency suite (label latency): the suite's tools run and give
# numbers for one pair. `run_latency_suite.sh --quick`: Fast DDS -> Fast DDS through our
# transport and the raw Fast DDS floor, paced at 1 kHz for 1 s. Asserts that both rows
# exist with a positive p50 <= p99, and that the report has the ratio row. No timing
# assertion: the numbers themselves are the benchmark's business (README.md).
#
#   latency_smoke_test.sh BUILD_DIR
set -uo pipefail
[[ $# -eq 1 ]] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$(mktemp -d /tmp/latency_smoke.XXXXXX)
"$here/run_latency_suite.sh" --quick --build-dir "$1" --out "$out" --domain-base 170
rc=$?
fail() { echo "FAIL: $*"; cat "$out"/*.log 2>/dev/null | tail -40; exit 1; }
[[ $rc -eq 0 ]] || fail "run_latency_suite.sh --quick exited $rc"
csv="$out/results.csv"
[[ -f $csv ]] || fail "no $csv"
check_row() {  # kind, label
  local row p50 p99 n
  row=$(awk -F, -v k="$1" '$1 == k && $2 == "fastdds" && $3 == "fastdds" && $4 == "paced"' "$csv")
  [[ -n $row ]] || fail "$2: no row in results.csv"
  n=$(cut -d, -f5 <<<"$row"); p50=$(cut -d, -f6 <<<"$row"); p99=$(cut -d, -f8 <<<"$row")
  awk -v n="$n" -v a="$p50" -v b="$p99" 'BEGIN { exit !(n >= 100 && a > 0 && a <= b) }' ||
    fail "$2: n=$n p50='$p50' p99='$p99' (want n >= 100 and 0 < p50 <= p99)"
  echo "$2: n=$n p50=$p50 us p99=$p99 us"
}
check_row ours "ours fastdds->fastdds"
check_row raw "raw fastdds floor"
grep -qE '^\| fastdds->fastdds \| paced 1 kHz \| [0-9.]+ \| [0-9.]+ \| [0-9.]+ \[[0-9.]+-[0-9.]+\] \|' "$out/results.md" ||
  fail "results.md has no ratio row for fastdds->fastdds"
echo "PASS: latency suite tools run and report numbers (output in $out)"

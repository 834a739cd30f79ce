#!/usr/bin/env bash
# Repeats every multi-process test (the ctest entries with one of the labels below: real
# services, peers or vendors in separate processes) N times each, optionally beside a
# competing CPU-bound process, and prints a table test / passes / fails.
# Not part of ctest/CI (20 repeats of the 60-odd multi-process tests take hours); run it by hand:
#
#   tests/soak/repeat_multiprocess.sh [-b BUILD_DIR] [-n N] [-L LABEL_REGEX] [-R NAME_REGEX]
#                                     [-E EXCLUDE_REGEX] [-l] [-o OUT_DIR] [-t]
#
#   -b  build folder (default ./build)
#   -n  repeats per test (default 20)
#   -L  ctest label regex selecting the tests (default: the multi-process labels,
#       'integration|fault|security|netns|dds|arming|scale'); `ctest -N -L REGEX` lists them
#   -R  only tests whose name matches this regex;  -E  skip tests whose name matches it
#   -l  load: one competing `yes >/dev/null` runs for the whole time (started and stopped here)
#   -o  folder for the ctest output of each test (default: a fresh folder under /tmp)
#   -t  list the selected tests and exit
#
# Each test runs with `ctest -R '^name$' --repeat until-fail:K`, K the repeats still owed, and
# again after a failure until N runs are done, so a failure does not hide the runs after it:
# passes + fails = N (unless a run hangs past its ctest TIMEOUT, which counts as a fail).
# The output of the failing runs is in OUT_DIR/<test>.log. Exit 0 only if every run passed.
#
# The tests use fixed DDS domains and loopback: another DDS run on this host (another work
# tree's tests) discovers them and they fail. Run this in its own network namespace (and with
# its own /dev/shm) if anything else uses DDS here, and say what else loaded the machine: the
# figures mean little without it (uptime is printed at the start and the end).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$here/../../build"
repeats=20
labels='integration|fault|security|netns|dds|arming|scale'
only=""
exclude=""
load=0
out=""
list=0
die() { echo "repeat_multiprocess: $*" >&2; exit 2; }
while getopts "b:n:L:R:E:lo:th" opt; do
  case $opt in
    b) build=$OPTARG ;;
    n) repeats=$OPTARG ;;
    L) labels=$OPTARG ;;
    R) only=$OPTARG ;;
    E) exclude=$OPTARG ;;
    l) load=1 ;;
    o) out=$OPTARG ;;
    t) list=1 ;;
    h) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option (see -h)" ;;
  esac
done
[[ $repeats =~ ^[0-9]+$ ]] && (( repeats > 0 )) || die "-n '$repeats' must be a positive integer"
[[ -f $build/CTestTestfile.cmake ]] || die "'$build' is not a configured build folder (no CTestTestfile.cmake)"
build=$(cd "$build" && pwd)

# The selected tests, in ctest's order.
tests=()
while read -r name; do
  [[ -n $only && ! $name =~ $only ]] && continue
  [[ -n $exclude && $name =~ $exclude ]] && continue
  tests+=("$name")
done < <(ctest --test-dir "$build" -N -L "$labels" | sed -n -E 's/^ *Test +#[0-9]+: +([^ ]+).*/\1/p')
(( ${#tests[@]} > 0 )) || die "no test has a label matching '$labels' (and the name filters)"
if (( list )); then printf '%s\n' "${tests[@]}"; exit 0; fi

[[ -n $out ]] || out=$(mktemp -d /tmp/repeat_multiprocess.XXXXXX)
mkdir -p "$out"
yes_pid=""
cleanup() { [[ -z $yes_pid ]] || kill "$yes_pid" 2>/dev/null || true; }
trap cleanup EXIT
trap 'exit 130' INT TERM
if (( load )); then
  yes >/dev/null &
  yes_pid=$!
fi
echo "repeat_multiprocess: ${#tests[@]} tests x $repeats, competing load: $( ((load)) && echo "yes (pid $yes_pid)" || echo no), output in $out"
echo "start: $(date -u +%FT%TZ), $(uptime)"

# Runs `name` until `repeats` runs are done; prints "passes fails seconds".
repeat_one() {
  local name=$1 done_runs=0 passes=0 fails=0 t0=$SECONDS log="$out/$1.log" k passed
  : >"$log"
  while (( done_runs < repeats )); do
    k=$((repeats - done_runs))
    local chunk
    chunk=$(ctest --test-dir "$build" -R "^${name}\$" --repeat "until-fail:$k" --output-on-failure 2>&1 || true)
    # One result line per run: "1/1 Test #n: name ....   Passed   1.2 sec" (or ***Failed, ***Timeout ...).
    passed=$(grep -c -E "Test +#[0-9]+: +${name} \.+ +Passed" <<<"$chunk" || true)
    local ran
    ran=$(grep -c -E "Test +#[0-9]+: +${name} " <<<"$chunk" || true)
    (( ran > 0 )) || { echo "$chunk" >>"$log"; echo "0 $k $((SECONDS - t0))"; return; }
    passes=$((passes + passed))
    fails=$((fails + ran - passed))
    done_runs=$((done_runs + ran))
    (( ran == passed )) || echo "$chunk" >>"$log"
  done
  echo "$passes $fails $((SECONDS - t0))"
}

total_fails=0
rows=()
for name in "${tests[@]}"; do
  read -r p f s < <(repeat_one "$name")
  rows+=("$(printf '%-64s %6s %6s %7s' "$name" "$p" "$f" "$s")")
  printf '%-64s %6s %6s %7s\n' "$name" "$p" "$f" "$s"
  total_fails=$((total_fails + f))
  [[ $f -gt 0 ]] || rm -f "$out/$name.log"
done
echo "end: $(date -u +%FT%TZ), $(uptime)"
echo
printf '%-64s %6s %6s %7s\n' test passes fails seconds
printf '%s\n' "${rows[@]}"
(( total_fails == 0 ))

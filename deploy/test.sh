#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test with ctest.
#   deploy/test.sh                 # everything CI runs
#   deploy/test.sh -R transport    # extra arguments go to ctest
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,4p' "$0"; exit 0 ;; esac
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TELEOP_BUILD_DIR:-$here/build}"
jobs="$(nproc)"

start=$(date +%s)
bash "$here/deploy/setup.sh"
# CI (the variable CI set, as .ci/run does) builds with warnings as errors.
werror=OFF
[ -n "${CI:-}" ] && werror=ON
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTELEOP_WERROR="$werror" >/dev/null
cmake --build "$build" -j "$jobs"
echo "test.sh: build done in $(( $(date +%s) - start )) s"

# Killed Fast DDS processes of an earlier run may leave shared-memory segments behind.
command -v fastdds >/dev/null 2>&1 && fastdds shm clean >/dev/null 2>&1 || true

cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 300 "$@"
echo "test.sh: total $(( $(date +%s) - start )) s"

#!/usr/bin/env bash
# Installs the SDK component of a teleop build into a fresh prefix and builds the out-of-tree
# example plugin against it, as a user's driver project would:
#   build_example_plugin.sh <teleop build dir> <example source dir> <work dir>
set -euo pipefail
build="$1" source="$2" work="$3"
rm -rf "$work"
cmake --install "$build" --component sdk --prefix "$work/prefix"
# Only the installed tree is visible: no hint at the teleop source or build directory.
cmake -S "$source" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_PREFIX_PATH="$work/prefix"
cmake --build "$work/build"
test -f "$work/build/libscripted_haptic.so"

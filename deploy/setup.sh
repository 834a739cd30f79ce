#!/usr/bin/env bash
# Installs every Debian package the project needs to build, test and run, and the npm
# test tools. Idempotent: installs only what is missing, runs `apt-get update` at most once.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libceres-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-yaml
  iproute2 procps openssl universal-ctags
  clang libclang-rt-14-dev
  libspnav-dev spacenavd dpkg-dev fakeroot
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev libzstd-dev liblz4-dev
  libmujoco-dev

)
# Node.js and npm may come from the machine image rather than Debian; only ask apt for them
# when neither is there (Debian's npm conflicts with a non-Debian nodejs).
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
else
  echo "setup: all Debian packages present"
fi

# Independent MCAP reader and Foxglove's own client/decoder for the log and live-view tests
# (tests/tools has the lockfile).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tools="$here/tests/tools"
# Every dependency the lockfile names must be there (a new one in package.json reinstalls).
npm_missing() {
  (cd "$tools" && node -e 'const fs = require("fs"); const p = JSON.parse(fs.readFileSync("package.json"));
    process.exit(Object.keys(p.dependencies || {}).every(d => fs.existsSync("node_modules/" + d)) ? 1 : 0)')
}
if [ -f "$tools/package.json" ] && npm_missing; then
  echo "setup: installing npm test tools"
  (cd "$tools" && npm ci --no-audit --no-fund --loglevel=error)
fi

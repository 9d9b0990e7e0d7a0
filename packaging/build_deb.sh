#!/usr/bin/env bash
# Builds the Debian package dockpilot_<version>_<arch>.deb (docs/install.md) in BUILD_DIR
# (default build-deb/): prefix /usr, /etc/dockpilot/dockpilotd.json and the systemd unit
# (DOCKPILOT_INSTALL_SYSTEM_FILES), no tests or benchmarks. Extra cmake arguments pass through,
# e.g. -DDOCKPILOT_WITH_OMPL=OFF for a package without the OMPL benchmark peers.
#   packaging/build_deb.sh [-DOPTION=VALUE ...]   # then: apt-get install ./build-deb/dockpilot_*.deb
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-deb}"
LAUNCHER=()
if command -v ccache >/dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
fi
cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${LAUNCHER[@]}" \
  -DCMAKE_INSTALL_PREFIX=/usr -DDOCKPILOT_INSTALL_SYSTEM_FILES=ON \
  -DDOCKPILOT_BUILD_TESTS=OFF -DDOCKPILOT_BUILD_BENCH=OFF "$@"
cmake --build "$BUILD_DIR" -j"${JOBS:-$(nproc)}"
(cd "$BUILD_DIR" && cpack -G DEB)
ls "$BUILD_DIR"/dockpilot_*.deb

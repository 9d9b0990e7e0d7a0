#!/usr/bin/env bash
# Builds the Debian package dockpilot_<version>_<arch>.deb (docs/install.md) in BUILD_DIR
# (default build-deb/) with tools/build.sh: prefix /usr, /etc/dockpilot/dockpilotd.json and the
# systemd unit (DOCKPILOT_INSTALL_SYSTEM_FILES), no tests or benchmarks. Arguments are further
# cmake options, e.g. -DDOCKPILOT_WITH_OMPL=OFF for a package without the OMPL benchmark peers.
#   packaging/build_deb.sh [-DOPTION=VALUE ...]   # then: apt-get install ./build-deb/dockpilot_*.deb
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export BUILD_DIR="${BUILD_DIR:-$ROOT/build-deb}"
CMAKE_ARGS="-DCMAKE_INSTALL_PREFIX=/usr -DDOCKPILOT_INSTALL_SYSTEM_FILES=ON \
-DDOCKPILOT_BUILD_TESTS=OFF -DDOCKPILOT_BUILD_BENCH=OFF $*" "$ROOT/tools/build.sh"
(cd "$BUILD_DIR" && cpack -G DEB)
ls "$BUILD_DIR"/dockpilot_*.deb

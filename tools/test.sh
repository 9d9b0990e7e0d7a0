#!/usr/bin/env bash
# Fresh-machine test command: installs dependencies, builds everything, runs every test.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/bootstrap.sh"
"$ROOT/tools/build.sh"
cd "${BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure -j"$(nproc)" --timeout 1200
# The libFuzzer targets (docs/fuzzing.md): a clang build in build-fuzz/, every regression input
# replayed, then 20 s of fuzzing per target; any crash fails the run.
"$ROOT/tools/fuzz.sh" --seconds 20

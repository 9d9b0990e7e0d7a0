#!/usr/bin/env bash
# Fresh-machine test command: installs dependencies, builds everything, runs every test.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/bootstrap.sh"
# The API description (docs/api.md): strict lint with no finding, and the committed client types
# of the HMI equal to what is generated from it. Before the build, which regenerates the types.
"$ROOT/tools/api_check.sh"
"$ROOT/tools/build.sh"
cd "${BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure -j"$(nproc)" --timeout 1200
# Sanitizers (docs/sanitizers.md): the daemon, CAN and integration tests under ThreadSanitizer
# (build-tsan/) and under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/); any report,
# also from the dockpilotd and trucksim processes the tests start, fails the run. The whole suite
# under ASan+UBSan is `./tools/sanitize.sh address` (not here: too long for CI). SANITIZERS=0
# skips both.
if [[ "${SANITIZERS:-1}" != 0 ]]; then
  "$ROOT/tools/sanitize.sh" thread
  "$ROOT/tools/sanitize.sh" address --daemon
fi
# The libFuzzer targets (docs/fuzzing.md): a clang build in build-fuzz/, every regression input
# replayed, then 20 s of fuzzing per target; any crash fails the run.
"$ROOT/tools/fuzz.sh" --seconds 20

#!/usr/bin/env bash
# Fresh-machine main job: installs dependencies, builds, and simulates a reverse parking-style
# maneuver with the cascaded reverse controller, writing its trajectory and SVG plot to out/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/bootstrap.sh"
TARGETS=dockpilot "$ROOT/tools/build.sh"
mkdir -p "$ROOT/out"
"${BUILD_DIR:-$ROOT/build}/tools/cli/dockpilot" simulate "$ROOT/tools/examples/reverse_demo.json" \
  --out "$ROOT/out/reverse_demo.json" --svg "$ROOT/out/reverse_demo.svg"
echo "demo: wrote out/reverse_demo.json and out/reverse_demo.svg"

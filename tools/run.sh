#!/usr/bin/env bash
# Fresh-machine run command: installs dependencies, builds the daemon and the browser HMI, and
# starts dockpilotd with the in-process simulated truck and the default docking-station scene
# (seeded into the store on the first start). Open the printed URL, sign in with the operator
# token, and park the truck. Ctrl-C stops the daemon (controlled stop of a running truck).
#   CONFIG=path/to/config.json LISTEN=127.0.0.1:8080 ./tools/run.sh
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CONFIG="${CONFIG:-$ROOT/config/dockpilotd.example.json}"
LISTEN="${LISTEN:-127.0.0.1:8080}"
"$ROOT/tools/bootstrap.sh"
TARGETS="dockpilotd hmi" "$ROOT/tools/build.sh"

node -e '
  const c = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  const scheme = c.http && c.http.tls ? "https://" : "http://";
  const url = scheme + process.argv[2].replace(/^0\.0\.0\.0:/, "127.0.0.1:") + "/";
  console.log("\nDockPilot HMI: open " + url);
  for (const t of c.tokens) console.log("  " + t.role.padEnd(8) + " token: " + t.token + "  (" + t.name + ")");
  console.log("  truck: simulated (can.transport \"" + c.can.transport + "\"); stop with Ctrl-C\n");
' "$CONFIG" "$LISTEN"
exec "${BUILD_DIR:-$ROOT/build}/server/daemon/dockpilotd" --config "$CONFIG" --listen "$LISTEN"

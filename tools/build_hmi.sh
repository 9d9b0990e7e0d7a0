#!/usr/bin/env bash
# Builds the browser HMI (web/ -> web/dist, served by dockpilotd). `--deps` only installs its npm
# packages: `npm ci` from the committed package-lock.json, skipped when web/node_modules already
# matches it (idempotent; called by tools/bootstrap.sh). Playwright's browser downloads are off:
# the tests drive Debian's /usr/bin/chromium.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WEB="$ROOT/web"
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1

if ! command -v npm >/dev/null; then
  echo "build_hmi: npm is missing; run ./tools/bootstrap.sh first" >&2
  exit 1
fi

stamp="$WEB/node_modules/.dockpilot-lock.sha256"
want="$(sha256sum "$WEB/package-lock.json" | cut -d' ' -f1)"
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" ]]; then
  echo "build_hmi: npm ci (web/package-lock.json)"
  (cd "$WEB" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$want" >"$stamp"
fi
[[ "${1:-}" == "--deps" ]] && exit 0

cd "$WEB"
npm run --silent build

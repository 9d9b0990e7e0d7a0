#!/usr/bin/env bash
# Checks the API description (docs/api.md): the schema files it references read the same as
# JSON Schema draft-07 (the daemon's validator) and 2020-12 (OpenAPI 3.1); `redocly lint` with
# redocly.yaml (recommended-strict: any finding is an error); and the committed TypeScript types
# of the HMI (web/src/generated/openapi.ts) are what openapi-typescript generates from it now.
# Any failure fails the run. Needs web/node_modules (./tools/bootstrap.sh); no network.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
python3 "$ROOT/tools/api_check.py"
# @redocly/cli 2 needs Node >= 20.19 (Debian 12's nodejs is 18; the HMI build itself runs on 18).
if ! node -e 'const [a, b] = process.versions.node.split(".").map(Number); process.exit(a > 20 || (a === 20 && b >= 19) ? 0 : 1)'; then
  echo "api_check: Node $(node --version) is too old for @redocly/cli 2 (needs >= 20.19)" >&2
  exit 1
fi
"$ROOT/tools/build_hmi.sh" --deps
cd "$ROOT/web"
if ! npm run --silent api:check; then
  echo "api_check: failed. Lint findings are listed above; for stale types run" \
       "'npm run api:types' in web/ and commit web/src/generated/openapi.ts" >&2
  exit 1
fi

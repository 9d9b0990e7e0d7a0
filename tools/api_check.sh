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
# There the lint is left out, loudly, and the rest still runs: a fresh Debian 12 machine has only
# Debian's Node (no newer Node is reachable without the nodesource repository).
"$ROOT/tools/build_hmi.sh" --deps
cd "$ROOT/web"
check=api:check
if ! node -e 'const [a, b] = process.versions.node.split(".").map(Number); process.exit(a > 20 || (a === 20 && b >= 19) ? 0 : 1)'; then
  echo "api_check: WARNING: Node $(node --version) is too old for @redocly/cli 2 (needs >= 20.19):" \
       "the lint of api/openapi.yaml is NOT run here; the schema dialect and the generated types are" >&2
  check=api:types-check
fi
if ! npm run --silent "$check"; then
  echo "api_check: failed. Lint findings are listed above; for stale types run" \
       "'npm run api:types' in web/ and commit web/src/generated/openapi.ts" >&2
  exit 1
fi

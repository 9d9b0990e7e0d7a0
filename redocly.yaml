# Redocly CLI configuration of the API description (api/openapi.yaml), used by
# `npm run api:lint` in web/ (tools/test.sh runs it through tools/api_check.sh) and by a plain
# `npx @redocly/cli lint api/openapi.yaml` from the repository root.
#
# recommended-strict: every rule of `recommended`, each raised to an error, so any finding fails
# CI. Exceptions, with their reasons:
# - info-license off: the project declares no licence (no LICENSE file, none in the README);
#   writing one into the API description would claim terms nobody has granted.
# - Two findings are ignored one by one in .redocly.lint-ignore.yaml (each with its reason there),
#   not by switching their rules off, so the rules still check everything else.
apis:
  dockpilotd:
    root: api/openapi.yaml
extends:
  - recommended-strict
rules:
  info-license: off

# Findings of `redocly lint` (redocly.yaml) ignored one by one, each for a reason; anything else
# is an error. See https://redocly.com/docs/cli/ for the format.
api/schemas/plan_request.schema.json:
  # `"not": {"required": ["scenario"]}` is JSON Schema's way to say "scenario must be absent"
  # (scenario and scenario_id exclude each other). Both properties are defined in the enclosing
  # schema's `properties`; the rule looks for them inside the `not` subschema only. The schema
  # is also the daemon's validator input (valijson), so it stays as it is.
  no-required-schema-properties-undefined:
    - '#/oneOf/0/not/required/0'
    - '#/oneOf/1/not/required/0'
api/openapi.yaml:
  # The telemetry WebSocket: a successful upgrade is 101 Switching Protocols (RFC 6455); the
  # daemon never answers it with a 2xx.
  operation-2xx-response:
    - '#/paths/~1api~1v1~1telemetry/get/responses'

openapi: 3.1.0
info:
  title: DockPilot daemon API (dockpilotd)
  version: 0.1.0
  description: |
    REST and WebSocket API of dockpilotd. All bodies are JSON (UTF-8). Authentication: bearer
    tokens from the daemon's configuration file (`Authorization: Bearer <token>`); none are
    built in. A viewer token may read and watch; an operator token may also write scenarios,
    set the vehicle, plan, start and stop runs and push dynamic objects. The emergency stop is
    accepted from any valid token. Missing or invalid token: 401; wrong role: 403.

    Errors use `error.schema.json`: malformed JSON 400; body over the limit 413; schema
    violations and non-finite numbers 422 naming the field as a JSON pointer (`pointer`) and
    why (`message`); unknown ids 404; a second active run 409; a run while the emergency stop
    is latched 409 `emergency_stop_latched`. A known path with a method it does not serve: 405
    `method_not_allowed` with an `Allow` header listing the methods it serves (HEAD is served
    wherever GET is, without a body; OPTIONS answers 204 with `Allow`); an unknown path 404.
    Configured bounds: a full planning queue 503 `queue_full` with `Retry-After`; more moving
    objects than allowed 409 `too_many_objects`; more telemetry clients than allowed 503
    `too_many_clients`; more open connections than allowed 503 `too_many_connections` (the
    connection is closed). Nothing is stored for a refused request.

    The telemetry WebSocket (`GET /api/v1/telemetry` with an upgrade) checks the token too, taken
    from the `Authorization` header, or the `token` query parameter (browsers), or a
    `bearer.<token>` entry of `Sec-WebSocket-Protocol`. Without a subprotocol, or with
    `dockpilot.telemetry.v1`, the server sends JSON text messages (telemetry_state.schema.json at
    the configured rate, default 20 Hz, and telemetry_event.schema.json as they happen). With
    `foxglove.websocket.v1` it speaks the Foxglove WebSocket protocol: serverInfo, advertise
    (channels /dockpilot/state and /dockpilot/events, JSON encoding with JSON schemas),
    subscribe / unsubscribe, binary message data. A slow client loses its oldest messages
    (counted in /metrics as dockpilot_telemetry_dropped_total).

    Transport security: when the configuration names a certificate and key (`http/tls`), the
    daemon serves HTTPS and WSS only, on the same port (a plain HTTP request there is answered
    400 `https_required` and closed, never routed). Without TLS it listens on a non-loopback
    address only when the configuration says so (`http/allow_insecure: true`). Tokens may be
    configured as `sha256:<hex>` of the token; clients send the token itself either way.

    Audit trail: every action that took effect (scenario created, replaced or deleted, plan
    submitted or cancelled, run started or stopped, emergency stop and its reset, vehicle changed)
    is stored with the token's name, role, time, target id and a short detail, and read by
    operators with `GET /api/v1/audit`. Refused requests leave no entry.

    Not part of this API: GET/HEAD of any other path (outside /api/ and /metrics) serves the
    browser HMI's files from the configured web root (`paths/web`, default the built web/dist),
    without a token; a missing file is a plain-text 404.
servers:
  - url: http://127.0.0.1:8080
  - url: https://dockpilot.depot.example:8443
    description: with http/tls configured (the host name of the certificate)
security:
  - bearer: []
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
  parameters:
    id:
      name: id
      in: path
      required: true
      schema: {type: string}
    limit:
      name: limit
      in: query
      required: false
      schema: {type: integer, minimum: 1, maximum: 1000}
  responses:
    BadRequest:
      description: malformed JSON or request
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Unauthorized:
      description: missing or invalid bearer token
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Forbidden:
      description: the token's role may not do this
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    NotFound:
      description: unknown id
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Conflict:
      description: conflicts with the current state (a run is active, the plan is not solved, the emergency stop is latched, the scenario is in use, ...)
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    TooLarge:
      description: request body over the configured limit
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Invalid:
      description: schema violation or non-finite number; `pointer` names the field
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  schemas:
    Error:
      $ref: 'schemas/error.schema.json'
    EmergencyStop:
      $ref: 'schemas/telemetry_state.schema.json#/definitions/emergency_stop'
    TelemetrySample:
      $ref: 'schemas/telemetry_state.schema.json#/properties/state'
    Vehicle:
      $ref: 'schemas/vehicle.schema.json'
    Scenario:
      $ref: 'schemas/scenario.schema.json'
    TrailerState:
      $ref: 'schemas/trailer_state.schema.json'
    PlanRequest:
      $ref: 'schemas/plan_request.schema.json'
    RunRequest:
      $ref: 'schemas/run_request.schema.json'
    DynamicObjects:
      $ref: 'schemas/dynamic_objects.schema.json'
    PlanListEntry:
      type: object
      required: [id, status, planner, created_at, scenario_id]
      properties:
        id: {type: string}
        status: {type: string, enum: [queued, running, succeeded, failed, cancelled]}
        planner: {type: string}
        created_at: {type: string}
        scenario_id: {type: [string, 'null']}
    TelemetryPage:
      type: object
      required: [run_id, samples, next_seq]
      properties:
        run_id: {type: string}
        samples: {type: array, items: {$ref: '#/components/schemas/TelemetrySample'}}
        next_seq: {type: [integer, 'null'], description: from_seq of the next page; null on the last page}
    DynamicObjectsView:
      type: object
      required: [objects, updated_at]
      properties:
        objects: {$ref: '#/components/schemas/DynamicObjects/properties/objects'}
        updated_at: {type: [string, 'null'], description: when they were last pushed or one was removed}
    Event:
      type: object
      required: [id, at, run_id, kind, message]
      properties:
        id: {type: integer}
        at: {type: string}
        run_id: {type: [string, 'null']}
        kind: {type: string}
        message: {type: string}
    AuditEntry:
      type: object
      required: [id, at, actor, role, action, target, detail, remote]
      properties:
        id: {type: integer, description: increasing with time}
        at: {type: string, format: date-time, description: "UTC, e.g. 2026-12-18T10:00:00.000Z"}
        actor: {type: string, description: "the token's name from the configuration (never the token)"}
        role: {type: string, enum: [viewer, operator]}
        action:
          type: string
          enum: [scenario_created, scenario_replaced, scenario_deleted, plan_submitted, plan_cancelled,
                 run_started, run_stopped, emergency_stop, emergency_stop_reset, vehicle_changed]
        target: {type: [string, 'null'], description: "id of the scenario, plan or run acted on (the run of an emergency stop; null when none)"}
        detail: {type: string, description: "short detail, at most 200 bytes (e.g. \"plan pl-...\", \"changed L1, trailer\")"}
        remote: {type: [string, 'null'], description: "the client's address:port"}
    ScenarioEntry:
      type: object
      required: [id, name, created_at, updated_at]
      properties:
        id: {type: string}
        name: {type: string}
        created_at: {type: string, format: date-time}
        updated_at: {type: string, format: date-time}
        scenario: {$ref: '#/components/schemas/Scenario', description: 'the scenario document: in GET /api/v1/scenarios/{id} and the answers of POST and PUT, not in the list'}
    SearchTree:
      type: object
      description: "the search tree of the CL-RRT; a planner without one answers {\"nodes\": [], \"edges\": []}"
      required: [nodes, edges]
      properties:
        nodes:
          description: how many nodes the tree has (an empty array from a planner without a tree)
          oneOf: [{type: integer, minimum: 0}, {type: array, maxItems: 0}]
        edges:
          type: array
          items:
            type: object
            required: [direction, truck]
            properties:
              direction: {type: string, enum: [forward, reverse]}
              truck:
                type: array
                description: the truck's rear-axle points along the edge, [x, y] in m
                items: {type: array, prefixItems: [{type: number}, {type: number}], minItems: 2, maxItems: 2}
    PlanView:
      type: object
      required: [id, status, planner, scenario_id, outcome, reason, stats, plan, created_at, finished_at]
      properties:
        id: {type: string}
        status: {type: string, enum: [queued, running, succeeded, failed, cancelled]}
        planner: {type: [string, 'null']}
        scenario_id: {type: [string, 'null']}
        outcome: {type: [string, 'null'], description: "the planner's own status word (solved, no_solution, start_in_collision, time_budget_spent, cancelled, ...)"}
        reason: {type: [string, 'null'], description: 'why no plan, in words'}
        stats: {type: [object, 'null'], additionalProperties: true, description: "the planner's statistics (plan.schema.json#/properties/stats and `outcome`), null until the job finished"}
        plan:
          description: the plan (plan.schema.json), null until the job succeeded
          oneOf: [{$ref: 'schemas/plan.schema.json'}, {type: 'null'}]
        tree:
          description: only with ?tree=true; null until the job finished
          oneOf: [{$ref: '#/components/schemas/SearchTree'}, {type: 'null'}]
        created_at: {type: string}
        finished_at: {type: [string, 'null']}
        alternatives:
          type: array
          description: "only for a request with `alternatives` > 1 that succeeded: the drivable plans to choose from, this one first (rank 1); each is a plan of its own (GET /api/v1/plans/{id}, POST /api/v1/runs with its id)"
          items: {$ref: '#/components/schemas/PlanAlternative'}
        alternative_of: {type: string, description: "only on a further alternative: the id of the plan whose request asked for alternatives (it lists this one)"}
    PlanAlternative:
      type: object
      description: one drivable plan of a request with alternatives, with the figures an operator compares
      required: [id, rank, planner, length_m, reverse_m, direction_changes, duration_s, clearance_m, cost]
      properties:
        id: {type: string, description: the plan's id}
        rank: {type: integer, minimum: 1, description: "1: the search's own plan; then in the order found"}
        planner: {type: string, description: "the planner that made it (iam, clrrt, or the requested one for rank 1)"}
        length_m: {type: number, description: "[m] truck rear-axle path length"}
        reverse_m: {type: number, description: "[m] of it driven in reverse"}
        direction_changes: {type: integer, minimum: 0}
        duration_s: {type: number, description: "[s] planned duration (speed profile)"}
        clearance_m: {type: [number, 'null'], description: "[m] smallest distance of the truck or trailer footprint to a static obstacle's shape (not its safety zone) along the plan; null in a scene without static obstacles"}
        cost: {type: number, description: the planner's path cost (arc length plus direction-change penalty)}
    Run:
      type: object
      required: [id, plan_id, status, reason, metrics, started_at, ended_at, candump]
      properties:
        id: {type: string}
        plan_id: {type: string}
        status:
          type: string
          enum: [active, parked, failed, stopped, emergency_stopped, safety_stopped, contact_stopped, aborted]
          description: >-
            parked: completed within the success criteria of 5.1; failed: completed outside them
            or the controller gave up (jackknife, diverged, timeout); stopped: operator stop;
            emergency_stopped: API emergency stop; safety_stopped: stale feedback (> 100 ms),
            checksum or alive-counter error, a fault reported by the truck, driver override or a
            hitch angle beyond gamma_max (reason names it); contact_stopped: the footprint predicted
            1.5 s ahead from the measured state would have entered a safety zone, an occupied cell
            or the workspace edge (reason says where and when); aborted: daemon shutdown, crash or
            an internal error (reason names it).
        reason: {type: [string, 'null']}
        candump: {type: [string, 'null'], description: "URL of the run's candump log (CAN trucks)"}
        metrics:
          type: [object, 'null']
          description: metrics of thesis 5.1 when the run ended (core ExecutionMetrics, as `dockpilot run`)
          required: [ef_lat_m, ef_beta_deg, ef_delta_deg, mo_lat_m, mae_lat_m, iae_lat, duration_s, success]
          properties:
            ef_lat_m: {type: number}
            ef_beta_deg: {type: number}
            ef_delta_deg: {type: number}
            mo_lat_m: {type: number}
            mae_lat_m: {type: number}
            iae_lat: {type: number}
            duration_s: {type: number}
            success: {type: boolean}
            execution_status: {type: string, description: "completed | jackknife | diverged | timeout | interrupted"}
            criteria:
              type: object
              description: the limits of 5.1 the run was judged by (success needs every value above below its limit)
              properties:
                ef_lat_m: {type: number}
                ef_beta_deg: {type: number}
                ef_delta_deg: {type: number}
                mo_lat_m: {type: number}
                mae_lat_m: {type: number}
            control_loop:
              type: object
              description: control-loop period during the run [ms], jitter = |period - nominal|
              properties:
                periods: {type: integer}
                deadline_misses: {type: integer}
                period_p50_ms: {type: number}
                period_p99_ms: {type: number}
                period_max_ms: {type: number}
                jitter_p99_ms: {type: number}
            safety:
              type: object
              description: safety or emergency stop; fault_to_stop_ms from the fault's evidence (bad frame's arrival, feedback timeout) to the stop command on the bus
              properties:
                reason: {type: string}
                fault_to_stop_ms: {type: number}
        started_at: {type: string}
        ended_at: {type: [string, 'null']}
        live: {type: [object, 'null'], description: 'only in GET /api/v1/runs/{id}'}
        telemetry_samples: {type: integer, description: 'only in GET /api/v1/runs/{id}'}
paths:
  /api/v1/health:
    get:
      operationId: getHealth
      summary: Liveness and version, the truck's state and the emergency-stop latch
      security: []
      responses:
        '200':
          description: ok
          content:
            application/json:
              schema:
                type: object
                required: [status, service, version, schema_version, uptime_s, active_run, truck, truck_state, emergency_stop]
                properties:
                  status: {type: string, const: ok}
                  service: {type: string, const: dockpilotd}
                  version: {type: string}
                  schema_version: {type: integer, description: version of the daemon's database schema (migrations/)}
                  uptime_s: {type: number}
                  active_run: {type: [string, 'null']}
                  truck: {type: string, description: "the truck's transport (configuration can.transport)"}
                  truck_state: {type: object}
                  emergency_stop: {$ref: '#/components/schemas/EmergencyStop'}
        '400': {$ref: '#/components/responses/BadRequest'}
  /api/v1/whoami:
    get:
      operationId: getWhoami
      summary: The name and role of the calling token (the HMI's sign-in check)
      responses:
        '200':
          description: the principal
          content: {application/json: {schema: {type: object, required: [name, role], properties: {name: {type: string}, role: {type: string, enum: [viewer, operator]}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
  /metrics:
    get:
      operationId: getMetrics
      summary: Prometheus metrics (text format 0.0.4)
      description: requests, planning jobs and times, control-loop period and deadline misses, WebSocket clients, dropped telemetry
      responses:
        '200':
          description: metrics
          content: {text/plain: {schema: {type: string}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
  /api/v1/scenarios:
    get:
      operationId: listScenarios
      summary: List scenarios
      responses:
        '200':
          description: the scenarios (without bodies)
          content: {application/json: {schema: {type: object, required: [scenarios], properties: {scenarios: {type: array, items: {$ref: '#/components/schemas/ScenarioEntry'}}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
    post:
      operationId: createScenario
      summary: Create a scenario (operator)
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/Scenario'}}}
      responses:
        '201':
          description: created
          content: {application/json: {schema: {$ref: '#/components/schemas/ScenarioEntry'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/scenarios/{id}:
    parameters: [{$ref: '#/components/parameters/id'}]
    get:
      operationId: getScenario
      summary: Get a scenario
      responses:
        '200':
          description: the scenario
          content: {application/json: {schema: {$ref: '#/components/schemas/ScenarioEntry'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
    put:
      operationId: replaceScenario
      summary: Replace a scenario (operator)
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/Scenario'}}}
      responses:
        '200':
          description: replaced
          content: {application/json: {schema: {$ref: '#/components/schemas/ScenarioEntry'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
    delete:
      operationId: deleteScenario
      summary: Delete a scenario (operator) that no plan refers to
      description: |
        A scenario that plans refer to is not deleted: 409 `scenario_in_use` with `plans` and
        `runs` (how many plans name it and how many runs those plans had). Runs are guarded and
        replanned online in the stored scenario as it is when they drive (an obstacle added
        after planning stops the run), so plans keep no copy of their own and need it.
      responses:
        '204': {description: deleted}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /api/v1/vehicle:
    get:
      operationId: getVehicle
      summary: The vehicle parameters in use
      responses:
        '200':
          description: vehicle
          content: {application/json: {schema: {$ref: '#/components/schemas/Vehicle'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
    put:
      operationId: setVehicle
      summary: Set the vehicle parameters (operator; not while a run is active; stored, so a restart keeps them over the config file's)
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/Vehicle'}}}
      responses:
        '200':
          description: the new parameters
          content: {application/json: {schema: {$ref: '#/components/schemas/Vehicle'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/plans:
    get:
      operationId: listPlans
      summary: List plans (newest first, at most 200)
      responses:
        '200':
          description: plans
          content: {application/json: {schema: {type: object, required: [plans], properties: {plans: {type: array, items: {$ref: '#/components/schemas/PlanListEntry'}}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
    post:
      operationId: createPlan
      summary: Submit a planning job (operator); answers at once, the job runs on the planner pool; a solved plan is smoothed (4.6) and speed-profiled (4.7)
      description: >-
        `from_truck: true` plans from the truck's measured pose now (trailer axle) instead of the
        scenario's start; the 202 answer then carries that `start`. 409 `truck_state_unknown` when
        no truck state is known (no truck connected, no feedback yet), `truck_not_ready` when its
        feedback is faulty, `truck_moving` while it moves; nothing is stored then. A run of a plan
        whose start matches the truck's pose (within the run-start limits) starts where the truck
        stands: the simulated truck is not moved to the plan's start.
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/PlanRequest'}}}
      responses:
        '202':
          description: accepted; poll GET /api/v1/plans/{id}
          content: {application/json: {schema: {type: object, required: [id, status], properties: {id: {type: string}, status: {type: string}, planner: {type: string}, start: {$ref: '#/components/schemas/TrailerState'}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
        '503':
          description: the planning queue is full (`planner.max_queued` plans wait); nothing stored; retry after `Retry-After` seconds
          headers:
            Retry-After: {schema: {type: integer, minimum: 1, maximum: 60}}
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  /api/v1/plans/{id}:
    parameters:
      - {$ref: '#/components/parameters/id'}
      - {name: tree, in: query, required: false, schema: {type: boolean}, description: include the search tree}
    get:
      operationId: getPlan
      summary: Status, plan, statistics and (on request) the search tree
      responses:
        '200':
          description: the plan job
          content: {application/json: {schema: {$ref: '#/components/schemas/PlanView'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Invalid'}
    delete:
      operationId: cancelPlan
      summary: Cancel a queued or running planning job (operator)
      responses:
        '202':
          description: cancelling
          content: {application/json: {schema: {type: object, required: [id, status], properties: {id: {type: string}, status: {type: string, const: cancelling}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /api/v1/runs:
    get:
      operationId: listRuns
      summary: List runs (newest first)
      parameters: [{$ref: '#/components/parameters/limit'}]
      responses:
        '200':
          description: runs
          content: {application/json: {schema: {type: object, required: [runs], properties: {runs: {type: array, items: {$ref: '#/components/schemas/Run'}}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '422': {$ref: '#/components/responses/Invalid'}
    post:
      operationId: startRun
      summary: Start executing a solved plan (operator)
      description: 409 `emergency_stop_latched` (with the latch in `emergency_stop`) while the emergency stop is latched; nothing is stored then.
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/RunRequest'}}}
      responses:
        '201':
          description: the run started
          content: {application/json: {schema: {$ref: '#/components/schemas/Run'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/runs/{id}:
    parameters: [{$ref: '#/components/parameters/id'}]
    get:
      operationId: getRun
      summary: A run with its state and the metrics of 5.1
      responses:
        '200':
          description: the run
          content: {application/json: {schema: {$ref: '#/components/schemas/Run'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
  /api/v1/runs/{id}/telemetry:
    parameters:
      - {$ref: '#/components/parameters/id'}
      - {name: from_seq, in: query, required: false, schema: {type: integer, minimum: 0}}
      - {name: limit, in: query, required: false, schema: {type: integer, minimum: 1, maximum: 10000}}
    get:
      operationId: getRunTelemetry
      summary: Stored control-loop samples of a run (every period), paged by seq
      responses:
        '200':
          description: samples (fields of telemetry_state.schema.json#/properties/state)
          content: {application/json: {schema: {$ref: '#/components/schemas/TelemetryPage'}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/runs/{id}/candump:
    parameters: [{$ref: '#/components/parameters/id'}]
    get:
      operationId: getRunCandump
      summary: The run's CAN log (candump -l format, replayable with can-utils' canplayer)
      responses:
        '200': {description: every frame sent and received during the run, content: {text/plain: {schema: {type: string}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
  /api/v1/runs/{id}/stop:
    parameters: [{$ref: '#/components/parameters/id'}]
    post:
      operationId: stopRun
      summary: Controlled stop of the active run (operator)
      responses:
        '202':
          description: stopping
          content: {application/json: {schema: {type: object, required: [id, status], properties: {id: {type: string}, status: {type: string, const: stopping}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /api/v1/emergency-stop:
    post:
      operationId: emergencyStop
      summary: Emergency stop (any valid token); sent onto the bus at once (CAN) and commanded every period until the truck stands still
      description: |
        The stop latches (ISO 13850): from then on `POST /api/v1/runs` (also a resume, which is
        a new plan from where the truck stands and a new run) answers 409
        `emergency_stop_latched` with the latch (`emergency_stop`: source, reason, when, by
        whom) until an operator resets it. A fault that stops a run latches the same way
        (source `fault`: stale feedback, checksum or alive-counter error, bus-off; `bus`: a
        fault the truck reports; `control_loop`: an internal error of a control period); a
        driver override, the hitch-angle limit and a predicted contact do not. The latch is
        stored and survives a restart. Repeated stops keep the first cause.
      responses:
        '202':
          description: stopping; `emergency_stop` is the latch
          content:
            application/json:
              schema:
                type: object
                required: [stopping, run_id, emergency_stop]
                properties:
                  stopping: {type: boolean}
                  run_id: {type: [string, 'null']}
                  emergency_stop: {$ref: '#/components/schemas/EmergencyStop'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
  /api/v1/emergency-stop/reset:
    post:
      operationId: resetEmergencyStop
      summary: Reset the latched emergency stop (operator); does not start the truck
      description: |
        Refused with 409 and a reason while the condition that must be gone is not:
        `not_latched` (nothing to reset), `run_active` (the stopped run is still braking),
        `truck_not_ready` (no feedback: the standstill cannot be confirmed), `fault_present`
        (the fault is still there; latched feedback errors such as a checksum error are
        forgotten first, as at a run start, so only a present fault refuses), `truck_moving`
        (|v| above the standstill threshold). The response and every refusal carry the latch.
        After a reset the next run is started as usual, by the operator.
      responses:
        '200':
          description: reset; `was` is the latch that was reset
          content:
            application/json:
              schema:
                type: object
                required: [emergency_stop, was, reset_by]
                properties:
                  emergency_stop: {$ref: '#/components/schemas/EmergencyStop'}
                  was: {$ref: '#/components/schemas/EmergencyStop'}
                  reset_by: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '409': {$ref: '#/components/responses/Conflict'}
  /api/v1/dynamic-objects:
    get:
      operationId: getDynamicObjects
      summary: The moving objects last pushed
      responses:
        '200': {description: objects, content: {application/json: {schema: {$ref: '#/components/schemas/DynamicObjectsView'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
    post:
      operationId: replaceDynamicObjects
      summary: Replace the moving objects with predicted trajectories (operator)
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/DynamicObjects'}}}
      responses:
        '202':
          description: accepted
          content:
            application/json:
              schema:
                type: object
                required: [accepted, replanner, run_id]
                properties:
                  accepted: {type: integer, description: how many objects were taken}
                  replanner: {type: string, enum: [active, idle]}
                  run_id: {type: [string, 'null']}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '409': {description: "too_many_objects: more than dynamic_objects.max_objects; the objects pushed before stay", content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/dynamic-objects/{id}:
    delete:
      operationId: deleteDynamicObject
      summary: Forget one moving object (operator); the others stay as pushed
      parameters: [{$ref: '#/components/parameters/id'}]
      responses:
        '204': {description: removed}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
  /api/v1/events:
    get:
      operationId: listEvents
      summary: The event log, newest first
      parameters: [{$ref: '#/components/parameters/limit'}]
      responses:
        '200': {description: events, content: {application/json: {schema: {type: object, required: [events], properties: {events: {type: array, items: {$ref: '#/components/schemas/Event'}}}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/audit:
    get:
      operationId: listAudit
      summary: The audit trail, newest first (operators only)
      parameters:
        - {$ref: '#/components/parameters/limit'}
        - name: since
          in: query
          required: false
          schema: {type: string, example: '2026-12-18T10:00:00Z'}
          description: only entries at or after this UTC time (YYYY-MM-DDTHH:MM:SS[.fff]Z)
      responses:
        '200':
          description: entries (at most limit, default 100)
          content:
            application/json:
              schema:
                type: object
                required: [entries]
                properties:
                  entries: {type: array, items: {$ref: '#/components/schemas/AuditEntry'}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '422': {$ref: '#/components/responses/Invalid'}
  /api/v1/telemetry:
    get:
      operationId: openTelemetry
      summary: Live telemetry WebSocket (upgrade); see the description at the top
      parameters:
        - {name: token, in: query, required: false, schema: {type: string}, description: bearer token for browsers}
      responses:
        '101': {description: switching to WebSocket}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}

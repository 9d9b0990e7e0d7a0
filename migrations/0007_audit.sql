-- The audit trail (issue 14 item 8): who did what through the API. One row per action that took
-- effect: a plan submitted or cancelled, a run started or stopped, an emergency stop and its
-- reset, the vehicle or a scenario changed. Refused requests (401, 403, 409, 422, ...) leave no
-- row. Read by operators through GET /api/v1/audit; rows are never updated or deleted by the
-- daemon.
CREATE TABLE audit (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,
  at      TEXT NOT NULL,              -- UTC, 2026-12-18T10:00:00.000Z (Store::now_iso)
  actor   TEXT NOT NULL,              -- the token's name from the configuration (never the secret)
  role    TEXT NOT NULL,              -- viewer | operator
  action  TEXT NOT NULL,              -- plan_submitted, run_started, emergency_stop, ...
  target  TEXT,                       -- id of the plan, run or scenario acted on, else NULL
  detail  TEXT NOT NULL DEFAULT '',   -- short human-readable detail (at most 200 bytes)
  remote  TEXT                        -- peer address:port of the request, NULL when unknown
);
CREATE INDEX audit_at ON audit(at);

-- Scenes, plans, runs and the event log. Applied by dockpilotd inside one transaction that also
-- sets PRAGMA user_version = 1.
CREATE TABLE scenarios (
  id          TEXT PRIMARY KEY,
  name        TEXT NOT NULL,
  body        TEXT NOT NULL,          -- the scenario JSON as accepted by the API
  created_at  TEXT NOT NULL,
  updated_at  TEXT NOT NULL
);

CREATE TABLE plans (
  id           TEXT PRIMARY KEY,
  scenario_id  TEXT,                  -- NULL when the request carried the scenario inline
  request      TEXT NOT NULL,         -- the POST /plans body
  status       TEXT NOT NULL,         -- queued | running | succeeded | failed | cancelled
  planner      TEXT,
  result       TEXT,                  -- the plan JSON (issue 4 format) when succeeded
  stats        TEXT,
  reason       TEXT,
  created_at   TEXT NOT NULL,
  finished_at  TEXT
);

CREATE TABLE runs (
  id          TEXT PRIMARY KEY,
  plan_id     TEXT NOT NULL,
  status      TEXT NOT NULL,          -- active | parked | failed | stopped | emergency_stopped | aborted
  reason      TEXT,
  metrics     TEXT,                   -- metrics of 5.1 as JSON when the run ended
  started_at  TEXT NOT NULL,
  ended_at    TEXT
);
CREATE INDEX runs_status ON runs(status);

CREATE TABLE events (
  id       INTEGER PRIMARY KEY AUTOINCREMENT,
  at       TEXT NOT NULL,
  run_id   TEXT,
  kind     TEXT NOT NULL,
  message  TEXT NOT NULL
);

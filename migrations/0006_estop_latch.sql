-- The latching emergency stop (ISO 13850): set by an emergency stop from the API, a fault that
-- stopped a run or a fault the truck reports on the bus; cleared only by an operator's
-- POST /api/v1/emergency-stop/reset. Stored so that a restart does not release it. One row at
-- most; a reset keeps the row (latched = 0) with who reset it and when.
CREATE TABLE estop_latch (
  id          INTEGER PRIMARY KEY CHECK (id = 1),
  latched     INTEGER NOT NULL,       -- 1 while latched
  source      TEXT NOT NULL,          -- api | fault | bus | control_loop
  reason      TEXT NOT NULL,
  latched_at  TEXT NOT NULL,
  latched_by  TEXT,                   -- token name for source api, else NULL
  reset_at    TEXT,
  reset_by    TEXT
);

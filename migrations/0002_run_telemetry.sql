-- Every control-loop sample of a run, written in batches by the telemetry writer thread.
CREATE TABLE run_telemetry (
  run_id     TEXT NOT NULL,
  seq        INTEGER NOT NULL,        -- control-loop tick since the run started
  t          REAL NOT NULL,           -- [s] since the run started
  x_truck    REAL NOT NULL,           -- [m] truck rear axle, world ENU
  y_truck    REAL NOT NULL,
  x_trailer  REAL NOT NULL,           -- [m] trailer axle
  y_trailer  REAL NOT NULL,
  beta       REAL NOT NULL,           -- [rad] truck yaw
  delta      REAL NOT NULL,           -- [rad] trailer yaw
  steering   REAL NOT NULL,           -- [rad] measured road-wheel angle
  steering_cmd REAL NOT NULL,         -- [rad] commanded
  v          REAL NOT NULL,           -- [m/s] measured speed, < 0 in reverse
  v_cmd      REAL NOT NULL,
  maneuver   INTEGER NOT NULL,        -- index into the plan's maneuvers
  state      TEXT NOT NULL,           -- state-machine state
  e_lat      REAL NOT NULL,           -- [m] lateral error of the guidance point
  PRIMARY KEY (run_id, seq)
) WITHOUT ROWID;

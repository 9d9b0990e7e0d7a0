-- The vehicle parameters set through PUT /api/v1/vehicle, so they outlive a restart. One row at
-- most; when present it takes precedence over the configuration file's "vehicle".
CREATE TABLE vehicle (
  id          INTEGER PRIMARY KEY CHECK (id = 1),
  body        TEXT NOT NULL,          -- the vehicle JSON as accepted by the API
  updated_at  TEXT NOT NULL,
  updated_by  TEXT NOT NULL           -- token name of the operator who set it
);

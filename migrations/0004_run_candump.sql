-- The candump log (can-utils format) of every CAN frame sent and received during a run, stored
-- beside the database; NULL for runs on the in-process simulated truck.
ALTER TABLE runs ADD COLUMN candump TEXT;  -- path relative to the database's directory

-- The planner's search tree, kept apart from the plan so listing plans stays cheap.
ALTER TABLE plans ADD COLUMN tree TEXT;
CREATE INDEX plans_created ON plans(created_at);

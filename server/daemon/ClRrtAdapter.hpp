#pragma once

#include "daemon/Planner.hpp"
#include "planning/ClRrtPlanner.hpp"

namespace dockpilot::server {

/// The CL-RRT of core/planning (section 4.3) behind the daemon's Planner seam: decodes the scene
/// (server/io ScenarioJson), builds the two-level collision checker, solves with the request's
/// seed under the daemon's stop check, and writes the plan in the plan format (server/io
/// PlanJson). Samples carry no speed profile yet (t = 0, v = 0): the control loop sets speeds.
class ClRrtAdapter : public Planner {
 public:
  explicit ClRrtAdapter(ClRrtParams params = {}) : params_(params) {}
  PlanOutcome plan(const PlanRequest& request, const StopCheck& should_stop) override;

 private:
  ClRrtParams params_;
};

}  // namespace dockpilot::server

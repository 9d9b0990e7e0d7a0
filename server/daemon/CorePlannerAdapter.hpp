#pragma once

#include <functional>
#include <memory>
#include <string>

#include "daemon/Planner.hpp"
#include "planning/Planner.hpp"

namespace dockpilot::server {

/// Any planner of core/planning behind the daemon's Planner seam (used for IAM, 4.2): builds
/// the two-level collision checker for the decoded scene, runs the planner for the request's
/// start, slot and seed under the daemon's stop check, and writes the plan format (server/io
/// PlanJson). `make` builds the core planner for the request's vehicle.
class CorePlannerAdapter : public Planner {
 public:
  using Factory = std::function<std::unique_ptr<dockpilot::Planner>(const VehicleParams&)>;
  explicit CorePlannerAdapter(Factory make) : make_(std::move(make)) {}
  PlanOutcome plan(const PlanRequest& request, const StopCheck& should_stop) override;

 private:
  Factory make_;
};

}  // namespace dockpilot::server

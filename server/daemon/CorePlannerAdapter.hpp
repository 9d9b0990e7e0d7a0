#pragma once

#include <string>

#include "daemon/Planner.hpp"
#include "io/PlanningPipeline.hpp"

namespace dockpilot::server {

/// A planner of core/planning (IAM 4.2, CL-RRT 4.3, the cascade 4.1) behind the daemon's Planner
/// seam. Per request it builds the planner with server/io's make_planner (the same construction
/// as the command line), the two-level collision checker for the decoded scene, plans for the
/// request's start, slot and seed under the daemon's stop check, and then runs the shared
/// post-processing (PlanPostProcessor::process: steering connection (4.5) from the start, smoothing (4.6)
/// with re-check, speed profile (4.7)), so every sample carries t and a signed v. A plan whose
/// connection collides or jackknifes is not solved (status "not_drivable"). The plan is written in the plan format (PlanJson); the
/// CL-RRT's search tree is kept when the request asks for it.
/// The operator's figures of a plan (issue 15): length_m, reverse_m, direction_changes,
/// duration_s, clearance_m (smallest distance of the truck or trailer footprint to a static
/// obstacle's shape along the plan, null without obstacles) and cost (the planner's path cost).
nlohmann::json plan_figures(const Plan& plan, const Scenario& scene, double cost);

class CorePlannerAdapter : public Planner {
 public:
  /// `name`: "iam", "cascade" or "clrrt" (throws std::invalid_argument otherwise). `options`
  /// carries the cascade's selector, loaded once by the caller.
  CorePlannerAdapter(std::string name, io::PlannerOptions options);
  PlanOutcome plan(const PlanRequest& request, const StopCondition& stop) override;

 private:
  /// request.alternatives > 1: further drivable plans, different from `first`, into o.alternatives.
  void add_alternatives(const PlanRequest& r, const StopCondition& stop, const Scenario& scene,
                        const StateValidityChecker& checker, const StateValidityChecker& margin,
                        const DrivablePlanResult& first, PlanOutcome& o) const;

  std::string name_;
  io::PlannerOptions options_;
};

}  // namespace dockpilot::server

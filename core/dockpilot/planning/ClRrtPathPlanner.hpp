#pragma once

#include <string>

#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot {

/// CL-RRT (ClRrtPlanner, optionally several trees in parallel with ParallelClRrt) behind the
/// Planner interface, so the cascade and the command line treat it like IAM. The vehicle is the
/// scenario's; the seed, start, target slot and stop predicate come with each request.
///
/// The plan's status is the search's (one PlanStatus vocabulary); an unknown target slot ->
/// InvalidInput. Plan::stats.cost is Plan::path_cost() (comparable with IAM); the CL-RRT
/// cost (4.12) is in ClRrtResult.
class ClRrtPathPlanner : public Planner {
 public:
  /// `trees` independent trees on up to `threads` threads (1 / 1: a single tree, no thread).
  explicit ClRrtPathPlanner(const ClRrtParams& params = {}, int trees = 1, int threads = 1,
                            std::string name = "clrrt");

  std::string name() const override { return name_; }
  /// `data` receives the search's figures (PlannerData::clrrt, when a tree was grown) and, with
  /// set_record_tree, its last tree.
  Plan plan(const PlanningRequest& request, PlannerData* data = nullptr) const override;

  /// Hand the last tree grown to PlannerData::tree, for display (single-tree searches only; the
  /// parallel search does not record).
  void set_record_tree(bool on) { record_tree_ = on; }

  /// Converts a CL-RRT result into a Plan for `vehicle` (samples with arc length, poses of both
  /// axles, yaw angles, curvature tan(alpha) / L2 (3.1) and steering; t and v stay 0 until a
  /// speed profile is applied).
  static Plan to_plan(const ClRrtResult& r, const VehicleParams& vehicle, const std::string& name);
  /// The maneuvers of a CL-RRT solution as plan maneuvers (the samples of to_plan).
  static std::vector<Maneuver> to_maneuvers(const std::vector<ClRrtManeuver>& maneuvers,
                                            const VehicleParams& vehicle);

 private:
  ClRrtParams params_;
  int trees_;
  int threads_;
  std::string name_;
  bool record_tree_ = false;
};

}  // namespace dockpilot

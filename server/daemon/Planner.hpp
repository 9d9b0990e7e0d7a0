#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dockpilot/planning/StopCondition.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::server {

/// What a planning job asks for. The scenario is kept as JSON (the scenes format) so a planner
/// adapter can decode whatever it needs; start, slot and vehicle are already decoded and checked.
struct PlanRequest {
  nlohmann::json scenario;     ///< the scenario document
  Scenario scene;              ///< the same, decoded and validated (server/io ScenarioJson)
  VehicleParams vehicle;       ///< vehicle the plan is for
  TrailerAxleState start;      ///< start configuration P (trailer axle)
  ParkingSlot slot;            ///< target slot
  std::string planner;         ///< "cascade" | "iam" | "clrrt" | "direct"
  double budget_s = 5.0;       ///< [s] wall-time budget
  std::uint64_t seed = 1;      ///< seed of any randomised planner
  bool want_tree = false;      ///< keep the search tree for display
  double forward_speed = 1.0;  ///< [m/s] cruise speed used for the samples' v and t
  double reverse_speed = 0.6;  ///< [m/s] magnitude
  /// How many drivable plans to return (issue 15: the operator picks one). 1 (the default):
  /// the one plan of the search, exactly as before. > 1: once that one is found, further
  /// searches within the same budget (IAM when it was not the planner, the same planner with
  /// other seeds) add drivable plans that differ from those found (PlanOutcome::alternatives).
  int alternatives = 1;
};

/// A planner's answer. `status` is the planner's own outcome word (to_string(PlanStatus):
/// "solved", "start_in_collision", "time_budget_spent", "cancelled", ...; the direct planner's
/// "no_plan"); `plan` uses
/// the plan format of issue 4 (status, planner, stats, vehicle, maneuvers[].direction,
/// maneuvers[].samples[] with s, t, x_truck, y_truck, x_trailer, y_trailer, beta, delta,
/// curvature, steering, v) and is null unless solved.
struct PlanOutcome {
  bool solved = false;
  std::string status;
  std::string reason;  ///< why not, in words, when not solved
  nlohmann::json plan;
  nlohmann::json stats = nlohmann::json::object();
  nlohmann::json tree;  ///< {"nodes": [...], "edges": [...]} or null
  /// The further drivable plans of a request with alternatives > 1 (solved, each with its
  /// plan and stats, figures included; no tree), best first after this one. Empty otherwise.
  std::vector<PlanOutcome> alternatives;
};

/// The seam where the real planners (IAM, cascade, CL-RRT from core/) plug in: one adapter
/// class per planner, registered by name in the PlannerPool.
class Planner {
 public:
  virtual ~Planner() = default;
  /// `stop` fires once the job is cancelled or its budget spent (the PlannerPool reads the
  /// clock, so planners in core never have to).
  virtual PlanOutcome plan(const PlanRequest& request, const StopCondition& stop) = 0;
};

/// Deterministic single-maneuver planner for starts already lined up with the slot: a straight
/// reverse of the trailer axle from the start into the slot pose. Refuses (status "no_plan")
/// whenever the trailer heading, hitch angle or the start's lateral offset from the slot axis
/// would need more than one straight maneuver. Exists so the daemon, its API and the control
/// loop can be exercised end to end before the IAM planner (issue 4) lands; it is not a parking
/// planner.
class DirectPlanner : public Planner {
 public:
  struct Params {
    double max_heading_error = 0.035;  ///< [rad] trailer heading vs. slot axis (2 deg)
    double max_hitch = 0.035;          ///< [rad] |beta - delta| at the start
    double max_offset = 0.3;           ///< [m] lateral offset of the trailer axle from the axis
    double min_length = 0.5;           ///< [m] shortest maneuver
    double ds = 0.1;                   ///< [m] sample spacing
    double accel = 0.5;                ///< [m/s^2] ramp of the speed profile
  };
  DirectPlanner() = default;
  explicit DirectPlanner(Params p) : params_(p) {}
  PlanOutcome plan(const PlanRequest& request, const StopCondition& stop) override;

 private:
  Params params_;
};

}  // namespace dockpilot::server

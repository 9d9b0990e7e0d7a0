#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dockpilot/execution/PlanFollower.hpp"
#include "dockpilot/planning/OnlineClRrt.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Parameters of OnlineParkingSimulation (defaults in brackets).
struct OnlineSimulationParams {
  OnlineClRrtParams online;     ///< the planner (4.3.3)
  ExecutionParams execution;    ///< plant (lagged), controllers (chapter 5), criteria (5.1)
  double planner_period = 0.1;  ///< [s] perception / OnlineClRrt::update rate [0.1]
  double max_time = 300.0;      ///< [s] the run ends unparked after this [300]
  /// true: the planner is given each object's true future (the thesis's MATLAB set-up,
  /// 6.1.2.4); false [default]: a constant-velocity prediction from the object's perceived pose
  /// and velocity (finite difference over one perception period), as a tracker would give.
  bool perfect_prediction = false;
  double prediction_horizon = 20.0;  ///< [s] length of the constant-velocity prediction [20]
  double prediction_step = 0.5;      ///< [s] spacing of its timed poses [0.5]
  double record_every = 0.1;         ///< [s] spacing of the recorded trace [0.1]
  int max_snapshots = 10;            ///< pictures of the tree kept at events [10]
  /// [m] an object yields (waits) while its zone would come this close to the truck standing
  /// still in its way [0.5]; the truck moving gets no such courtesy.
  double yield_gap = 0.5;
};

/// A change of the planner's verdict during the run.
struct OnlineSimulationEvent {
  double t = 0.0;  ///< [s]
  OnlineAction action = OnlineAction::Continue;
  OnlineReason reason = OnlineReason::None;
  TruckAxleState truck;
  double speed = 0.0;  ///< [m/s]
  std::string object;  ///< the object of the predicted collision, if any
};

/// The state of the run at an event, for pictures like Fig. 6.9 / 6.10.
struct OnlineSnapshot {
  double t = 0.0;
  OnlineAction action = OnlineAction::Continue;
  TruckAxleState truck;
  std::vector<Pose2> objects;  ///< actual poses, in scenario order
  std::vector<ClRrtTreeEdge> tree;
  std::vector<Point2> removed;     ///< nodes the effective zones removed at this update
  std::vector<Point2> trajectory;  ///< truck rear axle of the current trajectory
};

/// One recorded instant: the truck (true state) and every object's actual pose.
struct OnlineTraceSample {
  double t = 0.0;
  TruckAxleState truck;
  double speed = 0.0;
  std::vector<Pose2> objects;
};

struct OnlineSimulationResult {
  /// "parked" (the last maneuver ended in the slot), "timeout", "no_trajectory" (none found by
  /// max_time), or the follower's failure ("jackknife", "diverged").
  std::string outcome;
  bool parked = false;
  bool success = false;      ///< parked and every criterion of 5.1 met
  ExecutionMetrics metrics;  ///< (5.1) over the whole run (ef_* of the final pose)
  /// Plant steps at which the exact geometric reference (ExactCollisionReference) finds the
  /// truck-trailer within the safety zone of a moving object at its ACTUAL pose, or meeting the
  /// static environment; the first of each with its time and object.
  int dynamic_collision_steps = 0;
  int static_collision_steps = 0;
  double first_collision_t = -1.0;
  std::string first_collision_with;
  /// [m] smallest distance between the truck-trailer and any moving object's actual shape,
  /// minus that object's safety zone (> 0: the zone was never entered).
  double min_zone_clearance = 0.0;
  int switches = 0, smooth_stops = 0, emergency_stops = 0, resumes = 0;
  int yield_steps = 0;    ///< plant steps some object waited for the standing truck
  double duration = 0.0;  ///< [s]
  int updates = 0;        ///< OnlineClRrt::update calls
  std::vector<OnlineSimulationEvent> events;
  std::vector<OnlineSnapshot> snapshots;
  std::vector<OnlineTraceSample> trace;
};

/// Closed-loop simulation of online CL-RRT among moving objects (thesis 6.1.2.4, Figs. 6.9 and
/// 6.10): the truck-trailer on the plant model (PlantModel, lagged steering) driven by
/// PlanFollower, OnlineClRrt updated every planner_period with the perceived objects, and the
/// objects moving along their ACTUAL motion, which is the scenario's DynamicObstacle::prediction
/// (timed poses) on the object's own clock, which pauses while the object yields to the truck
/// standing in its way (a road user does not drive into a standing vehicle; a moving truck gets
/// no such courtesy, so every collision counted is one the truck drove into). The planner's
/// verdicts become commands: Switched starts a new PlanFollower on the new trajectory, SmoothStop /
/// EmergencyStop brake at the verdict's deceleration (steering still from the follower), Continue
/// after a stop restarts the follower on the rest of the current trajectory. Every plant step is
/// checked with the exact geometric reference against the objects' actual poses. Deterministic for
/// a seed; reads no clock.
class OnlineParkingSimulation {
 public:
  explicit OnlineParkingSimulation(const OnlineSimulationParams& params = {});
  /// Throws std::invalid_argument for a scenario the checkers refuse (naming the field).
  OnlineSimulationResult run(const Scenario& scene, std::uint64_t seed) const;
  const OnlineSimulationParams& params() const { return params_; }

 private:
  OnlineSimulationParams params_;
};

}  // namespace dockpilot

#pragma once

#include <cstdint>

#include "dockpilot/collision/EnvironmentChecker.hpp"
#include "dockpilot/collision/ObstacleChecker.hpp"
#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/collision/VehicleFootprint.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Parameters of TwoLevelCollisionChecker (defaults in brackets).
struct TwoLevelCollisionCheckerParams {
  /// Level 1 cover: circle spacing [1.0 m], rectangles per circle [3], bounding-box prefilter.
  EnvironmentCheckParams environment;
  /// [m] swept check: largest displacement of any footprint point, relative to any moving
  /// object, between two consecutive checked poses [0.05 m]. Each checked pose is grown by half
  /// of it, which makes the swept check conservative (see is_motion_valid).
  double motion_resolution = 0.05;
  /// Refuse (std::invalid_argument) motions that would need more sub-steps than this [10^6]: a
  /// motion that long is a caller bug, not a query.
  std::int64_t max_motion_steps = 1'000'000;
};

/// The two-level collision check of thesis 4.4 (Figure 4.11) behind the planners'
/// StateValidityChecker interface: level 1 (EnvironmentChecker: workspace bounds and the
/// occupancy grid through the circle-rectangle cover and the integral image), then level 2
/// (ObstacleChecker: static obstacles grown by their safety zones, and moving objects at a time
/// stamp). Both levels are conservative (level 2 exact), so a pose reported valid overlaps
/// nothing. Built once from a Scenario; const and thread-safe afterwards.
class TwoLevelCollisionChecker : public StateValidityChecker {
 public:
  /// Throws std::invalid_argument naming the field when the scenario or parameters are invalid.
  explicit TwoLevelCollisionChecker(const Scenario& scenario,
                                    const TwoLevelCollisionCheckerParams& params = {});

  /// Inside the workspace, free of the grid and of every static obstacle. Moving objects are
  /// not considered (use is_valid_at). A state with a non-finite component is invalid.
  bool is_valid(const TruckAxleState& s) const override;
  /// is_valid and free of every moving object at its predicted pose at time t [s].
  bool is_valid_at(const TruckAxleState& s, double t) const override;

  /// Swept check of the motion from a at time ta [s] to b at time tb [s] (tb >= ta, else
  /// std::invalid_argument). The motion between the two is taken as the linear interpolation of
  /// the truck-axle position and of beta and delta (each the shorter way round), time linear.
  /// It is cut into n equal steps so that every footprint point moves at most
  /// d = motion_resolution relative to every moving object per step, and each of the n + 1
  /// poses is checked with the footprint grown by d / 2. Guarantee: any point of an obstacle that
  /// the interpolated motion touches lies within d / 2 of one of the checked footprints, hence
  /// inside a grown one, so a colliding motion is never reported valid, however thin the
  /// obstacle. A motion that merely passes within d / 2 of an obstacle may be refused.
  bool is_motion_valid(const TruckAxleState& a, double ta, const TruckAxleState& b,
                       double tb) const override;

  /// The same answer computed sub-step by sub-step only (is_motion_valid first tries one grown
  /// check of the middle pose); n < 1: motion_steps. For tests and benchmarks.
  bool is_motion_valid_stepwise(const TruckAxleState& a, double ta, const TruckAxleState& b,
                                double tb, std::int64_t n = 0) const;

  /// Number of steps n the swept check cuts the motion into (>= 1).
  std::int64_t motion_steps(const TruckAxleState& a, double ta, const TruckAxleState& b,
                            double tb) const;

  /// The levels one by one (no dynamic objects), for tests and the false-positive measure.
  /// Level 1: outside the workspace or the cover meets an occupied cell.
  bool level1_collides(const TruckAxleState& s) const;
  /// Level 2: some static obstacle, grown by its margin, meets a body.
  bool level2_collides(const TruckAxleState& s) const;
  /// Level 2 for moving objects at time t [s].
  bool dynamic_collides(const TruckAxleState& s, double t) const;

  BodyRects footprints(const TruckAxleState& s) const { return footprint_.pose(s); }
  const VehicleFootprint& footprint() const { return footprint_; }
  const EnvironmentChecker& environment() const { return environment_; }
  const ObstacleChecker& obstacles() const { return obstacles_; }
  const TwoLevelCollisionCheckerParams& params() const { return params_; }

 private:
  bool pose_collides(const BodyRects& b, bool with_dynamic, double t, double inflation) const;
  /// [m] bound on the displacement of any point of a footprint grown by motion_resolution / 2
  /// along the interpolated motion from a to b (static scene).
  double static_displacement(const TruckAxleState& a, const TruckAxleState& b) const;
  /// motion_steps for a static displacement bound, inputs already checked.
  std::int64_t steps_for(double displacement, double ta, double tb) const;

  TwoLevelCollisionCheckerParams params_;
  VehicleFootprint footprint_;
  EnvironmentChecker environment_;
  ObstacleChecker obstacles_;
  double truck_reach_;    // [m] farthest truck corner from the truck rear axle
  double trailer_reach_;  // [m] farthest trailer corner from the hitch
};

}  // namespace dockpilot

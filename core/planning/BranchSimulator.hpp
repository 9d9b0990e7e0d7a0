#pragma once

#include <functional>
#include <vector>

#include "model/KinematicModel.hpp"
#include "model/TruckTrailerState.hpp"
#include "model/VehicleParams.hpp"
#include "path/ReferencePath.hpp"
#include "planning/DubinsPath.hpp"
#include "scene/Scenario.hpp"

namespace dockpilot {

/// The reference one CL-RRT branch tracks: a curve of constant-curvature pieces starting at the
/// guidance point's pose, yaw = direction of travel [rad] (truck rear axle heading beta when
/// driving forward; trailer axle heading delta + pi when reversing, 5.1). `extension` [m] of
/// straight line is appended past the end so the look-ahead never runs off the curve.
struct BranchGuide {
  Pose2 start;
  std::vector<CurvaturePiece> pieces;
  double extension = 8.0;

  double length() const;
};

/// Tuning of the closed-loop branch simulation. Speeds and gains follow section 5.2 / Table 5.2
/// in spirit; the step is the planner's, coarser than the 100 Hz of the real controller.
struct BranchSimulatorParams {
  double speed_forward = 2.78;       ///< [m/s] forward speed (5.2)
  double speed_reverse = -1.39;      ///< [m/s] reverse speed (5.2)
  double dt_forward = 0.1;           ///< [s] simulation step forward (0.28 m of travel)
  double dt_reverse = 0.2;           ///< [s] simulation step in reverse (0.28 m of travel)
  double lookahead_forward = 6.0;    ///< [m] pure-pursuit look-ahead on the truck rear axle
  double lookahead_reverse = 9.0;    ///< [m] reverse pure-pursuit look-ahead on the trailer axle
  double hitch_gain = 1.2;           ///< [rad/rad] hitch stabiliser gain (reverse inner loop)
  double max_hitch_reference = 0.6;  ///< [rad] bound on the reference hitch angle (< gamma_max)
  double guide_sample_step = 0.25;   ///< [m] sampling of the guide polyline
};

/// Outcome of one closed-loop branch simulation.
struct BranchOutcome {
  enum class End {
    Completed,  ///< the guidance point reached the end of the guide
    TimeUp,     ///< the requested simulation time was spent
    Rejected,   ///< the caller's step check refused a step (collision, branch limits)
    Jackknife,  ///< |gamma| exceeded gamma_max
  };
  End end = End::Rejected;
  std::vector<TruckAxleState> states;  ///< truck-axle poses, states[0] = start
  std::vector<double> steering;        ///< [rad] steering angle applied on the way to states[i]
                                       ///< (steering[0] = initial steering)
  double length = 0.0;                 ///< [m] arc length travelled by the truck rear axle
  double time = 0.0;                   ///< [s] simulated time
};

/// Closed-loop simulation of the kinematic model (3.1) along a BranchGuide: forward, a pure
/// pursuit on the truck rear axle; reverse, a pure pursuit on the trailer axle that gives a
/// reference hitch angle (parameters.md slip 3: from the steady state of (3.1)) cascaded with a
/// proportional hitch stabiliser around the equilibrium steering (5.14). Steering angle and rate
/// are saturated at alpha_max and alpha_rate_max, so every simulated branch is drivable.
///
/// This is the planner's own light-weight closed loop (coarse step, no scheduling); the executed
/// plan is tracked by the full controllers of core/control.
class BranchSimulator {
 public:
  /// Called for each new step (from, to); returning false ends the simulation as Rejected.
  using StepCheck = std::function<bool(const TruckAxleState& from, const TruckAxleState& to)>;

  BranchSimulator(const VehicleParams& vehicle, const BranchSimulatorParams& params);

  /// Simulates from `start` (with the steering angle `steering0` [rad]) along `guide` in
  /// direction `dir` for at most `max_time` [s].
  BranchOutcome simulate(const TruckAxleState& start, double steering0, Direction dir,
                         const BranchGuide& guide, double max_time, const StepCheck& check) const;

  double speed(Direction dir) const {
    return dir == Direction::Forward ? params_.speed_forward : params_.speed_reverse;
  }
  const VehicleParams& vehicle() const { return model_.params(); }
  const BranchSimulatorParams& params() const { return params_; }

 private:
  KinematicModel model_;
  BranchSimulatorParams params_;
};

/// Pose of the guidance point in the direction of travel: truck rear axle with yaw beta
/// forward, trailer axle with yaw delta + pi in reverse (5.1).
Pose2 guidance_pose(const TruckAxleState& s, const VehicleParams& p, Direction dir);

}  // namespace dockpilot

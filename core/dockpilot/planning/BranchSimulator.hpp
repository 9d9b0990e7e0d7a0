#pragma once

#include <functional>
#include <vector>

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/path/ReferencePath.hpp"
#include "dockpilot/planning/DubinsPath.hpp"
#include "dockpilot/scene/Scenario.hpp"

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

/// Tuning of the closed-loop branch simulation: speeds of section 5.2, a planner step coarser
/// than the 100 Hz of the real controller (the controllers' gains are the product's defaults).
struct BranchSimulatorParams {
  double speed_forward = 2.78;   ///< [m/s] forward speed (5.2)
  double speed_reverse = -1.39;  ///< [m/s] reverse speed (5.2)
  double dt_forward = 0.1;       ///< [s] simulation step forward (0.28 m of travel)
  double dt_reverse = 0.2;       ///< [s] simulation step in reverse (0.28 m of travel)
  /// [rad] hitch angle bounding the trailer curvature a reverse pure-pursuit arc may ask for
  /// (the arc pre-check rejects sharper arcs); below gamma_max.
  double max_hitch_reference = 0.6;
  double guide_sample_step = 0.25;  ///< [m] sampling of the guide polyline
  /// [rad] steering authority a forward branch leaves unused: its steering is clamped to
  /// alpha_max minus this [0.04]. The real steering lags the model's (PlantModel), so a forward
  /// path planned at full lock leaves the executor nothing to correct with, and the truck swings
  /// wide of the curve. Reverse branches keep full authority: the hitch stabiliser needs it, and
  /// reverse curves are bounded by max_hitch_reference instead.
  double forward_steering_reserve = 0.04;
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

/// Closed-loop simulation of the kinematic model (3.1) along a BranchGuide under the product's
/// path-following controllers: forward, the adaptive pure pursuit on the truck rear axle
/// (ForwardPurePursuit, (5.2)-(5.5)); reverse, the reverse pure pursuit on the trailer axle
/// cascaded with the LQ hitch stabiliser (ReversePurePursuitLq). The controllers saturate the
/// steering angle and rate, so every simulated branch is drivable; a hitch angle beyond
/// gamma_max ends the run as a jackknife.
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

#pragma once

#include <optional>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// Parameters of the footprint prediction. Times [s], lengths [m].
struct FootprintGuardParams {
  double horizon = 1.5;      ///< [s] prediction horizon (the issue's 1-2 s)
  double step = 0.1;         ///< [s] prediction step (truck travel <= 0.3 m at cruise speed)
  double min_travel = 0.3;   ///< [m] looked ahead at least this far while the truck moves
  double standstill = 0.02;  ///< [m/s] below this speed nothing is predicted
};

/// A predicted contact: when and where.
struct PredictedContact {
  double time = 0.0;      ///< [s] from now
  double distance = 0.0;  ///< [m] truck travel from now
  TruckAxleState pose;    ///< first predicted footprint that is not valid
};

/// Predicts the truck's footprint over the next `horizon` seconds from the measured state, with
/// the measured steering angle and speed held (model (3.1)), up to the rest of the maneuver (the
/// truck stops at its end), and asks the StateValidityChecker (static obstacles with their
/// safety zones, occupied cells, workspace edge) about every predicted pose. The executor stops
/// the truck on a predicted contact before the footprint enters a zone, whatever the plan says:
/// a driven truck can be off its plan, and a plan can be wrong. Holding the steering makes the
/// prediction conservative on curves the truck is about to straighten; plans keep a tracking
/// margin (io::kTrackingMargin), so a truck on its plan is not stopped. Deterministic and const.
class FootprintGuard {
 public:
  FootprintGuard(const VehicleParams& vehicle, const StateValidityChecker& checker,
                 FootprintGuardParams params = {});

  /// `speed` [m/s] (< 0 reverse), `steering` [rad], `max_travel` [m] of truck travel left in
  /// the maneuver. Also reports the current pose when it is already not valid.
  std::optional<PredictedContact> check(const TruckAxleState& measured, double steering,
                                        double speed, double max_travel) const;

  /// The first of `poses` (a closed-loop prediction, PlanFollower::predict, `step` [s] apart,
  /// starting one step after `measured`) whose motion from the previous one is not valid.
  std::optional<PredictedContact> check_path(const TruckAxleState& measured,
                                             const std::vector<TruckAxleState>& poses,
                                             double step) const;

  const FootprintGuardParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  const StateValidityChecker& checker_;
  FootprintGuardParams params_;
};

}  // namespace dockpilot

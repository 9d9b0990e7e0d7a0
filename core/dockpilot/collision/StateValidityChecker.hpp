#pragma once

#include "dockpilot/model/TruckTrailerState.hpp"

namespace dockpilot {

/// What the planners know of the environment (OMPL's StateValidityChecker). Planners never see
/// the grid or the obstacle list; they ask this interface.
class StateValidityChecker {
 public:
  virtual ~StateValidityChecker() = default;

  /// True when the truck and trailer footprints at s are inside the workspace and overlap no
  /// occupied cell and no static obstacle (grown by its safety zone).
  virtual bool is_valid(const TruckAxleState& s) const = 0;

  /// As is_valid, and also free of every moving object at its predicted pose at time t [s].
  virtual bool is_valid_at(const TruckAxleState& s, double /*t*/) const { return is_valid(s); }

  /// Swept check of the motion from a (time ta) to b (time tb): valid only if the whole
  /// motion is, so that a long step cannot jump over a thin obstacle.
  virtual bool is_motion_valid(const TruckAxleState& a, double ta, const TruckAxleState& b,
                               double tb) const = 0;
};

}  // namespace dockpilot

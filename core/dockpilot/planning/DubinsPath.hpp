#pragma once

#include <array>
#include <optional>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// One constant-curvature piece of a planar curve: signed curvature [1/m] (> 0 turns left along
/// the direction of travel) held for `length` [m] of arc.
struct CurvaturePiece {
  double curvature = 0.0;
  double length = 0.0;
};

/// Shortest forward-only path of bounded curvature between two poses (Dubins 1957): three
/// pieces, arc-line-arc or arc-arc-arc, of radius `radius`. CL-RRT uses it as the reference that
/// the closed-loop controller tracks in goal connections and in the shortcuts of the path
/// optimisation (Algorithm 3): the vehicle itself is then simulated along it, so the curve is only
/// a guide, never the plan.
struct DubinsPath {
  std::array<CurvaturePiece, 3> pieces{};
  double length() const { return pieces[0].length + pieces[1].length + pieces[2].length; }

  /// Shortest of the six words LSL, RSR, LSR, RSL, RLR, LRL from `from` to `to` (poses in the
  /// world frame, yaw = direction of travel [rad]); nullopt only for radius <= 0.
  static std::optional<DubinsPath> shortest(const Pose2& from, const Pose2& to, double radius);
};

}  // namespace dockpilot

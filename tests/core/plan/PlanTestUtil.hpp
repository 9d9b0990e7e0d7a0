#pragma once
// Builds plans from constant-curvature pieces with the kinematic model, for tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot::testing {

struct Piece {
  double curvature;  // [1/m]
  double length;     // [m] > 0
};

/// Drives the pieces from `start` in `dir`, sampling every ds metres.
inline Maneuver drive(const TruckAxleState& start, Direction dir, const std::vector<Piece>& pieces,
                      const VehicleParams& vp, double ds = 0.1) {
  KinematicModel km(vp);
  Maneuver m;
  m.direction = dir;
  const double sign = dir == Direction::Forward ? 1.0 : -1.0;
  TruckAxleState s = start;
  double arc = 0.0;
  m.samples.push_back(make_sample(s, vp, 0.0, pieces.front().curvature));
  for (const auto& p : pieces) {
    const int n = std::max(1, static_cast<int>(std::ceil(p.length / ds)));
    const double h = p.length / n;
    const double alpha = std::atan(p.curvature * vp.L2);
    for (int i = 0; i < n; ++i) {
      s = km.step(s, sign, alpha, h, 4);  // v = +-1 m/s for h seconds = h metres
      arc += h;
      m.samples.push_back(make_sample(s, vp, arc, p.curvature));
    }
  }
  return m;
}

/// A reverse maneuver that ENDS at `end`: built by driving forward from `end` through the pieces
/// in reverse order (the hitch is stable that way) and reversing the samples.
inline Maneuver reverse_into(const TruckAxleState& end,
                             const std::vector<Piece>& pieces_in_driving_order,
                             const VehicleParams& vp, double ds = 0.1) {
  std::vector<Piece> rev(pieces_in_driving_order.rbegin(), pieces_in_driving_order.rend());
  Maneuver f = drive(end, Direction::Forward, rev, vp, ds);
  Maneuver m;
  m.direction = Direction::Reverse;
  const double L = f.samples.back().s;
  for (auto it = f.samples.rbegin(); it != f.samples.rend(); ++it) {
    PlanSample s = *it;
    s.s = L - s.s;
    m.samples.push_back(s);
  }
  return m;
}

}  // namespace dockpilot::testing

#include "dockpilot/model/TruckTrailerState.hpp"

#include <cmath>
#include <numbers>

namespace dockpilot {

double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - std::numbers::pi;
}

double hitch_angle(double beta, double delta) { return wrap_angle(beta - delta); }

Point2 hitch_point(const TruckAxleState& s, const VehicleParams& p) {
  return {s.x + p.H * std::cos(s.beta), s.y + p.H * std::sin(s.beta)};
}

TrailerAxleState to_trailer_axle(const TruckAxleState& s, const VehicleParams& p) {
  const Point2 h = hitch_point(s, p);
  return {s.beta, s.delta, h.x - p.L1 * std::cos(s.delta), h.y - p.L1 * std::sin(s.delta)};
}

TruckAxleState to_truck_axle(const TrailerAxleState& s, const VehicleParams& p) {
  const double hx = s.x + p.L1 * std::cos(s.delta);
  const double hy = s.y + p.L1 * std::sin(s.delta);
  return {s.beta, s.delta, hx - p.H * std::cos(s.beta), hy - p.H * std::sin(s.beta)};
}

}  // namespace dockpilot

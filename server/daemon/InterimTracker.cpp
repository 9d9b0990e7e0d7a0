#include "daemon/InterimTracker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dockpilot::server {

double InterimTracker::steering(const ManeuverPath& path, const TruckAxleState& truck,
                                const ManeuverPath::Projection& proj) const {
  const auto& v = vehicle_;
  double alpha = 0.0;
  if (!path.reverse) {
    GuidePoint target = path.lookahead(truck.x, truck.y, proj.s, params_.lookahead);
    const double eta = wrap_angle(std::atan2(target.y - truck.y, target.x - truck.x) - truck.beta);
    const double ld = std::max(std::hypot(target.x - truck.x, target.y - truck.y), 0.5);
    alpha = std::atan(2.0 * v.L2 * std::sin(eta) / ld);
  } else {
    const double gamma = hitch_angle(truck.beta, truck.delta);
    const double travel = truck.delta + std::numbers::pi;
    const double e_theta = wrap_angle(travel - proj.heading);
    const double k1 = params_.omega * params_.omega, k2 = 2.0 * params_.zeta * params_.omega;
    const double gmax = std::min(params_.gamma_ref_max, 0.8 * v.gamma_max);
    const double sin_ref =
        std::clamp(v.L1 * (k1 * proj.e_lat + k2 * e_theta), -std::sin(gmax), std::sin(gmax));
    const double gamma_ref = std::asin(sin_ref);
    const double K = (params_.k_gamma * (gamma - gamma_ref) + std::sin(gamma) / v.L1) /
                     (1.0 - v.H * std::cos(gamma) / v.L1);
    alpha = std::atan(K * v.L2);
  }
  return std::clamp(alpha, -v.alpha_max, v.alpha_max);
}

}  // namespace dockpilot::server

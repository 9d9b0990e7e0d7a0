#include "dockpilot/execution/FootprintGuard.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {

FootprintGuard::FootprintGuard(const VehicleParams& vehicle, const StateValidityChecker& checker,
                               FootprintGuardParams params)
    : vehicle_(vehicle), checker_(checker), params_(params) {
  if (!(params_.horizon > 0.0) || !(params_.step > 0.0))
    throw std::invalid_argument("FootprintGuardParams: horizon and step must be > 0");
}

std::optional<PredictedContact> FootprintGuard::check(const TruckAxleState& measured,
                                                      double steering, double speed,
                                                      double max_travel) const {
  if (!checker_.is_valid(measured)) return PredictedContact{0.0, 0.0, measured};
  if (std::abs(speed) < params_.standstill) return std::nullopt;
  const KinematicModel model(vehicle_);
  const double alpha = std::clamp(steering, -vehicle_.alpha_max, vehicle_.alpha_max);
  const double reach = std::min(std::max(std::abs(speed) * params_.horizon, params_.min_travel),
                                std::max(max_travel, 0.0));
  TruckAxleState x = measured;
  double t = 0.0, travel = 0.0;
  while (travel < reach - 1e-9) {
    const double ds = std::min(std::abs(speed) * params_.step, reach - travel);
    const double h = ds / std::abs(speed);
    const TruckAxleState next = model.step(x, speed, alpha, h);
    t += h;
    travel += ds;
    if (!checker_.is_motion_valid(x, 0.0, next, 0.0)) return PredictedContact{t, travel, next};
    x = next;
  }
  return std::nullopt;
}

std::optional<PredictedContact> FootprintGuard::check_path(const TruckAxleState& measured,
                                                           const std::vector<TruckAxleState>& poses,
                                                           double step) const {
  if (!checker_.is_valid(measured)) return PredictedContact{0.0, 0.0, measured};
  TruckAxleState prev = measured;
  double travel = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    travel += std::hypot(poses[i].x - prev.x, poses[i].y - prev.y);
    if (!checker_.is_motion_valid(prev, 0.0, poses[i], 0.0))
      return PredictedContact{step * static_cast<double>(i + 1), travel, poses[i]};
    prev = poses[i];
  }
  return std::nullopt;
}

}  // namespace dockpilot

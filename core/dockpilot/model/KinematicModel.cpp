#include "dockpilot/model/KinematicModel.hpp"

#include <cmath>
#include <limits>

namespace dockpilot {

TrailerAxleRates KinematicModel::rates(const TrailerAxleState& s, double v, double alpha) const {
  const double K = std::tan(alpha) / params_.L2;
  const double g = s.beta - s.delta;
  const double vk = v * K;
  TrailerAxleRates r;
  r.beta = vk;
  r.delta = (v * std::sin(g) + vk * params_.H * std::cos(g)) / params_.L1;
  const double along = v * std::cos(g) - vk * params_.H * std::sin(g);
  r.x = along * std::cos(s.delta);
  r.y = along * std::sin(s.delta);
  return r;
}

namespace {
// (3.1) hitch-angle rate for the truck-axle curvature K = tan(alpha) / L2.
inline double gamma_rate_k(double gamma, double v, double K, const VehicleParams& p) {
  return v * (K - std::sin(gamma) / p.L1 - K * p.H * std::cos(gamma) / p.L1);
}
}  // namespace

double KinematicModel::gamma_rate(double gamma, double v, double alpha) const {
  return gamma_rate_k(gamma, v, std::tan(alpha) / params_.L2, params_);
}

TruckAxleState KinematicModel::step(const TruckAxleState& s, double v, double alpha, double dt,
                                    int substeps) const {
  const double K = std::tan(alpha) / params_.L2;
  const double ds = v * dt;           // signed arc length of the truck axle
  const double dbeta = K * ds;
  TruckAxleState out = s;
  out.beta = s.beta + dbeta;
  // Exact arc; the chord form sin(x)/x keeps it well conditioned for K -> 0.
  const double half = 0.5 * dbeta;
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord_heading = s.beta + half;
  out.x = s.x + ds * sinc * std::cos(chord_heading);
  out.y = s.y + ds * sinc * std::sin(chord_heading);

  // Hitch angle under constant K is autonomous: gamma_dot = f(gamma).
  const int n = substeps < 1 ? 1 : substeps;
  const double h = dt / n;
  double g = s.beta - s.delta;
  for (int i = 0; i < n; ++i) {
    const double k1 = gamma_rate_k(g, v, K, params_);
    const double k2 = gamma_rate_k(g + 0.5 * h * k1, v, K, params_);
    const double k3 = gamma_rate_k(g + 0.5 * h * k2, v, K, params_);
    const double k4 = gamma_rate_k(g + h * k3, v, K, params_);
    g += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  out.delta = out.beta - g;
  return out;
}

TrailerAxleState KinematicModel::step(const TrailerAxleState& s, double v, double alpha, double dt,
                                      int substeps) const {
  return to_trailer_axle(step(to_truck_axle(s, params_), v, alpha, dt, substeps), params_);
}

double KinematicModel::equilibrium_steering(double gamma_e) const {
  return std::atan2(params_.L2 * std::sin(gamma_e), params_.L1 - params_.H * std::cos(gamma_e));
}

double KinematicModel::equilibrium_hitch(double curvature) const {
  // sin(g) + K H cos(g) = K L1  ->  R sin(g + phi) = K L1 with R = sqrt(1 + K^2 H^2),
  // phi = atan(K H). The branch through g = 0 at K = 0 is g = asin(K L1 / R) - phi.
  const double K = curvature;
  const double R = std::sqrt(1.0 + K * K * params_.H * params_.H);
  const double arg = K * params_.L1 / R;
  if (std::abs(arg) > 1.0) return std::numeric_limits<double>::quiet_NaN();
  return std::asin(arg) - std::atan(K * params_.H);
}

}  // namespace dockpilot

#include "dockpilot/control/HitchLinearization.hpp"

#include <cmath>
#include <stdexcept>

namespace dockpilot {

double HitchLinearization::a_bar(double gamma_e, double alpha_e) const {
  const double ta = std::tan(alpha_e);
  return -(std::cos(gamma_e) - params_.H / params_.L2 * ta * std::sin(gamma_e)) / params_.L1;
}

double HitchLinearization::b_bar(double gamma_e, double alpha_e) const {
  const double ta = std::tan(alpha_e);
  return (1.0 + ta * ta) * (1.0 - params_.H / params_.L1 * std::cos(gamma_e)) / params_.L2;
}

double HitchLinearization::lq_gain(double a_bar, double b_bar, double q, double v) {
  if (b_bar == 0.0 || !std::isfinite(b_bar)) {
    throw std::invalid_argument("HitchLinearization::lq_gain: B must be finite and != 0");
  }
  if (!(q >= 0.0)) throw std::invalid_argument("HitchLinearization::lq_gain: Q must be >= 0");
  if (v == 0.0 || !std::isfinite(v)) {
    throw std::invalid_argument("HitchLinearization::lq_gain: v must be finite and != 0");
  }
  const double root = std::sqrt(a_bar * a_bar + b_bar * b_bar * q);
  return (a_bar + (v > 0.0 ? root : -root)) / b_bar;
}

double HitchLinearization::hitch_for_trailer_curvature(double kappa_t) const {
  const double L1 = params_.L1;
  return std::atan(kappa_t * L1) -
         std::asin(kappa_t * params_.H / std::sqrt(1.0 + kappa_t * kappa_t * L1 * L1));
}

double HitchLinearization::trailer_curvature_for_hitch(double gamma) const {
  return std::sin(gamma) / (params_.L1 * std::cos(gamma) - params_.H);
}

}  // namespace dockpilot

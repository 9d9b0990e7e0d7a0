#include "dockpilot/planning/HitchAngleSolution.hpp"

#include <algorithm>
#include <cmath>

namespace dockpilot {

double HitchAngleSolution::rate(double gamma, double K) const {
  return K - std::sin(gamma) / L1_ - K * H_ * std::cos(gamma) / L1_;
}

double HitchAngleSolution::propagate(double gamma0, double K, double s) const {
  if (s == 0.0) return gamma0;
  const double phi = std::atan(K * H_);
  const double b = std::sqrt(1.0 + K * K * H_ * H_) / L1_;
  const double disc = b * b - K * K;
  if (disc > 1e-12 * b * b) {
    const double c = std::sqrt(disc);
    const double u0 = gamma0 + phi;
    const double w0 = std::tan(0.5 * u0);
    const double wm = K / (b + c);
    const double den0 = K * w0 - (b + c);
    const double y0 = (w0 - wm) / den0;
    const double y = y0 * std::exp(-c * s);
    const double w = (y * (b + c) - wm) / (y * K - 1.0);
    return 2.0 * std::atan(w) - phi;
  }
  // No real equilibrium: RK4 on small steps.
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(s) / 0.05)));
  const double h = s / n;
  double g = gamma0;
  for (int i = 0; i < n; ++i) {
    const double k1 = rate(g, K);
    const double k2 = rate(g + 0.5 * h * k1, K);
    const double k3 = rate(g + 0.5 * h * k2, K);
    const double k4 = rate(g + h * k3, K);
    g += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return g;
}

}  // namespace dockpilot

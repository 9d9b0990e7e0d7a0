#pragma once

#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// Exact solution of the hitch-angle ODE of (3.1) under a constant truck curvature K [1/m]:
///   d gamma / d s = K - sin(gamma) / L1 - K H cos(gamma) / L1,
/// s the signed distance travelled by the truck rear axle (> 0 forward, < 0 reverse).
///
/// This replaces the closed form (4.8)-(4.11), whose square roots D_b, D_d are of negative
/// numbers in the ordinary case |K| sqrt(L1^2 - H^2) < 1 (parameters.md, slip 6). With
/// u = gamma + phi, phi = atan(K H), b = sqrt(1 + K^2 H^2) / L1 the ODE is du/ds = K - b sin u;
/// w = tan(u / 2) turns it into a constant-coefficient Riccati equation with real roots
/// w- = K / (b + c), w+ = (b + c) / K, c = sqrt(b^2 - K^2), solved in the form
///   Y(s) = (w - w-) / (K w - (b + c)) = Y(0) exp(-c s),
/// which stays well conditioned as K -> 0. When |K| >= b (curvature beyond what any hitch angle
/// can hold at steady state) there is no real root and the ODE is integrated by RK4 with steps of
/// at most 0.05 m instead.
class HitchAngleSolution {
 public:
  explicit HitchAngleSolution(const VehicleParams& params) : L1_(params.L1), H_(params.H) {}

  /// gamma after travelling signed distance s at constant curvature K, from gamma0 [rad].
  double propagate(double gamma0, double K, double s) const;

  /// Right-hand side d gamma / d s [rad/m].
  double rate(double gamma, double K) const;

 private:
  double L1_, H_;
};

}  // namespace dockpilot

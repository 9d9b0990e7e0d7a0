#pragma once

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// The hitch-angle subsystem of model (3.1) around an equilibrium (gamma_e, alpha_e), the pieces
/// the reverse cascade (5.7)-(5.15) needs. Everything is derived from the model we simulate
/// (KinematicModel::gamma_rate), not copied from the thesis text (parameters.md, slips 1-4):
///
///   gamma_dot = v (K - sin(gamma) / L1 - K H cos(gamma) / L1),  K = tan(alpha) / L2
///   gamma_dot ~= v (A (gamma - gamma_e) + B (alpha - alpha_e))                      (5.8)
///   A = d/dgamma = -(1 / L1) (cos(gamma_e) - (H / L2) tan(alpha_e) sin(gamma_e))    (5.9)
///   B = d/dalpha = (1 / L2) (1 + tan^2(alpha_e)) (1 - (H / L1) cos(gamma_e))         (5.10)
///
/// A and B are per metre travelled [1/m] and [1/(m rad)]; multiply by v for time rates.
class HitchLinearization {
 public:
  explicit HitchLinearization(const VehicleParams& params) : params_(params), model_(params) {}

  /// (5.9) with the sign of H of model (3.1) [1/m].
  double a_bar(double gamma_e, double alpha_e) const;
  /// (5.10) with the sign of H of model (3.1) [1/m per rad].
  double b_bar(double gamma_e, double alpha_e) const;

  /// (5.13) from the scalar Riccati equation (A.11) of x' = a x + b u, a = v A, b = v B, cost
  /// (5.12) int Q x^2 + u^2 dt:  P = (a + sqrt(a^2 + b^2 Q)) / b^2, u = -b P x, so
  ///   L = (a + sqrt(a^2 + b^2 Q)) / b = (A + sgn(v) sqrt(A^2 + B^2 Q)) / B,
  /// which for reverse (v < 0) is slip 4: L = (A - sqrt(A^2 + B^2 Q)) / B. The gain does not
  /// depend on |v| (the cost is time-scaled with the dynamics). Steering law (5.11):
  /// alpha = alpha_e - L (gamma - gamma_e). Throws std::invalid_argument for B = 0, Q < 0 or
  /// v = 0.
  static double lq_gain(double a_bar, double b_bar, double q, double v);

  /// (5.14), lost in the thesis (slip 2): steady steering that holds gamma_e [rad].
  double steering_for_hitch(double gamma_e) const { return model_.equilibrium_steering(gamma_e); }

  /// Corrected (5.7) (slip 3): the hitch angle that makes the trailer axle drive a circle of
  /// signed body-frame curvature kappa_t [1/m] (> 0: trailer heading delta increases per metre the
  /// trailer moves along its own +x axis). At steady state kappa_t = sin(g) / (L1 cos(g) - H), so
  ///   gamma_e = atan(kappa_t L1) - asin(kappa_t H / sqrt(1 + kappa_t^2 L1^2)).
  double hitch_for_trailer_curvature(double kappa_t) const;

  /// The inverse: body-frame trailer curvature held by a constant hitch angle [1/m].
  double trailer_curvature_for_hitch(double gamma) const;

  const VehicleParams& params() const { return params_; }

 private:
  VehicleParams params_;
  KinematicModel model_;
};

}  // namespace dockpilot

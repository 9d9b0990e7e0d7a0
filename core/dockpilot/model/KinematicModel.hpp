#pragma once

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// Time derivative of P = [beta, delta, x, y] (trailer-axle form).
struct TrailerAxleRates {
  double beta = 0.0, delta = 0.0, x = 0.0, y = 0.0;
};

/// The kinematic one-trailer model of chapter 3, with v [m/s] (negative in reverse) and the
/// steering angle alpha [rad] as inputs. Curvature K = tan(alpha) / L2 (3.1).
///
/// Hitch sign (3.1): H > 0 puts the hitch ahead of the truck rear axle, so
///   delta_dot = (v / L1) sin(gamma) + (v K H / L1) cos(gamma),  gamma = beta - delta.
class KinematicModel {
 public:
  explicit KinematicModel(const VehicleParams& params) : params_(params) {}

  const VehicleParams& params() const { return params_; }

  /// (3.1): rates of the trailer-axle form.
  TrailerAxleRates rates(const TrailerAxleState& s, double v, double alpha) const;

  /// Hitch-angle rate gamma_dot = v (K - sin(gamma) / L1 - K H cos(gamma) / L1) [rad/s]
  /// (parameters.md, slip 1).
  double gamma_rate(double gamma, double v, double alpha) const;

  /// Advances the truck-axle form by dt [s] with v and alpha held constant over the step
  /// (zero-order hold, as a discrete controller applies them). The truck axle moves on the exact
  /// arc of curvature K (closed form); the hitch angle, an autonomous ODE under constant K, is
  /// integrated by RK4 on `substeps` sub-intervals, which keeps the error far below a micrometre
  /// for the steps a 100 Hz controller or a planner uses.
  TruckAxleState step(const TruckAxleState& s, double v, double alpha, double dt,
                      int substeps = 1) const;

  /// Same step for the trailer-axle form (converted exactly through the truck-axle form).
  TrailerAxleState step(const TrailerAxleState& s, double v, double alpha, double dt,
                        int substeps = 1) const;

  /// (5.14), which the thesis lost (parameters.md, slip 2): the steady-state steering angle that
  /// holds a hitch angle gamma_e, from gamma_dot = 0: tan(alpha_e) = L2 sin(gamma_e) /
  /// (L1 - H cos(gamma_e)) [rad].
  double equilibrium_steering(double gamma_e) const;

  /// The inverse: the hitch angle gamma_e that a constant truck curvature K holds at steady state,
  /// i.e. the root of K (L1 - H cos(gamma)) = sin(gamma) on the stable branch that passes through
  /// gamma = 0 at K = 0 [rad]. Returns NaN when K is beyond the curvature the hitch can hold.
  double equilibrium_hitch(double curvature) const;

 private:
  VehicleParams params_;
};

}  // namespace dockpilot

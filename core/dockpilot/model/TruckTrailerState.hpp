#pragma once

#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// Configuration P = [beta, delta, x, y] of chapter 3: (x, y) is the trailer rear axle centre.
/// World frame ENU [m], yaw CCW from +x [rad].
struct TrailerAxleState {
  double beta = 0.0;   ///< [rad] truck heading
  double delta = 0.0;  ///< [rad] trailer heading
  double x = 0.0;      ///< [m] trailer axle x
  double y = 0.0;      ///< [m] trailer axle y
};

/// Configuration P̄ = [beta, delta, x̄, ȳ] of chapter 3: (x̄, ȳ) is the truck rear axle centre.
struct TruckAxleState {
  double beta = 0.0;   ///< [rad] truck heading
  double delta = 0.0;  ///< [rad] trailer heading
  double x = 0.0;      ///< [m] truck rear axle x
  double y = 0.0;      ///< [m] truck rear axle y
};

/// Point in the world frame [m].
struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// Hitch angle gamma = beta - delta, wrapped to (-pi, pi] [rad].
double hitch_angle(double beta, double delta);

/// Wraps an angle to (-pi, pi] [rad].
double wrap_angle(double a);

/// Hitch point: H ahead of the truck rear axle along beta (3.1) [m].
Point2 hitch_point(const TruckAxleState& s, const VehicleParams& p);

/// Exact conversions between the two forms: hitch = truck_axle + H (cos beta, sin beta),
/// trailer_axle = hitch - L1 (cos delta, sin delta).
TrailerAxleState to_trailer_axle(const TruckAxleState& s, const VehicleParams& p);
TruckAxleState to_truck_axle(const TrailerAxleState& s, const VehicleParams& p);

}  // namespace dockpilot

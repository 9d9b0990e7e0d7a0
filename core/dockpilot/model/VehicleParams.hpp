#pragma once

#include <numbers>

namespace dockpilot {

/// Rectangular footprint of one body, in that body's frame: x forward along the body heading,
/// y to the left, origin at the body's rear axle centre.
struct Footprint {
  double length = 0.0;        ///< [m] overall length, bumper to bumper
  double width = 0.0;         ///< [m] overall width
  double rear_overhang = 0.0; ///< [m] distance from the rear axle back to the rear bumper
};

/// Truck-semitrailer parameters. Defaults: Table 5.1 (L1, L2, H, alpha_max), section 5.2
/// (steering rate 34.37 deg/s, hitch bound 45 deg) and a European semi footprint
/// (parameters.md: tractor 2.55 m x 6 m, trailer 2.55 m x 13.6 m).
///
/// Sign convention of the hitch offset, model (3.1): H > 0 places the hitch (fifth wheel) H metres
/// AHEAD of the truck rear axle; H < 0 places it behind (the Pradalier and Astolfi set-ups of
/// Table 6.8 use H < 0).
struct VehicleParams {
  double L1 = 9.0;   ///< [m] trailer wheelbase: hitch to trailer axle
  double L2 = 3.6;   ///< [m] truck wheelbase: front axle to rear axle
  double H = 0.6;    ///< [m] off-axle hitch length, > 0 ahead of the truck rear axle (3.1)
  double alpha_max = 0.68;                           ///< [rad] steering angle bound
  double alpha_rate_max = 34.37 * std::numbers::pi / 180.0;  ///< [rad/s] steering rate bound
  double gamma_max = 45.0 * std::numbers::pi / 180.0;        ///< [rad] hitch angle bound (jackknife)

  /// Tractor body; rear_overhang measured from the truck rear axle.
  Footprint truck{6.0, 2.55, 1.0};
  /// Trailer body; rear_overhang measured from the trailer axle (group centre).
  Footprint trailer{13.6, 2.55, 3.1};

  /// [1/m] largest truck curvature, K_max = tan(alpha_max) / L2.
  double max_curvature() const;
};

}  // namespace dockpilot

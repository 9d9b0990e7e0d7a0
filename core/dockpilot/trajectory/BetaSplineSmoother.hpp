#pragma once

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// Parameters of the G2 smoothing (4.6). Lengths [m], speeds [m/s].
struct BetaSplineParams {
  double min_vertex_spacing = 1.5;  ///< [m] lower bound of the vertex distance
  double max_vertex_spacing = 5.0;  ///< [m] upper bound (limits corner cutting)
  /// Gain k of the steering-rate bounds delta_3..delta_5 of (4.16): the vertex distance is at
  /// least k |dK| v L2 / (3 alpha_rate_max), dK the largest curvature jump of the maneuver. The
  /// cubic B-spline with the curvature-corrected vertices turns a curvature step dK into a ramp
  /// of peak slope about dK / d (measured), so k = 3 / 0.8 keeps the steering rate at speed v
  /// within 80 % of alpha_rate_max.
  double rate_gain = 3.75;
  double v_forward = 2.78;      ///< [m/s] speed assumed by (4.16) forward
  double v_reverse = 1.39;      ///< [m/s] speed assumed by (4.16) reverse (magnitude)
  double sample_spacing = 0.1;  ///< [m] spacing of the dense output samples
  double check_spacing = 0.3;   ///< [m] spacing of the swept collision checks
  int repair_attempts = 3;      ///< halvings of the vertex distance tried after a collision
  /// Largest increase of the hitch-angle mismatch [rad] where two smoothed maneuvers meet,
  /// compared with the input plan (forward maneuvers keep their start hitch angle, reverse ones
  /// their end hitch angle, see smooth()).
  double max_junction_hitch_error = 0.12;
};

enum class SmoothingStatus {
  Smoothed,  ///< smoothed with the vertex distance of (4.16), checked
  Repaired,  ///< the first spline collided or broke a bound; a tighter one passed
  Rejected,  ///< no spline passed the checks: the input plan is returned unchanged
};

const char* to_string(SmoothingStatus s);

struct SmoothingResult {
  SmoothingStatus status = SmoothingStatus::Rejected;
  Plan plan;                              ///< smoothed plan (or the input when rejected)
  double spacing_scale = 1.0;             ///< factor applied to the (4.16) vertex distances
  double max_curvature = 0.0;             ///< [1/m] largest |K| of the output
  double max_junction_hitch_error = 0.0;  ///< [rad] increase over the input's mismatch
  int collision_checks = 0;
};

/// G2 smoothing of a plan with the uniform cubic beta-spline (4.15) (beta_1 = 1, beta_2 = 0:
/// the basis matrix printed under (4.15)). The truck rear-axle path of each maneuver gets
/// equally spaced control vertices (distance from (4.16)); the end vertices and the phantom
/// vertices before the start and after the end are placed so that the spline starts and ends at
/// exactly the maneuver's start and end position, with the same heading AND the same curvature:
/// with t, n the unit tangent and normal and e = K d^2 / 2,
///   V_0 = P_0 - e n / 3,  V_-1 = V_0 - d t + e n,  V_1 = V_0 + d t + e n
/// gives Q(0) = P_0, Q'(0) = d t, curvature 2 e / d^2 = K (likewise at the end).
/// The cubic B-spline is C2, so the curvature is continuous along each maneuver.
///
/// The trailer follows from the smoothed truck path through the exact hitch solution: a forward
/// maneuver is integrated from its start (the stable direction), a reverse one from its end
/// backwards in time (again the stable direction), so the final configuration in the slot is kept
/// exactly. Each output is re-checked (collisions through the checker, |K| <= K_max,
/// |gamma| <= gamma_max, junction mismatch); on failure the vertex distance is halved (repair),
/// and after repair_attempts the plan is rejected and returned unchanged.
class BetaSplineSmoother {
 public:
  explicit BetaSplineSmoother(const VehicleParams& vehicle, BetaSplineParams params = {});

  /// Smooths one maneuver (geometry only, no checks). spacing_scale multiplies the vertex
  /// distance. Maneuvers shorter than 3 sample spacings are returned unchanged.
  Maneuver smooth(const Maneuver& m, double spacing_scale = 1.0) const;

  /// Vertex distance chosen for the maneuver by (4.16) [m].
  double vertex_spacing(const Maneuver& m) const;

  /// Smooths and checks the whole plan (see class comment). checker may be null to skip the
  /// collision check (bounds are still checked).
  SmoothingResult smooth(const Plan& plan, const StateValidityChecker* checker) const;

  const BetaSplineParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  BetaSplineParams params_;
};

}  // namespace dockpilot

#pragma once

#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// Comfort and speed limits of the velocity profile (4.7), parameters.md. All magnitudes.
struct SpeedLimits {
  double v_forward = 2.78;    ///< [m/s] cruise cap forward (6.3: cruise control setting)
  double v_reverse = 1.39;    ///< [m/s] cruise cap reverse (magnitude)
  double a_max = 1.5;         ///< [m/s^2] longitudinal acceleration
  double jerk_max = 3.0;      ///< [m/s^3] longitudinal jerk u_max
  double a_lat_max = 2.0;     ///< [m/s^2] lateral acceleration
  double jerk_lat_max = 0.9;  ///< [m/s^3] lateral jerk
  /// Fraction of alpha_rate_max the cruise speed may demand on the path's steepest curvature
  /// change (the remainder is the controllers' authority). The post-processing of the plans the
  /// truck drives (planning/PlanPostProcessor, offline and online) uses 0.4, see
  /// PlanPostProcessor::default_limits().
  double steering_rate_fraction = 0.8;
  double v_min = 0.05;  ///< [m/s] floor of the cruise speed when the limits demand less
};

/// Jerk-optimal accelerate / cruise / decelerate profile of one maneuver of length L (4.7).
/// Both transitions follow (4.20)-(4.23) with a(0) = a(T) = 0, from 0 to the cruise speed and
/// back to 0 (every maneuver starts and ends at standstill, so the speed is zero at every
/// direction change). For a transition of duration T and speed change dv:
///   peak jerk 6 dv / T^2 at the ends   -> T >= sqrt(6 dv / u_max)       (4.26)
///   peak accel 1.5 dv / T at T / 2     -> T >= 1.5 dv / a_max           (4.27, corrected: the
///                                                                        thesis prints a square
///                                                                        root of a time^2/time)
///   lateral-jerk bound of (4.24): a <= u_lat R_min / (3 V) with R_min = 1 / max|K| of the
///   maneuver (the thesis prints sqrt(L2 / tan alpha_max); a radius is L2 / tan alpha) and the
///   overall bound is the smaller of the two ((4.25) says "max", a bound must be the min).
/// Magnitudes only: the caller applies the direction sign.
class SpeedProfile {
 public:
  SpeedProfile() = default;

  /// Profile for a maneuver of length [m] >= 0 whose cruise speed may not exceed v_cap [m/s] and
  /// whose largest |curvature| is max_curvature [1/m] (for (4.24)). Picks the largest cruise
  /// speed <= v_cap whose acceleration and deceleration fit in the length.
  static SpeedProfile make(double length, double v_cap, double max_curvature,
                           const SpeedLimits& limits);

  double length() const { return length_; }
  double cruise_speed() const { return v_c_; }
  double transition_time() const { return T_; }  ///< [s] duration of each transition
  double duration() const { return total_; }     ///< [s]

  double distance_at(double t) const;  ///< s(t) [m], clamped to [0, duration]
  double speed_at(double t) const;     ///< v(t) [m/s] >= 0
  double accel_at(double t) const;     ///< a(t) [m/s^2]
  double jerk_at(double t) const;      ///< u(t) [m/s^3]
  double time_at(double s) const;      ///< inverse of distance_at [s]

 private:
  double length_ = 0.0, v_c_ = 0.0, T_ = 0.0, cruise_time_ = 0.0, total_ = 0.0;
};

/// Applies the profile to every maneuver of the plan: sets t (cumulative over the plan, including
/// the standstill time needed to re-steer between maneuvers at alpha_rate_max) and the signed
/// speed v on every sample. The cruise speed of each maneuver is also capped so that
///   lateral acceleration v^2 |K| <= a_lat_max,
///   lateral jerk during cruise v^3 |dK/ds| <= jerk_lat_max,
///   steering rate v |d alpha / ds| <= steering_rate_fraction * alpha_rate_max.
void apply_speed_profile(Plan& plan, const SpeedLimits& limits);

/// The same with the cruise speed of maneuver k at most cruise_caps[k] [m/s] and without the
/// steering-rate cap: for a plan rolled out by the controllers at those speeds
/// (ClosedLoopRollout's schedule), whose steering already moves within the actuator's rate
/// limit. Re-deriving the steering-rate cap from such a plan would slow it again, since the
/// slower rollout follows the reference more tightly and so steers more per metre. Throws
/// std::invalid_argument unless there is one cap per maneuver.
void apply_speed_profile(Plan& plan, const SpeedLimits& limits,
                         const std::vector<double>& cruise_caps);

/// The largest cruise speed a maneuver's geometry allows under `limits` (before the length and
/// the direction cap are taken into account) [m/s].
double geometric_speed_cap(const Maneuver& m, const VehicleParams& vehicle,
                           const SpeedLimits& limits);

}  // namespace dockpilot

#pragma once

#include <cstddef>
#include <vector>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/path/ReferencePath.hpp"

namespace dockpilot {

/// Definitions the thesis leaves open (issue 2), used by every figure DockPilot prints.
struct MetricsDefinition {
  /// "converged": from the first time after which |e_lat| stays below this to the run's end [m].
  double converge_threshold = 0.1;
  /// "steady error": the largest |e_lat| over this final fraction of the run [-].
  double steady_fraction = 0.2;
  /// A start with |e_lat| at most this is "on the path": MO_lat is then the largest |e_lat|;
  /// otherwise MO_lat is the largest |e_lat| after the first crossing of the path [m].
  double on_path_tolerance = 0.05;
};

/// (5.1) and the settling figures of one maneuver. Lateral error at the guidance point: truck
/// rear axle forward, trailer axle reverse.
struct PathFollowingMetrics {
  double duration = 0.0;  ///< [s] T
  double iae_lat = 0.0;   ///< [m s] integral of |e_lat| dt
  double mae_lat = 0.0;   ///< [m] IAE_lat / T
  double mo_lat = 0.0;    ///< [m] see MetricsDefinition::on_path_tolerance
  /// [m] (5.1) read literally: largest |e_lat| after the rise time t_r, the first crossing of
  /// the path after |e_lat| first exceeded on_path_tolerance (equals mo_lat for off-path starts;
  /// for on-path starts it leaves out the first excursion, e.g. a turn-round). 0 if never.
  double mo_lat_after_rise = 0.0;
  double ef_lat = 0.0;     ///< [m] |e_lat| at the end
  double ef_beta = 0.0;    ///< [rad] |beta - beta_ref| at the end (ReferenceAttitude)
  double ef_delta = 0.0;   ///< [rad] |delta - delta_ref| at the end
  bool converged = false;  ///< |e_lat| < threshold from t_converge to the end
  double t_converge =
      -1.0;              ///< [s] first time after which |e_lat| stays below threshold; -1 if not
  double ess_lat = 0.0;  ///< [m] largest |e_lat| over the final steady_fraction of the run
  double max_abs_gamma = 0.0;          ///< [rad] largest |hitch angle|
  double max_abs_steering = 0.0;       ///< [rad] largest |commanded steering|
  double max_abs_steering_rate = 0.0;  ///< [rad/s] largest |commanded steering change| / dt
  /// (5.1) success test of a parking maneuver: ef_lat < 0.10 m, ef_beta, ef_delta < 3 deg,
  /// MO_lat < 0.4 m, MAE_lat < 0.10 m.
  bool parking_success() const;
};

/// The attitude a vehicle holds when its guidance point follows `sample` at steady state: the
/// body heading of the guided body from the path heading (reverse: travel heading - pi) and the
/// other body's from the equilibrium hitch angle of the path curvature. Used for the initial
/// error states [beta~, delta~, e_lat] of Table 6.8 and for ef_beta, ef_delta.
struct ReferenceAttitude {
  double beta = 0.0;   ///< [rad]
  double delta = 0.0;  ///< [rad]
  double gamma = 0.0;  ///< [rad] equilibrium hitch angle (NaN folded to the bound)
};
ReferenceAttitude reference_attitude(const PathSample& sample, Direction dir,
                                     const VehicleParams& params);

/// The vehicle state whose guidance point is `lateral_error` [m] left of the path at arc length s
/// with heading errors beta_err, delta_err [rad] of truck and trailer, both relative to the
/// path's body heading (the path heading forward, heading - pi in reverse): the initial error
/// state P_e = [beta~, delta~, e_lat] of Table 6.8. (Relative to the equilibrium attitude instead,
/// the forward figure-eight start [pi/6, 0, 3 m] would begin beyond the 45 deg hitch bound.)
TruckAxleState state_from_path_error(const ReferencePath& path, double s, Direction dir,
                                     const VehicleParams& params, double beta_err, double delta_err,
                                     double lateral_error);

/// The other reading of P_e: the guidance point as in state_from_path_error(), the heading errors
/// relative to the reference attitude (reference_attitude(): truck and trailer at the equilibrium
/// hitch angle of the path curvature at s), so that beta_err = delta_err gives the equilibrium
/// hitch and the error state is state minus reference state, as in the trajectory-tracking
/// literature the figure-eight benchmark comes from (Ljungqvist et al.).
TruckAxleState state_from_attitude_error(const ReferencePath& path, double s, Direction dir,
                                         const VehicleParams& params, double beta_err,
                                         double delta_err, double lateral_error);

/// Accumulates (5.1) sample by sample (fixed time step) and finalises with the definitions above.
class MetricsRecorder {
 public:
  explicit MetricsRecorder(const MetricsDefinition& def = {}) : def_(def) {}
  /// One sample at time t [s], held for dt [s].
  void add(double t, double dt, double lateral_error, double gamma, double steering_cmd,
           double steering_rate);
  /// Finishes with the final attitude errors [rad].
  PathFollowingMetrics finish(double ef_beta, double ef_delta) const;

 private:
  MetricsDefinition def_;
  std::vector<double> t_, e_;
  double iae_ = 0.0, duration_ = 0.0;
  double max_gamma_ = 0.0, max_steer_ = 0.0, max_rate_ = 0.0;
};

}  // namespace dockpilot

#pragma once

#include <optional>
#include <vector>

#include "dockpilot/control/PathFollowingController.hpp"
#include "dockpilot/control/PathFollowingMetrics.hpp"
#include "dockpilot/model/PlantModel.hpp"

namespace dockpilot {

/// How a closed-loop run ended.
enum class RunStatus {
  Converged,     ///< ended normally (path end or the time limit of a timed run), converged
  NotConverged,  ///< ended normally without converging
  Jackknife,     ///< |gamma| exceeded gamma_max: failure, run stopped
  Diverged,      ///< |e_lat| exceeded max_lateral_error: failure, run stopped
  Timeout,       ///< the time limit hit before the path end (runs that should reach the end)
};
const char* to_string(RunStatus s);

/// One run of a controller against the plant on one reference path.
struct SimulationOptions {
  double speed = 1.0;       ///< [m/s] commanded speed; its sign must match the controller
  double max_time = 200.0;  ///< [s] time limit
  /// true: the run ends when the guidance point passes the path end, and hitting max_time first
  /// is a Timeout. false: the run lasts max_time (e.g. laps of a circle).
  bool stop_at_path_end = true;
  /// [m] with stop_at_path_end: end the run when the guidance point passes this arc length
  /// instead of the path end (the path beyond it still gives the controller its look-ahead).
  std::optional<double> stop_s;
  double max_lateral_error = 30.0;  ///< [m] beyond this the run is stopped as Diverged
  std::optional<double> start_s;    ///< [m] guidance point's arc length at the start (hint)
  bool record_trajectory = true;
  int record_every = 1;  ///< keep every n-th step of the trajectory
  PlantOptions plant;    ///< plant set-up (dt is the controller period too)
  MetricsDefinition metrics;
};

/// One recorded step.
struct TrajectoryPoint {
  double t = 0.0;              ///< [s]
  TruckAxleState state;        ///< true state
  double steering_cmd = 0.0;   ///< [rad] controller output
  double steering = 0.0;       ///< [rad] actual road-wheel angle
  double v = 0.0;              ///< [m/s] actual speed
  double lateral_error = 0.0;  ///< [m] guidance point
  double s = 0.0;              ///< [m]
  double gamma = 0.0;          ///< [rad]
  double gamma_ref = 0.0;      ///< [rad] reverse only
  double q = 0.0;              ///< reverse only
  double lookahead = 0.0;      ///< [m]
};

struct SimulationResult {
  RunStatus status = RunStatus::NotConverged;
  PathFollowingMetrics metrics;
  std::vector<TrajectoryPoint> trajectory;
  TruckAxleState final_state;
};

/// Runs a PathFollowingController against PlantModel at the plant's dt (one control update per
/// plant step; the controller sees the measured state, the metrics use the true one). Stateless
/// and const: safe to call from several threads with different controllers.
class ClosedLoopSimulator {
 public:
  /// Throws std::invalid_argument for a zero/non-finite speed, dt <= 0 or max_time <= 0.
  ClosedLoopSimulator(const VehicleParams& vehicle, const SimulationOptions& options);

  /// Throws std::invalid_argument when the speed sign does not match controller.direction().
  SimulationResult run(PathFollowingController& controller, const ReferencePath& path,
                       const TruckAxleState& initial, double initial_steering = 0.0) const;

  const SimulationOptions& options() const { return options_; }

 private:
  VehicleParams vehicle_;
  SimulationOptions options_;
};

}  // namespace dockpilot

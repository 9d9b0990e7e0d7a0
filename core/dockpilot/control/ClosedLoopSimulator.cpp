#include "dockpilot/control/ClosedLoopSimulator.hpp"

#include <cmath>
#include <stdexcept>

namespace dockpilot {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Converged:
      return "converged";
    case RunStatus::NotConverged:
      return "not_converged";
    case RunStatus::Jackknife:
      return "jackknife";
    case RunStatus::Diverged:
      return "diverged";
    case RunStatus::Timeout:
      return "timeout";
  }
  return "unknown";
}

ClosedLoopSimulator::ClosedLoopSimulator(const VehicleParams& vehicle,
                                         const SimulationOptions& options)
    : vehicle_(vehicle), options_(options) {
  if (!std::isfinite(options.speed) || options.speed == 0.0) {
    throw std::invalid_argument("ClosedLoopSimulator: speed must be finite and != 0");
  }
  if (!(options.plant.dt > 0.0)) throw std::invalid_argument("ClosedLoopSimulator: dt must be > 0");
  if (!(options.max_time > 0.0)) {
    throw std::invalid_argument("ClosedLoopSimulator: max_time must be > 0");
  }
}

SimulationResult ClosedLoopSimulator::run(PathFollowingController& controller,
                                          const ReferencePath& path, const TruckAxleState& initial,
                                          double initial_steering) const {
  const bool reverse = options_.speed < 0.0;
  if (reverse != (controller.direction() == Direction::Reverse)) {
    throw std::invalid_argument(
        "ClosedLoopSimulator::run: speed sign does not match the "
        "controller's direction");
  }
  const double dt = options_.plant.dt;
  PlantModel plant(vehicle_, options_.plant, initial, initial_steering, options_.speed);
  controller.reset(path, initial_steering, options_.start_s);
  MetricsRecorder rec(options_.metrics);
  SimulationResult res;
  const auto n_max = static_cast<long>(std::ceil(options_.max_time / dt - 1e-9));
  if (options_.record_trajectory) {
    res.trajectory.reserve(
        static_cast<std::size_t>(n_max / std::max(options_.record_every, 1) + 2));
  }

  const double end_s = options_.stop_s ? std::min(*options_.stop_s, path.length()) : path.length();
  RunStatus status = options_.stop_at_path_end ? RunStatus::Timeout : RunStatus::NotConverged;
  bool normal_end = !options_.stop_at_path_end;
  double prev_cmd = controller.previous_command();
  PathProjection last_true{};
  std::optional<double> true_s = options_.start_s;
  for (long k = 0; k < n_max; ++k) {
    const double t = k * dt;
    ControlInput in{plant.measured(), plant.steering(), plant.speed(), dt};
    const ControlOutput out = controller.update(in);

    // Metrics on the true state (the controller only sees the measured one).
    const TruckAxleState& x = plant.truth();
    Point2 g{x.x, x.y};
    if (reverse) {
      const TrailerAxleState tr = to_trailer_axle(x, vehicle_);
      g = {tr.x, tr.y};
    }
    last_true = true_s ? path.project(g.x, g.y, *true_s, PathFollowingController::kProjectionWindow,
                                      PathFollowingController::kProjectionBackWindow)
                       : path.project_global(g.x, g.y);
    true_s = last_true.s;
    const double gamma = hitch_angle(x.beta, x.delta);
    rec.add(t, dt, last_true.lateral_error, gamma, out.steering, (out.steering - prev_cmd) / dt);
    prev_cmd = out.steering;
    if (options_.record_trajectory && k % std::max(options_.record_every, 1) == 0) {
      res.trajectory.push_back({t, x, out.steering, plant.steering(), plant.speed(),
                                last_true.lateral_error, last_true.s, gamma, out.gamma_ref, out.q,
                                out.lookahead});
    }
    if (std::abs(gamma) > vehicle_.gamma_max) {
      status = RunStatus::Jackknife;
      break;
    }
    if (std::abs(last_true.lateral_error) > options_.max_lateral_error) {
      status = RunStatus::Diverged;
      break;
    }
    if (options_.stop_at_path_end && last_true.s >= end_s) {
      normal_end = true;
      break;
    }
    PlantCommand cmd;
    cmd.steering = out.steering;
    cmd.speed = options_.speed;
    plant.step(cmd);
  }

  res.final_state = plant.truth();
  const ReferenceAttitude ref = reference_attitude(
      last_true.foot, reverse ? Direction::Reverse : Direction::Forward, vehicle_);
  res.metrics = rec.finish(wrap_angle(res.final_state.beta - ref.beta),
                           wrap_angle(res.final_state.delta - ref.delta));
  if (status != RunStatus::Jackknife && status != RunStatus::Diverged && normal_end) {
    status = res.metrics.converged ? RunStatus::Converged : RunStatus::NotConverged;
  }
  if (status == RunStatus::Jackknife || status == RunStatus::Diverged) {
    res.metrics.converged = false;
    res.metrics.t_converge = -1.0;
  }
  res.status = status;
  return res;
}

}  // namespace dockpilot

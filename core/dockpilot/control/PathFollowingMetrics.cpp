#include "dockpilot/control/PathFollowingMetrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dockpilot/control/HitchLinearization.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {

bool PathFollowingMetrics::parking_success() const {
  const double deg3 = 3.0 * std::numbers::pi / 180.0;
  return ef_lat < 0.10 && ef_beta < deg3 && ef_delta < deg3 && mo_lat < 0.4 && mae_lat < 0.10;
}

ReferenceAttitude reference_attitude(const PathSample& sample, Direction dir,
                                     const VehicleParams& params) {
  ReferenceAttitude r;
  if (dir == Direction::Forward) {
    // Truck axle guided; the trailer trails at the equilibrium hitch of the truck curvature.
    double g = KinematicModel(params).equilibrium_hitch(sample.curvature);
    if (!std::isfinite(g)) g = std::copysign(params.gamma_max, sample.curvature);
    r.beta = sample.heading;
    r.gamma = g;
    r.delta = wrap_angle(sample.heading - g);
  } else {
    // Trailer axle guided backwards: body heading = travel heading - pi, body-frame curvature
    // is the opposite of the travel-frame one.
    const double g = HitchLinearization(params).hitch_for_trailer_curvature(-sample.curvature);
    r.delta = wrap_angle(sample.heading - std::numbers::pi);
    r.gamma = g;
    r.beta = wrap_angle(r.delta + g);
  }
  return r;
}

TruckAxleState state_from_path_error(const ReferencePath& path, double s, Direction dir,
                                     const VehicleParams& params, double beta_err, double delta_err,
                                     double lateral_error) {
  const PathSample q = path.at(s);
  const double body = dir == Direction::Forward ? q.heading : q.heading - std::numbers::pi;
  const double nx = -std::sin(q.heading), ny = std::cos(q.heading);
  const double gx = q.x + lateral_error * nx, gy = q.y + lateral_error * ny;
  const double beta = wrap_angle(body + beta_err), delta = wrap_angle(body + delta_err);
  if (dir == Direction::Forward) return {beta, delta, gx, gy};
  return to_truck_axle(TrailerAxleState{beta, delta, gx, gy}, params);
}

TruckAxleState state_from_attitude_error(const ReferencePath& path, double s, Direction dir,
                                         const VehicleParams& params, double beta_err,
                                         double delta_err, double lateral_error) {
  const PathSample q = path.at(s);
  const ReferenceAttitude r = reference_attitude(q, dir, params);
  const double nx = -std::sin(q.heading), ny = std::cos(q.heading);
  const double gx = q.x + lateral_error * nx, gy = q.y + lateral_error * ny;
  const double beta = wrap_angle(r.beta + beta_err), delta = wrap_angle(r.delta + delta_err);
  if (dir == Direction::Forward) return {beta, delta, gx, gy};
  return to_truck_axle(TrailerAxleState{beta, delta, gx, gy}, params);
}

void MetricsRecorder::add(double t, double dt, double lateral_error, double gamma,
                          double steering_cmd, double steering_rate) {
  t_.push_back(t);
  e_.push_back(lateral_error);
  iae_ += std::abs(lateral_error) * dt;
  duration_ = t + dt;
  max_gamma_ = std::max(max_gamma_, std::abs(gamma));
  max_steer_ = std::max(max_steer_, std::abs(steering_cmd));
  max_rate_ = std::max(max_rate_, std::abs(steering_rate));
}

PathFollowingMetrics MetricsRecorder::finish(double ef_beta, double ef_delta) const {
  PathFollowingMetrics m;
  m.duration = duration_;
  m.iae_lat = iae_;
  m.mae_lat = duration_ > 0.0 ? iae_ / duration_ : 0.0;
  m.ef_beta = std::abs(ef_beta);
  m.ef_delta = std::abs(ef_delta);
  m.max_abs_gamma = max_gamma_;
  m.max_abs_steering = max_steer_;
  m.max_abs_steering_rate = max_rate_;
  if (e_.empty()) return m;
  m.ef_lat = std::abs(e_.back());

  // Converged: the last sample at or above the threshold; convergence starts after it.
  std::size_t last_bad = e_.size();
  for (std::size_t i = e_.size(); i-- > 0;) {
    if (std::abs(e_[i]) >= def_.converge_threshold) {
      last_bad = i;
      break;
    }
  }
  if (last_bad == e_.size()) {
    m.converged = true;
    m.t_converge = t_.front();
  } else if (last_bad + 1 < e_.size()) {
    m.converged = true;
    m.t_converge = t_[last_bad + 1];
  }

  const double t_steady = t_.front() + (1.0 - def_.steady_fraction) * (duration_ - t_.front());
  for (std::size_t i = 0; i < e_.size(); ++i) {
    if (t_[i] >= t_steady) m.ess_lat = std::max(m.ess_lat, std::abs(e_[i]));
  }

  const double e0 = e_.front();
  std::size_t from = 0;
  if (std::abs(e0) > def_.on_path_tolerance) {
    from = e_.size();
    for (std::size_t i = 1; i < e_.size(); ++i) {
      if (e_[i] * e0 <= 0.0) {
        from = i;
        break;
      }
    }
  }
  for (std::size_t i = from; i < e_.size(); ++i) m.mo_lat = std::max(m.mo_lat, std::abs(e_[i]));

  // Rise: the first sign change after |e_lat| first left the on-path band.
  std::size_t left = e_.size();
  for (std::size_t i = 0; i < e_.size(); ++i) {
    if (std::abs(e_[i]) > def_.on_path_tolerance) {
      left = i;
      break;
    }
  }
  for (std::size_t i = left + 1; i < e_.size(); ++i) {
    if (e_[i] * e_[left] <= 0.0) {
      for (std::size_t j = i; j < e_.size(); ++j) {
        m.mo_lat_after_rise = std::max(m.mo_lat_after_rise, std::abs(e_[j]));
      }
      break;
    }
  }
  return m;
}

}  // namespace dockpilot

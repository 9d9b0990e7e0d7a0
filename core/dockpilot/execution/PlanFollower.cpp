#include "dockpilot/execution/PlanFollower.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {

const char* to_string(ExecutionStatus s) {
  switch (s) {
    case ExecutionStatus::Completed:
      return "completed";
    case ExecutionStatus::Jackknife:
      return "jackknife";
    case ExecutionStatus::Diverged:
      return "diverged";
    case ExecutionStatus::Timeout:
      return "timeout";
    case ExecutionStatus::InvalidPlan:
      return "invalid_plan";
    case ExecutionStatus::StoppedForContact:
      return "stopped_predicted_contact";
  }
  return "invalid_plan";
}

namespace {

// Profile lookup along the guidance point's arc length.
struct ProfileTable {
  std::vector<double> g;  // guidance arc per sample
  std::vector<double> v;  // |v| per sample
  std::vector<double> a;  // d(v^2/2)/ds_truck per sample [m/s^2]
  double length = 0.0;
  double s_decel = 0.0;  // remaining guidance distance where the deceleration begins

  explicit ProfileTable(const Maneuver& m) {
    const bool fwd = m.direction == Direction::Forward;
    const auto& s = m.samples;
    double acc = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (i > 0) {
        const double dx =
            fwd ? s[i].x_truck - s[i - 1].x_truck : s[i].x_trailer - s[i - 1].x_trailer;
        const double dy =
            fwd ? s[i].y_truck - s[i - 1].y_truck : s[i].y_trailer - s[i - 1].y_trailer;
        acc += std::hypot(dx, dy);
      }
      g.push_back(acc);
      v.push_back(std::abs(s[i].v));
    }
    length = acc;
    a.assign(s.size(), 0.0);
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      const double ds = s[i + 1].s - s[i].s;
      if (ds > 1e-9) a[i] = (v[i + 1] * v[i + 1] - v[i] * v[i]) / (2.0 * ds);
    }
    double vmax = 0.0;
    for (double x : v) vmax = std::max(vmax, x);
    std::size_t last_cruise = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] >= 0.999 * vmax) last_cruise = i;
    s_decel = length - g[last_cruise];
  }
  void at(double sg, double& vv, double& aa) const {
    if (g.size() < 2) {
      vv = aa = 0.0;
      return;
    }
    auto it = std::upper_bound(g.begin(), g.end(), sg);
    std::size_t i = it == g.begin() ? 0 : static_cast<std::size_t>(it - g.begin()) - 1;
    i = std::min(i, g.size() - 2);
    const double f = g[i + 1] > g[i] ? std::clamp((sg - g[i]) / (g[i + 1] - g[i]), 0.0, 1.0) : 0.0;
    vv = v[i] + f * (v[i + 1] - v[i]);
    aa = a[i];
  }
};

}  // namespace

namespace {
// The guidance point of (5.1): truck rear axle forward, trailer axle in reverse.
Point2 guidance_point(const TruckAxleState& x, const VehicleParams& v, bool forward) {
  if (forward) return {x.x, x.y};
  const TrailerAxleState t = to_trailer_axle(x, v);
  return {t.x, t.y};
}
}  // namespace

struct PlanFollower::Active {
  ReferencePath path;   // what the controller follows (controller_path)
  ReferencePath track;  // the planned states themselves: lateral error and progress
  double track_s = 0.0;  // [m] guidance point's last projection on track
  ProfileTable profile;
  bool forward;
  double target;  // [rad] initial steering of the maneuver, within +-alpha_max
};

PlanFollower::PlanFollower(const VehicleParams& vehicle, const ExecutionParams& params,
                           const Plan& plan)
    : vehicle_(vehicle),
      params_(params),
      plan_(plan),
      fwd_ctrl_(vehicle, params.forward),
      rev_ctrl_(vehicle, params.reverse),
      lc_(params.longitudinal) {
  if (!plan_.solved() || plan_.maneuvers.empty()) {
    finished_ = true;
    status_ = ExecutionStatus::InvalidPlan;
    return;
  }
  last_steering_ = plan_.maneuvers.front().samples.empty()
                       ? 0.0
                       : plan_.maneuvers.front().samples.front().steering;
  maneuver_ = -1;
}

PlanFollower::~PlanFollower() = default;

// Starts maneuver maneuver_ + 1 (skipping degenerate, zero-length ones); false when none is left.
bool PlanFollower::begin_maneuver(const FollowerFeedback&) {
  mo_ = std::max(mo_, overshoot_.value(params_.metrics.on_path_tolerance));
  overshoot_ = {};
  for (++maneuver_; maneuver_ < static_cast<int>(plan_.maneuvers.size()); ++maneuver_) {
    const Maneuver& m = plan_.maneuvers[static_cast<std::size_t>(maneuver_)];
    ReferencePath path, track;
    try {
      track = reference_path(m);
      path = controller_path(m);
    } catch (const std::invalid_argument&) {
      continue;  // a degenerate (zero-length) maneuver: nothing to drive
    }
    const double target =
        std::clamp(m.samples.front().steering, -vehicle_.alpha_max, vehicle_.alpha_max);
    active_ = std::make_unique<Active>(Active{std::move(path), std::move(track), 0.0,
                                              ProfileTable(m),
                                              m.direction == Direction::Forward, target});
    phase_ = DrivePhase::SteeringAtStandstill;
    phase_t_ = 0.0;
    remaining_ = m.length();
    return true;
  }
  maneuver_ = static_cast<int>(plan_.maneuvers.size()) - 1;
  return false;
}

std::vector<TruckAxleState> PlanFollower::predict(const FollowerFeedback& fb, double horizon,
                                                  double dt) const {
  std::vector<TruckAxleState> out;
  if (finished_ || !active_ || phase_ == DrivePhase::SteeringAtStandstill) return out;
  const double v = std::abs(fb.speed) < 1e-3 ? 0.0 : fb.speed;
  if (v == 0.0) return out;
  // Fresh controllers of the same parameters on the active path: the prediction never disturbs
  // the follower's own state.
  ForwardPurePursuit fwd(vehicle_, params_.forward);
  ReversePurePursuitLq rev(vehicle_, params_.reverse);
  PathFollowingController& ctrl = active_->forward ? static_cast<PathFollowingController&>(fwd)
                                                   : static_cast<PathFollowingController&>(rev);
  ctrl.reset(active_->path, fb.steering, std::max(0.0, last_s_));
  const KinematicModel model(vehicle_);
  TruckAxleState x = fb.measured;
  double steer = fb.steering, travelled = 0.0;
  for (double t = 0.0; t < horizon - 1e-9 && travelled < remaining_; t += dt) {
    const ControlOutput c = ctrl.update({x, steer, v, dt});
    steer = c.steering;
    const TruckAxleState next = model.step(x, v, steer, dt);
    travelled += std::hypot(next.x - x.x, next.y - x.y);
    x = next;
    out.push_back(x);
    if (c.past_end) break;
  }
  return out;
}

double PlanFollower::maneuver_time_limit(int k) const {
  if (k < 0 || k >= static_cast<int>(plan_.maneuvers.size())) return params_.maneuver_time_margin;
  const Maneuver& m = plan_.maneuvers[static_cast<std::size_t>(k)];
  const double planned = m.duration() > 0.0 ? m.duration() : m.length() / 0.5;
  return params_.maneuver_time_factor * planned + params_.maneuver_time_margin;
}

FollowerCommand PlanFollower::standstill(const FollowerFeedback&) const {
  FollowerCommand c;
  c.steering = last_steering_;
  c.gear = 0;
  c.phase = phase_;
  c.maneuver = std::max(0, maneuver_);
  c.e_lat = last_e_;
  return c;
}

FollowerCommand PlanFollower::step(const FollowerFeedback& fb, double dt) {
  if (finished_) return standstill(fb);
  // Checks on the state the previous driving command produced.
  if (drove_) {
    drove_ = false;
    if (std::abs(wrap_angle(fb.measured.beta - fb.measured.delta)) > vehicle_.gamma_max) {
      finished_ = true;
      status_ = ExecutionStatus::Jackknife;
      return standstill(fb);
    }
    if (diverged_) {
      finished_ = true;
      status_ = ExecutionStatus::Diverged;
      return standstill(fb);
    }
  }
  if (maneuver_ < 0 && !begin_maneuver(fb)) {
    finished_ = true;
    return standstill(fb);
  }
  for (;;) {
    Active& a = *active_;
    if (phase_ == DrivePhase::SteeringAtStandstill) {
      // 1. Steering at standstill to the maneuver's initial steering angle (6.3.1); the dead
      // time must have passed so the measured angle reflects the command.
      if (phase_t_ < params_.max_steer_time &&
          !(std::abs(fb.steering - a.target) < params_.steer_tolerance &&
            phase_t_ > params_.plant.dead_time)) {
        phase_t_ += dt;
        last_steering_ = a.target;
        FollowerCommand c = standstill(fb);
        c.steering = a.target;
        return c;
      }
      // 2. Driving with the direction's controller and guidance point.
      PathFollowingController& ctrl = a.forward ? static_cast<PathFollowingController&>(fwd_ctrl_)
                                                : static_cast<PathFollowingController&>(rev_ctrl_);
      ctrl.reset(a.path, fb.steering, 0.0);
      lc_.reset();
      phase_ = DrivePhase::Driving;
      phase_t_ = 0.0;
    }
    if (!(phase_t_ < maneuver_time_limit(maneuver_))) {
      finished_ = true;
      status_ = ExecutionStatus::Timeout;
      return standstill(fb);
    }
    PathFollowingController& ctrl = a.forward ? static_cast<PathFollowingController&>(fwd_ctrl_)
                                              : static_cast<PathFollowingController&>(rev_ctrl_);
    ControlInput in;
    in.measured = fb.measured;
    in.steering = fb.steering;
    in.v = fb.speed;
    in.dt = dt;
    const ControlOutput out = ctrl.update(in);
    // Progress and lateral error are measured on the planned states (the checked footprints),
    // which is what the controller's own reference was rolled out into.
    const Point2 g = guidance_point(fb.measured, vehicle_, a.forward);
    const PathProjection on_track = a.track.project(g.x, g.y, a.track_s, 2.0, 1.0);
    a.track_s = on_track.s;
    const double e_lat = on_track.lateral_error;
    double s_rem = a.profile.length - on_track.s;
    if (out.past_end) s_rem = std::min(s_rem, 0.0);
    remaining_ = std::max(0.0, s_rem);
    last_s_ = out.s;
    double v_ref = 0.0, a_ref = 0.0;
    a.profile.at(on_track.s, v_ref, a_ref);
    const auto lo = lc_.update(v_ref, a_ref, std::abs(fb.speed), s_rem, a.profile.s_decel, dt);
    last_e_ = e_lat;
    if (lo.stopped) {
      // Precise stop at the maneuver end: the next maneuver, or the run is complete.
      if (!begin_maneuver(fb)) {
        finished_ = true;
        phase_ = DrivePhase::Braking;
        return standstill(fb);
      }
      continue;
    }
    const double sign = a.forward ? 1.0 : -1.0;
    FollowerCommand c;
    c.steering = out.steering;
    c.gear = a.forward ? 1 : -1;
    c.accel = sign * lo.accel;
    c.v_ref = sign * v_ref;
    c.braking = lo.braking;
    phase_ = lo.braking ? DrivePhase::Braking : DrivePhase::Driving;
    c.phase = phase_;
    c.maneuver = maneuver_;
    c.e_lat = e_lat;
    c.s = on_track.s;
    last_steering_ = out.steering;
    iae_ += std::abs(e_lat) * dt;
    drive_time_ += dt;
    overshoot_.add(e_lat);
    phase_t_ += dt;
    diverged_ = std::abs(e_lat) > params_.max_lateral_error;
    drove_ = true;
    return c;
  }
}

void PlanFollower::Overshoot::add(double e) {
  if (!started) {
    started = true;
    e0 = e;
  }
  max_all = std::max(max_all, std::abs(e));
  crossed = crossed || e * e0 <= 0.0;
  if (crossed) max_after = std::max(max_after, std::abs(e));
}

double PlanFollower::Overshoot::value(double on_path_tolerance) const {
  if (!started) return 0.0;
  return std::abs(e0) <= on_path_tolerance || !crossed ? max_all : max_after;
}

ExecutionMetrics PlanFollower::metrics(const TruckAxleState& st, double duration_s) const {
  ExecutionMetrics mt;
  if (plan_.maneuvers.empty() || plan_.maneuvers.back().samples.empty()) return mt;
  const PlanSample& goal = plan_.maneuvers.back().samples.back();
  constexpr double deg = 180.0 / std::numbers::pi;
  mt.ef_lat_m = std::abs(last_e_);
  if (active_ && maneuver_ + 1 == static_cast<int>(plan_.maneuvers.size())) {
    // From the final pose itself (the truth in simulation), not the last controller update.
    const Point2 g = guidance_point(st, vehicle_, active_->forward);
    const ReferencePath& path = active_->track;
    mt.ef_lat_m = std::abs(path.project(g.x, g.y, path.length(), 1.0, 2.0).lateral_error);
  }
  mt.ef_beta_deg = std::abs(wrap_angle(st.beta - goal.beta)) * deg;
  mt.ef_delta_deg = std::abs(wrap_angle(st.delta - goal.delta)) * deg;
  mt.mo_lat_m = std::max(mo_, overshoot_.value(params_.metrics.on_path_tolerance));
  mt.iae_lat = iae_;
  mt.mae_lat_m = drive_time_ > 0.0 ? iae_ / drive_time_ : 0.0;
  mt.duration_s = duration_s;
  const ParkingSuccessCriteria& c = params_.criteria;
  mt.success = finished_ && status_ == ExecutionStatus::Completed && mt.ef_lat_m < c.ef_lat &&
               mt.ef_beta_deg < c.ef_beta * deg && mt.ef_delta_deg < c.ef_delta * deg &&
               mt.mo_lat_m < c.mo_lat && mt.mae_lat_m < c.mae_lat;
  return mt;
}

}  // namespace dockpilot

namespace dockpilot {

void MetricsAccumulator::add(const ExecutionMetrics& m) {
  mo_lat_m = std::max(mo_lat_m, m.mo_lat_m);
  iae_lat += m.iae_lat;
  if (m.mae_lat_m > 0.0) drive_time_s += m.iae_lat / m.mae_lat_m;
}

ExecutionMetrics MetricsAccumulator::combined(ExecutionMetrics last, bool completed,
                                              const ParkingSuccessCriteria& c) const {
  const double last_drive = last.mae_lat_m > 0.0 ? last.iae_lat / last.mae_lat_m : 0.0;
  last.mo_lat_m = std::max(mo_lat_m, last.mo_lat_m);
  last.iae_lat += iae_lat;
  const double drive = drive_time_s + last_drive;
  last.mae_lat_m = drive > 0.0 ? last.iae_lat / drive : 0.0;
  constexpr double deg = 180.0 / std::numbers::pi;
  last.success = completed && last.ef_lat_m < c.ef_lat && last.ef_beta_deg < c.ef_beta * deg &&
                 last.ef_delta_deg < c.ef_delta * deg && last.mo_lat_m < c.mo_lat &&
                 last.mae_lat_m < c.mae_lat;
  return last;
}

}  // namespace dockpilot

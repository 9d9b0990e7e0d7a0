#include "execution/PlanExecutor.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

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
  }
  return "invalid_plan";
}

PlanExecutor::PlanExecutor(const VehicleParams& vehicle, ExecutionParams params)
    : vehicle_(vehicle), params_(params) {}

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

ExecutionResult PlanExecutor::run(const Plan& plan, const TrailerAxleState& start) const {
  ExecutionResult res;
  if (!plan.solved() || plan.maneuvers.empty()) return res;
  const double dt = params_.plant.dt;
  PlantModel plant(vehicle_, params_.plant, to_truck_axle(start, vehicle_),
                   plan.maneuvers.front().samples.front().steering, 0.0);
  ForwardPurePursuit fwd_ctrl(vehicle_, params_.forward);
  ReversePurePursuitLq rev_ctrl(vehicle_, params_.reverse);
  LongitudinalController lc(params_.longitudinal);
  const int rec_every = std::max(1, static_cast<int>(std::lround(params_.record_every / dt)));

  double iae = 0.0, drive_time = 0.0, mo = 0.0, last_e = 0.0;
  long step = 0;
  auto record = [&](int k, double arc, double e, DrivePhase ph) {
    if (step % rec_every != 0) return;
    DrivenSample d;
    d.sample = make_sample(plant.truth(), vehicle_, arc, std::tan(plant.steering()) / vehicle_.L2);
    d.sample.t = plant.time();
    d.sample.v = plant.speed();
    d.e_lat = e;
    d.maneuver = k;
    d.phase = ph;
    res.driven.push_back(d);
  };

  res.status = ExecutionStatus::Completed;
  for (std::size_t k = 0; k < plan.maneuvers.size() && res.status == ExecutionStatus::Completed;
       ++k) {
    const Maneuver& m = plan.maneuvers[k];
    const bool fwd = m.direction == Direction::Forward;
    ReferencePath path;
    try {
      path = reference_path(m);
    } catch (const std::invalid_argument&) {
      continue;  // a degenerate (zero-length) maneuver: nothing to drive
    }
    const ProfileTable prof(m);
    // 1. Steering at standstill to the maneuver's initial steering angle (6.3.1).
    const double target = m.samples.front().steering;
    for (double t = 0.0; t < params_.max_steer_time; t += dt, ++step) {
      if (std::abs(plant.steering() - target) < params_.steer_tolerance &&
          t > params_.plant.dead_time)
        break;
      PlantCommand c;
      c.steering = target;
      c.use_accel = true;
      c.gear = 0;
      plant.step(c);
      record(static_cast<int>(k), 0.0, last_e, DrivePhase::SteeringAtStandstill);
    }
    // 2. Driving and braking with the direction's controller and guidance point.
    PathFollowingController& ctrl = fwd ? static_cast<PathFollowingController&>(fwd_ctrl)
                                        : static_cast<PathFollowingController&>(rev_ctrl);
    ctrl.reset(path, plant.steering(), 0.0);
    lc.reset();
    double arc = 0.0;
    double t = 0.0;
    bool done = false;
    for (; t < params_.max_maneuver_time; t += dt, ++step) {
      ControlInput in;
      in.measured = plant.measured();
      in.steering = plant.steering();
      in.v = plant.speed();
      in.dt = dt;
      const ControlOutput out = ctrl.update(in);
      double s_rem = prof.length - out.s;
      if (out.past_end) s_rem = std::min(s_rem, 0.0);
      double v_ref = 0.0, a_ref = 0.0;
      prof.at(out.s, v_ref, a_ref);
      const auto lo = lc.update(v_ref, a_ref, std::abs(plant.speed()), s_rem, prof.s_decel, dt);
      last_e = out.lateral_error;
      if (lo.stopped) {
        done = true;
        break;
      }
      PlantCommand c;
      c.steering = out.steering;
      c.use_accel = true;
      c.gear = fwd ? 1 : -1;
      c.accel = (fwd ? 1.0 : -1.0) * lo.accel;
      const TruckAxleState before = plant.truth();
      plant.step(c);
      arc += std::hypot(plant.truth().x - before.x, plant.truth().y - before.y);
      iae += std::abs(out.lateral_error) * dt;
      drive_time += dt;
      mo = std::max(mo, std::abs(out.lateral_error));
      record(static_cast<int>(k), arc, out.lateral_error,
             lo.braking ? DrivePhase::Braking : DrivePhase::Driving);
      const TruckAxleState& st = plant.truth();
      if (std::abs(wrap_angle(st.beta - st.delta)) > vehicle_.gamma_max) {
        res.status = ExecutionStatus::Jackknife;
        break;
      }
      if (std::abs(out.lateral_error) > params_.max_lateral_error) {
        res.status = ExecutionStatus::Diverged;
        break;
      }
    }
    if (!done && res.status == ExecutionStatus::Completed) res.status = ExecutionStatus::Timeout;
  }
  // Final record and metrics.
  step = 0;
  record(static_cast<int>(plan.maneuvers.size()) - 1, 0.0, last_e, DrivePhase::Braking);
  const PlanSample& goal = plan.maneuvers.back().samples.back();
  const TruckAxleState& st = plant.truth();
  ExecutionMetrics& mt = res.metrics;
  constexpr double deg = 180.0 / std::numbers::pi;
  mt.ef_lat_m = std::abs(last_e);
  mt.ef_beta_deg = std::abs(wrap_angle(st.beta - goal.beta)) * deg;
  mt.ef_delta_deg = std::abs(wrap_angle(st.delta - goal.delta)) * deg;
  mt.mo_lat_m = mo;
  mt.iae_lat = iae;
  mt.mae_lat_m = drive_time > 0.0 ? iae / drive_time : 0.0;
  mt.duration_s = plant.time();
  const ParkingSuccessCriteria& c = params_.criteria;
  mt.success = res.status == ExecutionStatus::Completed && mt.ef_lat_m < c.ef_lat &&
               mt.ef_beta_deg < c.ef_beta * deg && mt.ef_delta_deg < c.ef_delta * deg &&
               mt.mo_lat_m < c.mo_lat && mt.mae_lat_m < c.mae_lat;
  return res;
}

}  // namespace dockpilot

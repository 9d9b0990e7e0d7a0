#include "dockpilot/trajectory/ClosedLoopRollout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {

const char* to_string(RolloutStatus s) {
  switch (s) {
    case RolloutStatus::Ok:
      return "ok";
    case RolloutStatus::Collision:
      return "collision";
    case RolloutStatus::Jackknife:
      return "jackknife";
    case RolloutStatus::Diverged:
      return "diverged";
    case RolloutStatus::InvalidPlan:
      return "invalid_plan";
  }
  return "invalid_plan";
}

ClosedLoopRollout::ClosedLoopRollout(const VehicleParams& vehicle, ClosedLoopRolloutParams params)
    : vehicle_(vehicle), params_(params) {
  if (!(params_.dt > 0.0) || !(params_.sample_spacing > 0.0) || !(params_.speed_forward > 0.0) ||
      !(params_.speed_reverse < 0.0))
    throw std::invalid_argument(
        "ClosedLoopRollout: dt, sample_spacing and speed_forward must be > 0, speed_reverse < 0");
}

namespace {
Point2 guidance_of(const TruckAxleState& x, const VehicleParams& v, bool fwd) {
  if (fwd) return {x.x, x.y};
  const TrailerAxleState t = to_trailer_axle(x, v);
  return {t.x, t.y};
}
}  // namespace

namespace {
// |v| of a profiled maneuver at truck arc `arc` (linear between samples, clamped at the ends).
double scheduled_speed(const Maneuver& m, double arc) {
  const auto& s = m.samples;
  if (s.empty()) return 0.0;
  auto it = std::upper_bound(s.begin(), s.end(), arc,
                             [](double a, const PlanSample& p) { return a < p.s; });
  if (it == s.begin()) return std::abs(s.front().v);
  if (it == s.end()) return std::abs(s.back().v);
  const PlanSample& b = *it;
  const PlanSample& a = *(it - 1);
  const double f = b.s > a.s ? (arc - a.s) / (b.s - a.s) : 0.0;
  return std::abs(a.v + f * (b.v - a.v));
}
}  // namespace

RolloutResult ClosedLoopRollout::roll_out(const Plan& reference, const TrailerAxleState& actual,
                                          const StateValidityChecker* checker,
                                          const Plan* schedule) const {
  RolloutResult res;
  if (!reference.solved() || reference.maneuvers.empty()) return res;
  if (schedule && schedule->maneuvers.size() != reference.maneuvers.size())
    throw std::invalid_argument("ClosedLoopRollout: the schedule has another maneuver count");
  res.plan = reference;
  res.plan.maneuvers.clear();
  ForwardPurePursuit fwd_ctrl(vehicle_, params_.forward);
  ReversePurePursuitLq rev_ctrl(vehicle_, params_.reverse);
  const KinematicModel model(vehicle_);
  const double dt = params_.dt;
  TruckAxleState x = to_truck_axle(actual, vehicle_);
  auto fail = [&](RolloutStatus s, std::size_t k) {
    res.status = s;
    res.failed_maneuver = static_cast<int>(k);
    res.plan.maneuvers.clear();
    return res;
  };

  for (std::size_t k = 0; k < reference.maneuvers.size(); ++k) {
    const Maneuver& m = reference.maneuvers[k];
    ReferencePath path;
    try {
      path = controller_path(m);
    } catch (const std::invalid_argument&) {
      return fail(RolloutStatus::InvalidPlan, k);
    }
    const bool fwd = m.direction == Direction::Forward;
    PathFollowingController& ctrl = fwd ? static_cast<PathFollowingController&>(fwd_ctrl)
                                        : static_cast<PathFollowingController&>(rev_ctrl);
    const double cruise = fwd ? params_.speed_forward : params_.speed_reverse;
    const Maneuver* sched = schedule ? &schedule->maneuvers[k] : nullptr;
    const double sign = fwd ? 1.0 : -1.0;
    double v = sched ? sign * std::max(params_.min_scheduled_speed, scheduled_speed(*sched, 0.0))
                     : cruise;
    if (k == 0) {
      const PlanSample& p0 = m.samples.front();
      const Point2 g = guidance_of(x, vehicle_, fwd);
      res.start_offset = fwd ? std::hypot(g.x - p0.x_truck, g.y - p0.y_truck)
                             : std::hypot(g.x - p0.x_trailer, g.y - p0.y_trailer);
    }
    // 6.3.1: the truck steers at standstill to the controller's first (angle-saturated)
    // command before it moves.
    ctrl.reset(path, 0.0);
    const ControlOutput first = ctrl.update({x, 0.0, v, dt});
    double steer = std::isfinite(first.desired)
                       ? std::clamp(first.desired, -vehicle_.alpha_max, vehicle_.alpha_max)
                       : first.steering;
    ctrl.reset(path, steer);

    Maneuver out;
    out.direction = m.direction;
    out.reference = m.samples;
    double arc = 0.0, recorded_at = 0.0;
    auto record = [&](double steering) {
      out.samples.push_back(make_sample(x, vehicle_, arc, std::tan(steering) / vehicle_.L2));
      out.samples.back().steering = steering;
      recorded_at = arc;
    };
    auto swept_ok = [&]() {
      if (!checker || out.samples.size() < 2) return true;
      ++res.collision_checks;
      const PlanSample& a = out.samples[out.samples.size() - 2];
      const PlanSample& b = out.samples.back();
      return checker->is_motion_valid(a.truck_state(), 0.0, b.truck_state(), 0.0);
    };
    record(steer);
    if (checker) {
      ++res.collision_checks;
      if (!checker->is_valid(x)) return fail(RolloutStatus::Collision, k);
    }
    const double max_travel = params_.max_length_factor * path.length() + 10.0;
    double guidance_speed = std::abs(v);  // [m/s] of the guidance point, from the last step
    for (;;) {
      double step = dt;
      if (sched) {
        v = sign * std::max(params_.min_scheduled_speed, scheduled_speed(*sched, arc));
        // The same travel per step as at cruise speed: the controllers' geometry is sampled
        // per metre, and a slow maneuver would otherwise cost steps in proportion.
        step = std::clamp(std::abs(cruise) * dt / std::abs(v), dt, params_.max_scheduled_dt);
      }
      const ControlOutput c = ctrl.update({x, steer, v, step});
      res.max_lateral = std::max(res.max_lateral, std::abs(c.lateral_error));
      if (std::abs(c.lateral_error) > params_.max_lateral_error || arc > max_travel)
        return fail(RolloutStatus::Diverged, k);
      const double remaining = path.length() - c.s;
      if (c.past_end || remaining <= 1e-4) break;
      steer = c.steering;
      // The last step is shortened so that the maneuver ends where the guidance point's
      // projection reaches the reference's end (the follower stops there too).
      const double h = remaining < guidance_speed * step
                           ? std::max(step * remaining / (guidance_speed * step), 1e-4)
                           : step;
      const Point2 g0 = guidance_of(x, vehicle_, fwd);
      const TruckAxleState before = x;
      x = model.step(x, v, steer, h);
      const Point2 g1 = guidance_of(x, vehicle_, fwd);
      guidance_speed = std::max(0.05, std::hypot(g1.x - g0.x, g1.y - g0.y) / h);
      arc += std::hypot(x.x - before.x, x.y - before.y);
      if (std::abs(hitch_angle(x.beta, x.delta)) > vehicle_.gamma_max)
        return fail(RolloutStatus::Jackknife, k);
      if (arc - recorded_at >= params_.sample_spacing) {
        record(steer);
        if (!swept_ok()) return fail(RolloutStatus::Collision, k);
      }
      if (h < step) break;
    }
    if (arc > recorded_at + 1e-9 || out.samples.size() < 2) {
      record(steer);
      if (!swept_ok()) return fail(RolloutStatus::Collision, k);
    }
    if (out.samples.size() < 2) return fail(RolloutStatus::InvalidPlan, k);
    {
      const PlanSample& e = m.samples.back();
      const Point2 g = guidance_of(x, vehicle_, fwd);
      res.maneuver_end_distance.push_back(fwd ? std::hypot(g.x - e.x_truck, g.y - e.y_truck)
                                              : std::hypot(g.x - e.x_trailer, g.y - e.y_trailer));
    }
    res.plan.maneuvers.push_back(std::move(out));
  }
  const PlanSample& want = reference.maneuvers.back().samples.back();
  const PlanSample& got = res.plan.maneuvers.back().samples.back();
  const bool fwd_end = reference.maneuvers.back().direction == Direction::Forward;
  res.end_distance =
      fwd_end ? std::hypot(got.x_truck - want.x_truck, got.y_truck - want.y_truck)
              : std::hypot(got.x_trailer - want.x_trailer, got.y_trailer - want.y_trailer);
  res.end_beta = std::abs(wrap_angle(got.beta - want.beta));
  res.end_delta = std::abs(wrap_angle(got.delta - want.delta));
  res.status = RolloutStatus::Ok;
  return res;
}

}  // namespace dockpilot

#include "dockpilot/planning/PlanPostProcessor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace dockpilot {

SpeedLimits PlanPostProcessor::default_limits() {
  SpeedLimits l;
  l.steering_rate_fraction = 0.4;
  return l;
}

PostProcessed PlanPostProcessor::process(const Plan& raw, const StateValidityChecker& chk,
                                         const TrailerAxleState& vehicle_pose) const {
  if (mode_ == ConnectionMode::Merging) return process_merging(raw, chk, vehicle_pose);
  PostProcessed out;
  out.plan = raw;
  if (!raw.solved()) {
    out.why = std::string("not solved: ") + to_string(raw.status);
    return out;
  }
  const ClosedLoopRollout rollout(raw.vehicle, rollout_);
  SmoothingResult smoothed = BetaSplineSmoother(raw.vehicle).smooth(raw, &chk);
  out.smoothing = smoothed.status;
  auto accept = [&](const RolloutResult& r) {
    return r.status == RolloutStatus::Ok && r.end_distance <= acceptance_.end_distance &&
           r.end_beta <= acceptance_.end_angle && r.end_delta <= acceptance_.end_angle;
  };
  // The smoothed reference first (the controllers follow a G2 path closer); the planner's own
  // when its rollout fails or ends off the slot.
  RolloutResult r;
  const Plan* reference = &smoothed.plan;
  if (smoothed.status != SmoothingStatus::Rejected)
    r = rollout.roll_out(smoothed.plan, vehicle_pose, &chk);
  if (!accept(r)) {
    RolloutResult alt = rollout.roll_out(raw, vehicle_pose, &chk);
    if (accept(alt) || r.status != RolloutStatus::Ok || alt.status == RolloutStatus::Ok) {
      r = std::move(alt);
      reference = &raw;
      out.smoothing = SmoothingStatus::Rejected;
    }
  }
  // Cruise speeds of the schedule the kept rollout was simulated at (none: the first one).
  std::vector<double> cruise;
  auto profile = [&](Plan& p) {
    if (cruise.empty())
      apply_speed_profile(p, limits_);
    else
      apply_speed_profile(p, limits_, cruise);
  };
  for (int pass = 0; pass < acceptance_.scheduled_passes && accept(r); ++pass) {
    Plan schedule = r.plan;
    profile(schedule);
    RolloutResult again = rollout.roll_out(*reference, vehicle_pose, &chk, &schedule);
    if (!accept(again)) break;
    r = std::move(again);
    cruise.clear();
    for (const Maneuver& m : schedule.maneuvers) {
      double vmax = 0.0;
      for (const PlanSample& p : m.samples) vmax = std::max(vmax, std::abs(p.v));
      cruise.push_back(vmax);
    }
  }
  Plan rolled = std::move(r.plan);
  out.rollout = std::move(r);
  const RolloutResult& ro = out.rollout;
  const bool moved = ro.start_offset > 0.0;
  switch (ro.status) {
    case RolloutStatus::Ok:
      out.connection = moved ? ConnectionStatus::Connected : ConnectionStatus::NotNeeded;
      break;
    case RolloutStatus::Collision:
      out.connection = ConnectionStatus::Collision;
      break;
    case RolloutStatus::Jackknife:
      out.connection = ConnectionStatus::Jackknife;
      break;
    case RolloutStatus::Diverged:
      out.connection = ConnectionStatus::NotConverged;
      break;
    case RolloutStatus::InvalidPlan:
      out.connection = ConnectionStatus::InvalidPlan;
      break;
  }
  if (!accept(ro)) {
    char buf[200];
    if (ro.status != RolloutStatus::Ok)
      std::snprintf(buf, sizeof buf,
                    "the closed-loop rollout from the vehicle's pose %s in maneuver %d",
                    ro.status == RolloutStatus::Collision   ? "collides"
                    : ro.status == RolloutStatus::Jackknife ? "jackknifes"
                    : ro.status == RolloutStatus::Diverged  ? "diverges"
                                                            : "has no valid maneuver",
                    ro.failed_maneuver + 1);
    else
      std::snprintf(buf, sizeof buf,
                    "the closed-loop rollout ends %.3f m / %.2f deg / %.2f deg (position, truck, "
                    "trailer yaw) off the planned end",
                    ro.end_distance, ro.end_beta * 180 / 3.14159265358979,
                    ro.end_delta * 180 / 3.14159265358979);
    out.why = buf;
    return out;
  }
  out.plan = std::move(rolled);
  profile(out.plan);
  out.drivable = true;
  return out;
}

PostProcessed PlanPostProcessor::process_merging(const Plan& raw, const StateValidityChecker& chk,
                                                 const TrailerAxleState& vehicle_pose) const {
  PostProcessed out;
  if (!raw.solved()) {
    out.plan = raw;
    out.why = std::string("not solved: ") + to_string(raw.status);
    return out;
  }
  ConnectionResult c = ClosedLoopConnection(raw.vehicle).connect(raw, vehicle_pose, &chk);
  out.connection = c.status;
  if (c.status == ConnectionStatus::Connected)
    out.connection_length = c.plan.maneuvers.front().samples[c.simulated_samples - 1].s;
  out.drivable = c.status == ConnectionStatus::NotNeeded ||
                 c.status == ConnectionStatus::Connected ||
                 c.status == ConnectionStatus::NotConverged;
  const ClosedLoopConnection junction(raw.vehicle);
  auto junctions_and_smoothing = [&](Plan p, int& connected) {
    connected = 0;
    for (std::size_t k = 1; k < p.maneuvers.size(); ++k) {
      const PlanSample& end = p.maneuvers[k - 1].samples.back();
      ConnectionResult j = junction.connect(p, end.trailer_state(), &chk, k);
      if (j.status != ConnectionStatus::Connected) continue;
      ++connected;
      p = std::move(j.plan);
    }
    return BetaSplineSmoother(raw.vehicle).smooth(p, &chk);
  };
  SmoothingResult r = junctions_and_smoothing(c.plan, out.junctions_connected);
  if (c.status == ConnectionStatus::Connected && r.status == SmoothingStatus::Rejected) {
    // The simulated connection keeps the controller's rate-limited steering sample by sample;
    // unsmoothed, its curvature steps cap the profile at a crawl. A plan without it that does
    // smooth is driven instead, and the start error is left to the controller.
    int connected = 0;
    SmoothingResult alt = junctions_and_smoothing(raw, connected);
    if (alt.status != SmoothingStatus::Rejected) {
      r = std::move(alt);
      out.junctions_connected = connected;
      out.connection_dropped = true;
      out.connection_length = 0.0;
    }
  }
  out.smoothing = r.status;
  out.plan = std::move(r.plan);  // the checked plan when rejected
  apply_speed_profile(out.plan, limits_);
  return out;
}

}  // namespace dockpilot

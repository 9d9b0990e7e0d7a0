#include "planning/PlanPostProcessor.hpp"

#include <utility>

namespace dockpilot {

SpeedLimits PlanPostProcessor::default_limits() {
  SpeedLimits l;
  l.steering_rate_fraction = 0.4;
  return l;
}

PostProcessed PlanPostProcessor::process(const Plan& raw, const StateValidityChecker& chk,
                                         const TrailerAxleState& vehicle_pose) const {
  PostProcessed out;
  if (!raw.solved()) {
    out.plan = raw;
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

#include "io/PlanningPipeline.hpp"

#include <stdexcept>

#include "io/SelectorJson.hpp"
#include "planning/CascadePlanner.hpp"
#include "planning/IamPlanner.hpp"

namespace dockpilot::io {

bool is_planner_name(const std::string& name) {
  return name == "iam" || name == "cascade" || name == "clrrt";
}

PlannerInstance make_planner(const std::string& name, const VehicleParams& vehicle,
                             const PlannerOptions& options) {
  PlannerInstance out;
  auto clrrt = [&] {
    auto p = std::make_unique<ClRrtPathPlanner>();
    p->set_record_tree(options.record_tree);
    out.clrrt = p.get();
    return p;
  };
  if (name == "iam") {
    out.planner = std::make_unique<IamPlanner>(vehicle);
  } else if (name == "clrrt") {
    out.planner = clrrt();
  } else if (name == "cascade") {
    const SelectorModel m =
        options.selector ? *options.selector : load_selector_file(default_selector_path());
    out.planner = std::make_unique<CascadePlanner>(AlgorithmSelector(m),
                                                   std::make_unique<IamPlanner>(vehicle), clrrt());
  } else {
    throw std::invalid_argument("unknown planner '" + name + "' (expected iam, cascade or clrrt)");
  }
  return out;
}

SpeedLimits post_process_speed_limits() {
  SpeedLimits l;
  l.steering_rate_fraction = 0.4;
  return l;
}

PostProcessed post_process(const Plan& raw, const StateValidityChecker& chk,
                           const TrailerAxleState& vehicle_pose) {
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
  apply_speed_profile(out.plan, post_process_speed_limits());
  return out;
}

}  // namespace dockpilot::io

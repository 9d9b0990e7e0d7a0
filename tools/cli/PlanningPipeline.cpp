#include "PlanningPipeline.hpp"

#include <cmath>
#include <stdexcept>

#include "io/SelectorJson.hpp"
#include "planning/CascadePlanner.hpp"
#include "planning/ClRrtPathPlanner.hpp"
#include "planning/IamPlanner.hpp"
#include "trajectory/SpeedProfile.hpp"

namespace dockpilot::cli {

std::uint64_t parse_seed_option(const std::string& v) {
  if (v.empty() || v.size() > 19 || v.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("--seed: must be a non-negative integer");
  return std::stoull(v);
}

double parse_budget_ms_option(const std::string& v) {
  double budget = 0.0;
  try {
    std::size_t used = 0;
    budget = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
  } catch (const std::exception&) {
    throw std::invalid_argument("--budget-ms: must be a number, got '" + v + "'");
  }
  if (!(budget > 0) || !std::isfinite(budget))
    throw std::invalid_argument("--budget-ms: must be > 0");
  return budget;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const VehicleParams& vehicle) {
  if (name == "iam") return std::make_unique<IamPlanner>(vehicle);
  if (name == "clrrt") return std::make_unique<ClRrtPathPlanner>();
  if (name == "cascade") {
    const SelectorModel m = io::load_selector_file(io::default_selector_path());
    return std::make_unique<CascadePlanner>(AlgorithmSelector(m),
                                            std::make_unique<IamPlanner>(vehicle),
                                            std::make_unique<ClRrtPathPlanner>());
  }
  throw std::invalid_argument("--planner: unknown planner '" + name +
                              "' (expected iam, cascade or clrrt)");
}

TimedPlan plan_with_budget(Planner& planner, const Scenario& sc, const StateValidityChecker& chk,
                           std::uint64_t seed, double budget_ms) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto deadline = t0 + std::chrono::microseconds(static_cast<long long>(budget_ms * 1000));
  PlanningRequest req(sc, chk);
  req.seed = seed;
  req.should_stop = [deadline] { return clock::now() >= deadline; };
  TimedPlan out;
  out.plan = planner.plan(req);
  out.ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  out.plan.stats.planning_ms = out.ms;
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

TrailerAxleState parse_start_offset_option(const std::string& v, const TrailerAxleState& start,
                                           const VehicleParams& vehicle) {
  double d[3] = {0.0, 0.0, 0.0};
  std::size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = v.find(',', pos);
    const std::string part =
        v.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    try {
      std::size_t used = 0;
      d[i] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(d[i])) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument("--start-offset: expected dx,dy,dyaw (m, m, rad), got '" + v +
                                  "'");
    }
    if ((i < 2) != (end != std::string::npos))
      throw std::invalid_argument("--start-offset: expected three comma-separated numbers, got '" +
                                  v + "'");
    pos = end + 1;
  }
  TruckAxleState t = to_truck_axle(start, vehicle);
  t.x += d[0] * std::cos(t.beta) - d[1] * std::sin(t.beta);
  t.y += d[0] * std::sin(t.beta) + d[1] * std::cos(t.beta);
  t.beta = wrap_angle(t.beta + d[2]);
  t.delta = wrap_angle(t.delta + d[2]);
  return to_trailer_axle(t, vehicle);
}

}  // namespace dockpilot::cli

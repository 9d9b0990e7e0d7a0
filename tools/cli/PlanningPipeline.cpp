#include "PlanningPipeline.hpp"

#include <cmath>
#include <stdexcept>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/SteadyDeadline.hpp"

namespace dockpilot::cli {

std::unique_ptr<Planner> make_planner(const std::string& name, const VehicleParams& vehicle) {
  if (!io::is_planner_name(name))
    throw std::invalid_argument("--planner: unknown planner '" + name +
                                "' (expected iam, cascade or clrrt)");
  return io::make_planner(name, vehicle);
}

bool take_plan_option(ArgCursor& c, PlanOptions& o) {
  if (c.is("--planner"))
    o.planner = c.value();
  else if (c.is("--seed"))
    o.seed = c.unsigned_value();
  else if (c.is("--budget-ms"))
    o.budget_ms = c.positive_value();
  else if (c.is("--search-threads"))
    o.search_threads = c.int_value(1, 2);
  else if (!c.is_option() && o.scenario.empty())
    o.scenario = c.arg();
  else
    return false;
  return true;
}

TimedPlan plan_scenario(const PlanOptions& o, const Scenario& sc, const StateValidityChecker& chk) {
  auto planner = make_planner(o.planner, sc.vehicle);
  return plan_with_budget(*planner, sc, chk, o.seed, o.budget_ms);
}

DrivableTimedPlan plan_drivable(const PlanOptions& o, const Scenario& sc,
                                const StateValidityChecker& chk,
                                const TrailerAxleState& vehicle_pose) {
  if (!io::is_planner_name(o.planner))
    throw std::invalid_argument("--planner: unknown planner '" + o.planner +
                                "' (expected iam, cascade or clrrt)");
  using clock = std::chrono::steady_clock;
  io::PlannerOptions popts;
  popts.search_threads = o.search_threads;
  io::DrivablePlanning planning = io::make_drivable_planning(o.planner, sc.vehicle, popts);
  const auto t0 = clock::now();
  const auto deadline = t0 + std::chrono::microseconds(static_cast<long long>(o.budget_ms * 1000));
  PlanningRequest req(sc, chk);
  req.seed = o.seed;
  req.stop = io::steady_deadline(deadline);
  const TwoLevelCollisionChecker margin(io::with_tracking_margin(sc, io::kTrackingMargin));
  DrivableTimedPlan out;
  out.result = planning.search->search(req, vehicle_pose, &margin);
  out.ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  out.result.raw.stats.planning_ms = out.ms;
  out.result.processed.plan.stats.planning_ms = out.ms;
  return out;
}

TimedPlan plan_with_budget(Planner& planner, const Scenario& sc, const StateValidityChecker& chk,
                           std::uint64_t seed, double budget_ms) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto deadline = t0 + std::chrono::microseconds(static_cast<long long>(budget_ms * 1000));
  PlanningRequest req(sc, chk);
  req.seed = seed;
  req.stop = io::steady_deadline(deadline);
  TimedPlan out;
  out.plan = planner.plan(req);
  out.ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  out.plan.stats.planning_ms = out.ms;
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

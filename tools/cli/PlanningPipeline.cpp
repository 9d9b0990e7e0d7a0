#include "PlanningPipeline.hpp"

#include <cmath>
#include <stdexcept>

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
  if (!io::is_planner_name(name))
    throw std::invalid_argument("--planner: unknown planner '" + name +
                                "' (expected iam, cascade or clrrt)");
  return io::make_planner(name, vehicle).planner;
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

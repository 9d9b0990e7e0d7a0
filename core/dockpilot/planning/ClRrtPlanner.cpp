#include "dockpilot/planning/ClRrtPlanner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "dockpilot/planning/ClRrtSearch.hpp"
#include "dockpilot/planning/EndpointCheck.hpp"

namespace dockpilot {
namespace {

// The outer loop of Table 6.1 over one ClRrtSearch: restarts while nothing is found, stops at
// Sol_max solutions or, once solved, at the shortened budget TS_max / T_max.
ClRrtResult run_search(ClRrtSearch& search, const ClRrtParams& p, const VehicleParams& vp,
                       const StateValidityChecker& checker, const StopCondition& stop,
                       bool record_tree, const ClRrtPlanner::AcceptSolution& accept) {
  ClRrtResult res;
  const TruckAxleState target = search.truck_target();
  const PlanStatus ends = check_endpoints(checker, vp, target, search.slot_root());
  if (ends != PlanStatus::Solved) {
    res.status = ends;
    return res;
  }
  auto& found = search.solutions();
  bool stopped = false;
  for (int tree = 0; tree < p.max_trees && found.empty() && !stopped; ++tree) {
    ++res.stats.trees;
    search.reset_tree();
    search.try_goal(search.base());
    const int solved_budget =
        static_cast<int>(std::ceil(p.solved_budget_fraction * p.iterations_per_tree));
    for (int it = 0; it < p.iterations_per_tree; ++it) {
      if (static_cast<int>(found.size()) >= p.enough_solutions) break;
      if (!found.empty() && it >= solved_budget) break;
      if (stop.stop_requested()) {
        stopped = true;
        break;
      }
      ++res.stats.iterations;
      const int id = search.expand();
      if (id >= 0) search.try_goal(id);
    }
    if (record_tree) res.tree = tree_edges(search);
  }
  res.stats.nodes = search.total_nodes();
  res.stats.solutions = static_cast<int>(found.size());
  res.stats.simulations = search.simulations();
  res.stats.collision_checks = search.collision_checks();
  if (found.empty()) {
    res.status = stopped ? stop.stopped_status() : PlanStatus::NoSolution;
    return res;
  }
  // Cheapest solution first (ties: the first found).
  std::stable_sort(found.begin(), found.end(),
                   [](const ClRrtSearch::Solution& a, const ClRrtSearch::Solution& b) {
                     return a.cost < b.cost;
                   });
  const std::size_t offered =
      accept ? std::min(found.size(), static_cast<std::size_t>(p.max_alternatives) + 1) : 1;
  std::optional<ClRrtResult> best;
  for (std::size_t k = 0; k < offered; ++k) {
    ClRrtSearch::Solution sol = std::move(found[k]);
    res.stats.cost_before_optimization = sol.cost;
    if (p.optimize) sol = search.optimize(std::move(sol), stop);
    res.stats.cost = sol.cost;
    res.stats.shortcuts = search.shortcuts();
    res.stats.simulations = search.simulations();
    res.stats.collision_checks = search.collision_checks();
    res.maneuvers = search.to_maneuvers(sol);
    const TruckAxleState& first = res.maneuvers.front().states.front();
    const Direction d0 = sol.branches.back().dir;
    const Pose2 planned = guidance_pose(first, vp, d0), wanted = guidance_pose(target, vp, d0);
    res.start_error_distance = std::hypot(planned.x - wanted.x, planned.y - wanted.y);
    res.start_error_beta = std::abs(wrap_angle(first.beta - target.beta));
    res.start_error_delta = std::abs(wrap_angle(first.delta - target.delta));
    res.status = PlanStatus::Solved;
    res.solution_rank = static_cast<int>(k);
    if (!accept || accept(res)) return res;
    if (!best) best = res;
    if (stop.stop_requested()) break;
  }
  // The best one's costs with the effort of every solution offered.
  best->accepted = false;
  best->stats.shortcuts = res.stats.shortcuts;
  best->stats.simulations = res.stats.simulations;
  best->stats.collision_checks = res.stats.collision_checks;
  return std::move(*best);
}

}  // namespace

std::optional<ClRrtProblem> make_clrrt_problem(const Scenario& scenario,
                                               const TrailerAxleState& truck,
                                               const std::string& slot_id) {
  for (const ParkingSlot& slot : scenario.slots) {
    if (slot.id != slot_id) continue;
    ClRrtProblem p;
    p.truck_target = truck;
    p.slot_root = {slot.pose.yaw, slot.pose.yaw, slot.pose.x, slot.pose.y};
    p.workspace = scenario.workspace;
    p.grid = scenario.grid ? &*scenario.grid : nullptr;
    return p;
  }
  return std::nullopt;
}

ClRrtProblem make_clrrt_problem(const Scenario& scenario) {
  auto p = make_clrrt_problem(scenario, scenario.initial, scenario.target_slot);
  if (!p)
    throw std::invalid_argument("/target_slot: no slot with id '" + scenario.target_slot + "'");
  return *p;
}

ClRrtPlanner::ClRrtPlanner(const VehicleParams& vehicle, const ClRrtParams& params)
    : vehicle_(vehicle), params_(params) {
  if (params.iterations_per_tree < 1 || params.max_trees < 1 || params.enough_solutions < 1)
    throw std::invalid_argument("ClRrtParams: iteration budget, trees and solutions must be >= 1");
  if (params.max_alternatives < 0)
    throw std::invalid_argument("ClRrtParams: max_alternatives must be >= 0");
  if (!(params.mu_b >= 0.0 && params.mu_b <= 1.0))
    throw std::invalid_argument("ClRrtParams::mu_b: must be in [0, 1]");
  if (!(params.index_cell > 0.0) || !(params.sample_cell > 0.0) || !(params.arc_check_step > 0.0))
    throw std::invalid_argument("ClRrtParams: cell sizes and steps must be > 0");
  if (!(params.root_straight >= 0.0))
    throw std::invalid_argument("ClRrtParams::root_straight: must be >= 0 [m]");
  for (double sigma : {params.sigma_x_forward_mid, params.sigma_y_forward_mid,
                       params.sigma_x_forward_interim, params.sigma_y_forward_interim,
                       params.sigma_interim_min, params.sigma_x_reverse_mid,
                       params.sigma_y_reverse_mid, params.sigma_x_reverse_goal,
                       params.sigma_y_reverse_goal})
    if (!(sigma > 0.0)) throw std::invalid_argument("ClRrtParams: sampling sigmas must be > 0 [m]");
  if (!(params.sigma_x_interim_slope >= 0.0) || !(params.sigma_y_interim_slope >= 0.0))
    throw std::invalid_argument("ClRrtParams: interim sigma slopes must be >= 0 [m/m]");
  if (!(params.max_reverse_driven_hitch > 0.0))
    throw std::invalid_argument("ClRrtParams::max_reverse_driven_hitch: must be > 0 [rad]");
}

ClRrtResult ClRrtPlanner::solve(const ClRrtProblem& problem, const StateValidityChecker& checker,
                                std::uint64_t seed, const StopCondition& stop,
                                bool record_tree, const AcceptSolution& accept) const {
  ClRrtSearch search(vehicle_, params_, problem, checker, seed);
  return run_search(search, params_, vehicle_, checker, stop, record_tree, accept);
}

std::vector<ClRrtTreeEdge> tree_edges(const ClRrtSearch& search) {
  std::vector<ClRrtTreeEdge> out;
  const auto& nodes = search.nodes();
  for (const ClRrtSearch::Node& n : nodes) {
    if (!n.alive || n.branch < 0) continue;
    const ClRrtSearch::Branch& b = search.branches()[static_cast<std::size_t>(n.branch)];
    ClRrtTreeEdge e;
    e.direction = b.dir;
    for (const TruckAxleState& s : b.states) e.truck.push_back({s.x, s.y});
    out.push_back(std::move(e));
  }
  return out;
}

double ClRrtPlanner::cost(const std::vector<ClRrtManeuver>& maneuvers,
                          const TrailerAxleState& truck_target) const {
  if (maneuvers.empty()) return std::numeric_limits<double>::infinity();
  double len = 0.0;
  for (const ClRrtManeuver& m : maneuvers) {
    const double w = m.direction == Direction::Reverse ? 1.0 + params_.k_rev : 1.0;
    for (std::size_t i = 1; i < m.states.size(); ++i)
      len += w * std::hypot(m.states[i].x - m.states[i - 1].x, m.states[i].y - m.states[i - 1].y);
  }
  const TruckAxleState& f = maneuvers.front().states.front();
  return len +
         params_.k_ang * (std::abs(wrap_angle(f.beta - truck_target.beta)) +
                          std::abs(wrap_angle(f.delta - truck_target.delta))) +
         params_.k_c * static_cast<double>(maneuvers.size() - 1);
}

}  // namespace dockpilot

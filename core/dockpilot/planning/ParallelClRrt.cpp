#include "dockpilot/planning/ParallelClRrt.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>
#include <vector>

namespace dockpilot {

ParallelClRrt::ParallelClRrt(const ClRrtPlanner& planner, int trees, int threads)
    : planner_(planner), trees_(trees), threads_(threads) {
  if (trees < 1) throw std::invalid_argument("ParallelClRrt: trees must be >= 1");
  if (threads < 1) throw std::invalid_argument("ParallelClRrt: threads must be >= 1");
}

std::uint64_t ParallelClRrt::tree_seed(std::uint64_t seed, int k) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (static_cast<std::uint64_t>(k) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

ClRrtResult ParallelClRrt::solve(const ClRrtProblem& problem, const StateValidityChecker& checker,
                                 std::uint64_t seed,
                                 const StopCondition& stop) const {
  std::vector<ClRrtResult> results(static_cast<std::size_t>(trees_));
  const int nthreads = std::min(threads_, trees_);
  auto work = [&](int t) {
    for (int k = t; k < trees_; k += nthreads)
      results[static_cast<std::size_t>(k)] =
          planner_.solve(problem, checker, tree_seed(seed, k), stop);
  };
  if (nthreads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(nthreads));
    for (int t = 0; t < nthreads; ++t) pool.emplace_back(work, t);
    for (std::thread& th : pool) th.join();
  }
  int best = -1;
  for (int k = 0; k < trees_; ++k) {
    const ClRrtResult& r = results[static_cast<std::size_t>(k)];
    if (r.solved() &&
        (best < 0 || r.stats.cost < results[static_cast<std::size_t>(best)].stats.cost))
      best = k;
  }
  ClRrtStats sum;
  for (const ClRrtResult& r : results) {
    sum.iterations += r.stats.iterations;
    sum.trees += r.stats.trees;
    sum.nodes += r.stats.nodes;
    sum.simulations += r.stats.simulations;
    sum.solutions += r.stats.solutions;
    sum.collision_checks += r.stats.collision_checks;
  }
  ClRrtResult out;
  if (best >= 0) {
    out = std::move(results[static_cast<std::size_t>(best)]);
  } else {
    // No tree solved: all share the truck target / slot root validity, so tree 0's status is
    // every tree's, except that one stopped tree makes the whole call stopped, and a cancel
    // (the caller's) outranks a spent budget whichever tree saw which.
    out = std::move(results[0]);
    for (const ClRrtResult& r : results) {
      if (r.status == PlanStatus::Cancelled)
        out.status = PlanStatus::Cancelled;
      else if (r.status == PlanStatus::TimeBudgetSpent && out.status != PlanStatus::Cancelled)
        out.status = PlanStatus::TimeBudgetSpent;
    }
  }
  const double cost = out.stats.cost, before = out.stats.cost_before_optimization;
  const int shortcuts = out.stats.shortcuts;
  out.stats = sum;
  out.stats.cost = cost;
  out.stats.cost_before_optimization = before;
  out.stats.shortcuts = shortcuts;
  return out;
}

}  // namespace dockpilot

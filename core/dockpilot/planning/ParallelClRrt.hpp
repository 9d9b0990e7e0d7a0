#pragma once

#include <cstdint>
#include <functional>

#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot {

/// Grows `trees` independent CL-RRT searches with different seeds on up to `threads` threads and
/// keeps the cheapest solution ((4.12), ties to the lowest tree index). Tree k always gets the
/// seed derived from (seed, k), and the pick does not depend on which thread finished first, so
/// the result is the same for any thread count (unless the stop condition fires, which is the
/// caller's clock). The checker must be safe to call from several threads (const, no shared caches).
class ParallelClRrt {
 public:
  ParallelClRrt(const ClRrtPlanner& planner, int trees, int threads);

  /// Statistics are summed over the trees (iterations, nodes, simulations, solutions); cost and
  /// maneuvers are those of the winning tree.
  ClRrtResult solve(const ClRrtProblem& problem, const StateValidityChecker& checker,
                    std::uint64_t seed, const StopCondition& stop = {}) const;

  /// Seed of tree k (splitmix64 of seed and k): well-separated streams for adjacent seeds.
  static std::uint64_t tree_seed(std::uint64_t seed, int k);

  int trees() const { return trees_; }
  int threads() const { return threads_; }

 private:
  const ClRrtPlanner& planner_;
  int trees_;
  int threads_;
};

}  // namespace dockpilot

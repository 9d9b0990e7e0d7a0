#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot {

/// Which OMPL control planner.
enum class OmplPeerKind { Rrt, Kpiece1, Sst };
const char* to_string(OmplPeerKind k);  ///< "ompl_rrt", "ompl_kpiece1", "ompl_sst"

/// Set-up of the OMPL peers, chosen to be fair to them:
/// - the problem is posed like the CL-RRT's, from the slot (easy to leave forward) to the truck's
///   configuration, with the looser (reverse) goal tolerances of Table 6.3 whatever the
///   direction of the last motion;
/// - state (x, y, beta) of the truck rear axle, trailer yaw delta and steering angle alpha, so
///   the steering-rate limit holds as it does for CL-RRT; control (steering rate, gear), the gear
///   choosing +2.78 m/s or -1.39 m/s (5.2);
/// - the model (3.1) (KinematicModel::step) as oc::StatePropagator, the same
///   StateValidityChecker plus the hitch bound as validity checker, checked at every step;
/// - KPIECE1 projects on the truck rear axle (x, y); SST gets selection / pruning radii in the
///   state metric.
struct OmplPeerParams {
  double propagation_step = 0.1;  ///< [s] (0.28 m forward)
  unsigned min_control_steps = 2;
  unsigned max_control_steps = 30;  ///< up to 3 s (8 m forward) per control
  double goal_bias = 0.05;
  /// RRT keeps every propagation step as a tree state, so the goal region is tested every
  /// 0.1 s along a motion (as CL-RRT tests it along its goal runs), not only at its end.
  bool rrt_intermediate_states = true;
  unsigned directed_control_tries = 10;  ///< controls tried per RRT extension (OMPL default 1)
  double projection_cells = 30.0;        ///< KPIECE1 grid: workspace extent / this per axis
  double projection_yaw_cells = 16.0;    ///< KPIECE1 grid: 2 pi / this for the trailer yaw
  double sst_selection_radius = 3.0;
  double sst_pruning_radius = 1.0;
  ClRrtGoalTolerance goal{0.6, 0.30, 0.40};  ///< Table 6.3, reverse (the looser) row
  double k_ang = 10.0;                       ///< (4.12) weights, as ClRrtParams
  double k_c = 5.0;
};

/// Runs one OMPL control planner on a CL-RRT problem until it finds a path or `stop` fires. The
/// result uses CL-RRT's value type: Solved, StartInCollision / GoalInCollision, or
/// stop.stopped_status() when the budget ran out without an exact solution; stats.nodes is the size of the
/// planner's graph. OMPL seeds its generators once per process (ompl::RNG::setSeed), so runs in
/// one process differ and a process is reproducible only as a whole.
ClRrtResult solve_with_ompl(OmplPeerKind kind, const VehicleParams& vehicle,
                            const ClRrtProblem& problem, const StateValidityChecker& checker,
                            const StopCondition& stop,
                            const OmplPeerParams& params = {});

/// Seeds OMPL's process-wide generator; call once, before the first solve_with_ompl.
void seed_ompl(std::uint64_t seed);

/// False in a build configured with DOCKPILOT_WITH_OMPL=OFF (OmplControlPeerStub.cpp): the bench
/// commands then leave the ompl_* rows out of their defaults, and solve_with_ompl throws.
bool ompl_peers_available();
/// True for the names of the OMPL rows ("ompl_rrt", "ompl_kpiece1", "ompl_sst").
inline bool is_ompl_peer(const std::string& planner_name) {
  return planner_name.rfind("ompl_", 0) == 0;
}

}  // namespace dockpilot

#pragma once

#include <cstdint>
#include <vector>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/path/ReferencePath.hpp"

namespace dockpilot::cli {

/// Set-up of the open-loop convergence bound (`dockpilot bench control --only bounds`): how soon
/// ANY steering could bring a reverse start within 0.1 m of the path for good, whatever the
/// controller. The steering rate is piecewise constant (segment [s]) within +-alpha_rate_max, the
/// angle within +-alpha_max, the hitch within +-gamma_max, on the kinematic model (3.1) at
/// constant speed. "For good" is judged at the horizon: the rig must end on the path and at the
/// path's equilibrium (|e_lat| <= 0.03 m, heading error <= 0.01 rad, hitch within 0.03 rad and
/// steering within 0.05 rad of (5.14)), from where holding the equilibrium keeps it there.
struct OpenLoopBoundSetup {
  double speed = -1.0;     ///< [m/s]
  double horizon = 24.0;   ///< [s]
  double dt = 0.05;        ///< [s] integration step
  double segment = 0.25;   ///< [s] steering-rate segment
  double band = 0.1;       ///< [m] the converged band of e_lat
  int restarts = 5;        ///< local searches from perturbations of the best so far
  int iterations = 40000;  ///< candidate sequences per local search
  std::uint32_t seed = 2;  ///< RNG seed (deterministic)
};

struct OpenLoopBoundResult {
  double seed_t_converge = -1.0;  ///< [s] the seed (the cascade's own steering), same judgement
  double t_converge = -1.0;       ///< [s] best found; < 0: no feasible sequence found
};

/// Local search (random perturbations, accept if not worse) over steering-rate sequences, seeded
/// with `seed_steering` (the steering angle [rad] at every segment boundary, e.g. recorded from
/// the cascade), on `path` (guidance point: the trailer axle). An upper bound of the true
/// optimum, so a figure above a target proves nothing by itself; a figure far above it, found
/// from the cascade's own trajectory, says that the target is out of reach of any controller.
OpenLoopBoundResult open_loop_convergence_bound(const VehicleParams& vehicle,
                                                const ReferencePath& path,
                                                const TruckAxleState& start,
                                                const std::vector<double>& seed_steering,
                                                const OpenLoopBoundSetup& setup);

}  // namespace dockpilot::cli

#pragma once

#include <cstdint>
#include <vector>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// The fixed scene of the collision benchmark (bench/bench_collision.cpp and
/// `dockpilot bench collision`): a 100 m x 60 m site at 0.1 m resolution (1000 x 600 cells) with
/// a dock wall, buildings, pallet stacks and one-cell fences in the grid, and 20 static obstacles
/// (cars, parked trucks, pedestrians, bicycles, non-convex generic shapes). Deterministic for a
/// seed (std::mt19937_64 with libstdc++'s distributions); a test fixture, not a scene format.
Scenario collision_benchmark_scene(std::uint64_t seed = 1);

/// n random truck-axle poses whose footprints lie inside the workspace (rejection sampled on
/// the bounds only, so they may hit the grid or obstacles): position uniform, beta uniform in
/// (-pi, pi], hitch angle uniform within +-gamma_max.
std::vector<TruckAxleState> collision_benchmark_poses(const Scenario& scene, std::size_t n,
                                                      std::uint64_t seed = 2);

}  // namespace dockpilot

// Full truck-trailer pose checks (both levels) on the 100 m x 60 m, 0.1 m benchmark site with
// 20 obstacles (core/dockpilot/collision/CollisionBenchmarkScene). Target: >= 2 million pose checks per
// second per core (items_per_second). Single-threaded.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dockpilot/collision/CollisionBenchmarkScene.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

namespace dockpilot {
namespace {

struct Fixture {
  Scenario scene = collision_benchmark_scene();
  TwoLevelCollisionChecker checker{scene};
  std::vector<TruckAxleState> poses = collision_benchmark_poses(scene, 1 << 16);
  std::vector<TruckAxleState> free_poses;
  Fixture() {
    for (const auto& s : poses)
      if (checker.is_valid(s)) free_poses.push_back(s);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void run(benchmark::State& state, const std::vector<TruckAxleState>& poses, int level) {
  const TwoLevelCollisionChecker& c = fixture().checker;
  std::size_t i = 0, valid = 0;
  for (auto _ : state) {
    const TruckAxleState& s = poses[i];
    i = i + 1 == poses.size() ? 0 : i + 1;
    const bool v = level == 0   ? c.is_valid(s)
                   : level == 1 ? !c.level1_collides(s)
                                : !c.level2_collides(s);
    valid += v;
    benchmark::DoNotOptimize(valid);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["free_fraction"] =
      static_cast<double>(valid) /
      static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
}

void BM_FullPoseCheck(benchmark::State& state) {
  run(state, fixture().poses, 0);
}
void BM_FullPoseCheckFreePosesOnly(benchmark::State& state) {
  run(state, fixture().free_poses, 0);
}
void BM_Level1Only(benchmark::State& state) {
  run(state, fixture().poses, 1);
}
void BM_Level2Only(benchmark::State& state) {
  run(state, fixture().poses, 2);
}

void BM_SweptStep50cm(benchmark::State& state) {
  // Motion checks of 0.5 m straight steps from free poses (about 10 sub-poses each).
  const Fixture& f = fixture();
  std::size_t i = 0, valid = 0;
  for (auto _ : state) {
    const TruckAxleState& a = f.free_poses[i];
    i = i + 1 == f.free_poses.size() ? 0 : i + 1;
    TruckAxleState b = a;
    b.x += 0.5 * std::cos(a.beta);
    b.y += 0.5 * std::sin(a.beta);
    valid += f.checker.is_motion_valid(a, 0.0, b, 0.2);
    benchmark::DoNotOptimize(valid);
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_FullPoseCheck);
BENCHMARK(BM_FullPoseCheckFreePosesOnly);
BENCHMARK(BM_Level1Only);
BENCHMARK(BM_Level2Only);
BENCHMARK(BM_SweptStep50cm);

}  // namespace
}  // namespace dockpilot

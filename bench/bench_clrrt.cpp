// CL-RRT throughput (tree nodes per second) and the speed-up of parallel trees on this machine.
//   build/bench/bench_clrrt
// Figures on a shared 2-core machine are noisy; compare runs taken at the same time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <numbers>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"
#include "dockpilot/planning/ParallelClRrt.hpp"

namespace dockpilot {
namespace {

// A docking row (90 m x 50 m yard, slot between two parked trailers), truck 25 m off in the yard
// facing away along the row.
Scenario dock() {
  Scenario s;
  s.workspace = {0.0, 0.0, 90.0, 50.0};
  ParkingSlot slot;
  slot.id = "d1";
  slot.pose = {45.0, 6.0, std::numbers::pi / 2};
  s.slots.push_back(slot);
  s.target_slot = "d1";
  for (double dx : {-4.2, 4.2}) {
    StaticObstacle o;
    o.id = dx < 0 ? "left" : "right";
    o.type = ObstacleType::Truck;
    o.shape = OrientedBox{{45.0 + dx, 11.0, std::numbers::pi / 2}, 16.6, 2.6};
    s.obstacles.push_back(o);
  }
  s.initial = {0.0, 0.0, 20.0, 35.0};
  return s;
}

void BM_ClRrtSolve(benchmark::State& state) {
  const Scenario scene = dock();
  const TwoLevelCollisionChecker checker(scene);
  const ClRrtProblem pb = make_clrrt_problem(scene);
  const ClRrtPlanner planner(scene.vehicle);
  std::uint64_t seed = 1;
  double nodes = 0.0, solved = 0.0, runs = 0.0, sims = 0.0;
  for (auto _ : state) {
    const ClRrtResult r = planner.solve(pb, checker, seed++);
    nodes += r.stats.nodes;
    sims += r.stats.simulations;
    solved += r.solved() ? 1.0 : 0.0;
    runs += 1.0;
    benchmark::DoNotOptimize(r.stats.cost);
  }
  state.counters["nodes_per_s"] = benchmark::Counter(nodes, benchmark::Counter::kIsRate);
  state.counters["simulations_per_s"] = benchmark::Counter(sims, benchmark::Counter::kIsRate);
  state.counters["success"] = solved / runs;
}
BENCHMARK(BM_ClRrtSolve)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The same K trees grown on 1 thread and on 2: the results are identical (ParallelClRrt is
// thread-count independent), so the wall-time ratio is the speed-up.
void BM_ParallelTreesSpeedup(benchmark::State& state) {
  const int trees = static_cast<int>(state.range(0));
  const Scenario scene = dock();
  const TwoLevelCollisionChecker checker(scene);
  const ClRrtProblem pb = make_clrrt_problem(scene);
  const ClRrtPlanner planner(scene.vehicle);
  const ParallelClRrt one(planner, trees, 1), two(planner, trees, 2);
  double t1 = 0.0, t2 = 0.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto a = std::chrono::steady_clock::now();
    const ClRrtResult r1 = one.solve(pb, checker, seed);
    auto b = std::chrono::steady_clock::now();
    const ClRrtResult r2 = two.solve(pb, checker, seed);
    auto c = std::chrono::steady_clock::now();
    ++seed;
    t1 += std::chrono::duration<double>(b - a).count();
    t2 += std::chrono::duration<double>(c - b).count();
    if (r1.stats.cost != r2.stats.cost) state.SkipWithError("thread count changed the result");
  }
  state.counters["speedup_2_threads"] = t1 / t2;
  state.counters["ms_1_thread"] = 1e3 * t1 / static_cast<double>(state.iterations());
  state.counters["ms_2_threads"] = 1e3 * t2 / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ParallelTreesSpeedup)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
}  // namespace dockpilot

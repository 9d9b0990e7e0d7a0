// Cost of one plant-model step and one controller step (the 100 Hz control loop's budget).
// Timings on the shared 2-core build machine are noisy; compare orders of magnitude.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/model/PlantModel.hpp"

namespace dockpilot {
namespace {

void BM_KinematicModelStep(benchmark::State& state) {
  const VehicleParams p;
  const KinematicModel m(p);
  TruckAxleState s{0.2, 0.1, 0.0, 0.0};
  double a = 0.1;
  for (auto _ : state) {
    s = m.step(s, -1.39, a, 0.01);
    a = -a;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_KinematicModelStep);

void BM_PlantModelStepLagged(benchmark::State& state) {
  const VehicleParams p;
  PlantModel plant(p, PlantOptions::lagged(), TruckAxleState{}, 0.0, -1.39);
  PlantCommand cmd;
  cmd.speed = -1.39;
  for (auto _ : state) {
    cmd.steering = std::sin(plant.time()) * 0.2;
    plant.step(cmd);
    benchmark::DoNotOptimize(plant.truth());
  }
}
BENCHMARK(BM_PlantModelStepLagged);

// Replays the states of a recorded closed-loop run (the controller against the kinematic model
// on a figure eight), so the timed loop holds controller updates only and every update sees a
// realistic state with a projection hint that moves as in a real run.
template <class Controller>
void controller_loop(benchmark::State& state, Controller& ctl, const ReferencePath& path, double v,
                     TruckAxleState s) {
  const VehicleParams& p = ctl.vehicle();
  const KinematicModel m(p);
  std::vector<TruckAxleState> states;
  ctl.reset(path, 0.0, 0.0);
  for (int k = 0; k < 20000; ++k) {
    states.push_back(s);
    const ControlOutput out = ctl.update(ControlInput{s, 0.0, v, 0.01});
    if (out.past_end) break;
    s = m.step(s, v, out.steering, 0.01);
  }
  std::size_t k = 0;
  ctl.reset(path, 0.0, 0.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ctl.update(ControlInput{states[k], 0.0, v, 0.01}));
    if (++k == states.size()) {
      k = 0;
      ctl.reset(path, 0.0, 0.0);
    }
  }
  state.counters["states"] = static_cast<double>(states.size());
}

void BM_ForwardPurePursuitStep(benchmark::State& state) {
  const VehicleParams p;
  ForwardPurePursuit ctl(p);  // Table 5.2, with the area term (k_s = 97.5)
  const ReferencePath path = paths::figure_eight(20.0);
  controller_loop(state, ctl, path, 1.39, TruckAxleState{0.3, 0.3, 0.0, -1.0});
}
BENCHMARK(BM_ForwardPurePursuitStep);

void BM_ReversePurePursuitLqStep(benchmark::State& state) {
  const VehicleParams p;
  ReversePurePursuitLqParams g;
  g.gamma_rate_feedforward = 1.0;
  ReversePurePursuitLq ctl(p, g);
  const ReferencePath path = paths::figure_eight(20.0);
  const TruckAxleState s0 = to_truck_axle(TrailerAxleState{3.14, 3.14, 0.0, 0.5}, p);
  controller_loop(state, ctl, path, -1.39, s0);
}
BENCHMARK(BM_ReversePurePursuitLqStep);

}  // namespace
}  // namespace dockpilot

#include "Commands.hpp"

#include <cstdio>

namespace dockpilot::cli {

namespace {
// `dockpilot bench <name> ...`: one benchmark per source file (BenchControl.cpp, ...).
int run_bench(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "control") {
    return run_bench_control(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  if (!args.empty() && args[0] == "collision") {
    return run_bench_collision(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  if (!args.empty() && args[0] == "clrrt") {
    return run_bench_clrrt(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  if (!args.empty() && args[0] == "plan") {
    return run_bench_plan(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  if (!args.empty() && args[0] == "park") {
    return run_bench_park(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::fprintf(stderr,
               "dockpilot bench: unknown benchmark '%s' (available: control, collision, clrrt, "
               "plan, park)\n",
               args.empty() ? "" : args[0].c_str());
  return 2;
}
}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"render", "draw a scenario as SVG (workspace, obstacles, slots, vehicle)", run_render},
      {"render-tree",
       "CL-RRT tree and plan over the scene (Figs. 4.7, 6.1-6.8): render-tree SCENARIO.json --svg "
       "OUT.svg [--seed N] [--budget-ms MS]",
       run_render_tree},
      {"bench",
       "run a benchmark: bench control [--json PATH] [--svg PATH] [--quick]; bench collision "
       "[--json PATH]; bench clrrt; bench plan --json PATH; bench park [--planners LIST] [--cases "
       "A,B] [--runs N] [--shard K/N] [--json PATH] | bench park --merge A.json B.json --json "
       "OUT.json",
       run_bench},
      {"plan", "plan a scenario: plan SCENARIO.json [--planner cascade|iam|clrrt] [--seed N]",
       run_plan},
      {"run", "plan, smooth, profile and drive a scenario on the plant: run SCENARIO.json",
       run_run},
      {"calibrate", "fit the algorithm selector: calibrate selector --out PATH [--seed S]",
       run_calibrate},
      {"generate", "generate parking test cases (docking, construction, maze, standard set)",
       run_generate},
      {"simulate", "closed-loop path-following run from a JSON description", run_simulate},
      {"simulate-online",
       "online CL-RRT parking among moving objects: simulate-online (SCENARIO.json | --generated "
       "SEED:K | --suite N) [--svg OUT.svg] [--json OUT.json]",
       run_simulate_online},
  };
  return table;
}

}  // namespace dockpilot::cli

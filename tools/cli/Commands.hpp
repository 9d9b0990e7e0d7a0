#pragma once

#include <string>
#include <vector>

namespace dockpilot::cli {

/// One subcommand: returns the process exit code. Errors go to stderr and must name the field.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

/// All subcommands, defined in Commands.cpp. Add a line there when adding a subcommand.
const std::vector<Command>& commands();

// Subcommand entry points (one source file each) are declared here.
int run_render(const std::vector<std::string>& args);           // Render.cpp
int run_generate(const std::vector<std::string>& args);         // Generate.cpp
int run_simulate(const std::vector<std::string>& args);         // Simulate.cpp
int run_simulate_online(const std::vector<std::string>& args);  // SimulateOnline.cpp
int run_render_tree(const std::vector<std::string>& args);      // RenderTree.cpp

/// `dockpilot bench control [--json PATH] [--svg PATH] [--quick]` (BenchControl.cpp); args
/// after "control".
int run_bench_control(const std::vector<std::string>& args);
/// `dockpilot bench clrrt [--planners LIST] [--runs N] [--budget-ms MS] [--cases GLOB]
/// [--json PATH]` (BenchPlanPeers.cpp): CL-RRT and OMPL rows over the standard set.
int run_bench_clrrt(const std::vector<std::string>& args);

/// `dockpilot bench collision [--json PATH] [--poses N] [--seconds S]` (BenchCollision.cpp);
/// args after "collision".
int run_bench_collision(const std::vector<std::string>& args);

/// `dockpilot bench park [--planners LIST] [--scenes DIR] [--cases A,B] [--runs N] [--seed S]
/// [--budget-ms MS] [--plant lagged|kinematic] [--shard K/N] [--json PATH] [--markdown PATH]`
/// and `bench park --merge A.json B.json ... --json OUT.json` (BenchPark.cpp): plan,
/// post-process, drive and check every case end to end; args after "park".
int run_bench_park(const std::vector<std::string>& args);

int run_plan(const std::vector<std::string>& args);        // Plan.cpp
int run_run(const std::vector<std::string>& args);         // Run.cpp
int run_bench_plan(const std::vector<std::string>& args);  // BenchPlan.cpp
int run_calibrate(const std::vector<std::string>& args);   // Calibrate.cpp

}  // namespace dockpilot::cli

// dockpilot plan: plans a scenario and writes the plan as JSON (api/schemas/plan.schema.json).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanJson.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {
void plan_usage() {
  std::fprintf(stderr,
               "usage: dockpilot plan SCENARIO.json [--planner cascade|iam|clrrt] [--seed N]\n"
               "                      [--budget-ms MS] [--raw] [--out PATH]\n"
               "  writes the plan as JSON (api/schemas/plan.schema.json) to PATH or stdout.\n"
               "  Default: cascade, smoothed (4.6) and speed-profiled (4.7); --raw skips both.\n"
               "  Exit 0 when solved, 1 when the planner found no plan (the JSON says why).\n");
}
}  // namespace

int run_plan(const std::vector<std::string>& args) {
  std::string scenario, planner = "cascade", out;
  std::uint64_t seed = 1;
  double budget = 2000.0;
  bool raw = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(std::string(what) + ": missing value");
      return args[++i];
    };
    try {
      if (a == "--help" || a == "-h") {
        plan_usage();
        return 0;
      } else if (a == "--planner") {
        planner = value("--planner");
      } else if (a == "--seed") {
        seed = parse_seed_option(value("--seed"));
      } else if (a == "--budget-ms") {
        budget = parse_budget_ms_option(value("--budget-ms"));
      } else if (a == "--raw") {
        raw = true;
      } else if (a == "--out") {
        out = value("--out");
      } else if (!a.empty() && a[0] == '-') {
        throw std::invalid_argument("unknown option '" + a + "'");
      } else if (scenario.empty()) {
        scenario = a;
      } else {
        throw std::invalid_argument("unexpected argument '" + a + "'");
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dockpilot plan: %s\n", e.what());
      plan_usage();
      return 2;
    }
  }
  if (scenario.empty()) {
    std::fprintf(stderr, "dockpilot plan: SCENARIO.json is required\n");
    plan_usage();
    return 2;
  }
  try {
    const Scenario sc = load_scenario_file(scenario);
    auto p = make_planner(planner, sc.vehicle);
    TwoLevelCollisionChecker chk(sc);
    TimedPlan tp = plan_with_budget(*p, sc, chk, seed, budget);
    PostProcessed pp;
    if (raw) {
      pp.plan = tp.plan;
    } else {
      pp = post_process(tp.plan, chk, sc.initial);
    }
    Plan& result = pp.plan;
    result.vehicle = sc.vehicle;
    nlohmann::json j = io::plan_to_json(result);
    if (!raw && result.solved()) {
      j["connection"] = {{"status", to_string(pp.connection)},
                         {"length_m", pp.connection_length},
                         {"junctions_connected", pp.junctions_connected},
                         {"dropped_unsmoothable", pp.connection_dropped}};
      j["smoothing"] = to_string(pp.smoothing);
    }
    const std::string text = j.dump(1) + "\n";
    if (out.empty()) {
      std::cout << text;
    } else {
      const std::string tmp = out + ".tmp";
      {
        std::ofstream f(tmp);
        if (!f) throw std::runtime_error(out + ": cannot write");
        f << text;
        if (!f) throw std::runtime_error(out + ": write failed");
      }
      std::rename(tmp.c_str(), out.c_str());
    }
    return result.solved() && (raw || pp.drivable) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot plan: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

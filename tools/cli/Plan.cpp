// dockpilot plan: plans a scenario and writes the plan as JSON (api/schemas/plan.schema.json).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanJson.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {
void plan_usage() {
  std::fprintf(stderr,
               "usage: dockpilot plan SCENARIO.json [--planner cascade|iam|clrrt] [--seed N]\n"
               "                      [--budget-ms MS] [--search-threads 1|2] [--raw] [--out PATH]\n"
               "  writes the plan as JSON (api/schemas/plan.schema.json) to PATH or stdout.\n"
               "  Default: cascade, smoothed (4.6) and speed-profiled (4.7); --raw skips both.\n"
               "  Exit 0 when solved, 1 when the planner found no plan (the JSON says why).\n");
}
}  // namespace

int run_plan(const std::vector<std::string>& args) {
  PlanOptions opt;
  std::string out;
  bool raw = false;
  const int rc = parse_arguments("plan", plan_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return plan_usage(), false;
      if (take_plan_option(c, opt))
        continue;
      else if (c.is("--raw"))
        raw = true;
      else if (c.is("--out"))
        out = c.value();
      else
        c.reject();
    }
    if (opt.scenario.empty()) throw std::invalid_argument("SCENARIO.json is required");
    return true;
  });
  if (rc >= 0) return rc;
  try {
    const Scenario sc = load_scenario_file(opt.scenario);
    const TwoLevelCollisionChecker chk(sc);
    PostProcessed pp;
    if (raw) {
      pp.plan = plan_scenario(opt, sc, chk).plan;
    } else {
      pp = plan_drivable(opt, sc, chk, sc.initial).result.processed;
      if (!pp.drivable) std::fprintf(stderr, "dockpilot plan: %s\n", pp.why.c_str());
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

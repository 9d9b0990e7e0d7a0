// dockpilot run: plans, smooths, profiles and drives a scenario on the plant model (steering lag
// and dead time on), and writes the run as JSON: the plan, the driven samples (plan sample fields
// plus e_lat and phase) and the metrics of 5.1.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "collision/TwoLevelCollisionChecker.hpp"
#include "execution/PlanExecutor.hpp"
#include "io/PlanJson.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {
void run_usage() {
  std::fprintf(stderr,
               "usage: dockpilot run SCENARIO.json [--planner cascade|iam|clrrt] [--seed N]\n"
               "                     [--budget-ms MS] [--out PATH]\n"
               "  writes {plan, driven, metrics} as JSON to PATH or stdout; exit 0 when the run\n"
               "  met all success criteria of 5.1, 1 otherwise (no plan, or criteria missed).\n");
}
const char* phase_name(DrivePhase p) {
  switch (p) {
    case DrivePhase::SteeringAtStandstill:
      return "steering";
    case DrivePhase::Driving:
      return "driving";
    case DrivePhase::Braking:
      return "braking";
  }
  return "driving";
}
}  // namespace

nlohmann::json execution_to_json(const Plan& plan, const ExecutionResult& r) {
  nlohmann::json driven = nlohmann::json::array();
  for (const auto& d : r.driven) {
    const std::size_t k = static_cast<std::size_t>(std::max(0, d.maneuver));
    while (driven.size() <= k) {
      const bool fwd = k < plan.maneuvers.size() &&
                       plan.maneuvers[driven.size()].direction == Direction::Forward;
      driven.push_back(
          {{"direction", fwd ? "forward" : "reverse"}, {"samples", nlohmann::json::array()}});
    }
    nlohmann::json s = io::sample_to_json(d.sample);
    s["e_lat"] = d.e_lat;
    s["phase"] = phase_name(d.phase);
    driven[k]["samples"].push_back(std::move(s));
  }
  const auto& m = r.metrics;
  return {{"status", to_string(r.status)},
          {"maneuvers", std::move(driven)},
          {"metrics",
           {{"ef_lat_m", m.ef_lat_m},
            {"ef_beta_deg", m.ef_beta_deg},
            {"ef_delta_deg", m.ef_delta_deg},
            {"mo_lat_m", m.mo_lat_m},
            {"mae_lat_m", m.mae_lat_m},
            {"iae_lat", m.iae_lat},
            {"duration_s", m.duration_s},
            {"success", m.success}}}};
}

int run_run(const std::vector<std::string>& args) {
  std::string scenario, planner = "cascade", out;
  std::uint64_t seed = 1;
  double budget = 2000.0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    try {
      auto value = [&](const char* what) -> std::string {
        if (i + 1 >= args.size())
          throw std::invalid_argument(std::string(what) + ": missing value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        run_usage();
        return 0;
      } else if (a == "--planner") {
        planner = value("--planner");
      } else if (a == "--seed") {
        seed = parse_seed_option(value("--seed"));
      } else if (a == "--budget-ms") {
        budget = parse_budget_ms_option(value("--budget-ms"));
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
      std::fprintf(stderr, "dockpilot run: %s\n", e.what());
      run_usage();
      return 2;
    }
  }
  if (scenario.empty()) {
    std::fprintf(stderr, "dockpilot run: SCENARIO.json is required\n");
    run_usage();
    return 2;
  }
  try {
    const Scenario sc = load_scenario_file(scenario);
    auto p = make_planner(planner, sc.vehicle);
    TwoLevelCollisionChecker chk(sc);
    TimedPlan tp = plan_with_budget(*p, sc, chk, seed, budget);
    PostProcessed pp = post_process(tp.plan, chk);
    pp.plan.vehicle = sc.vehicle;
    nlohmann::json j;
    j["plan"] = io::plan_to_json(pp.plan);
    j["smoothing"] = to_string(pp.smoothing);
    bool success = false;
    if (pp.plan.solved()) {
      PlanExecutor ex(sc.vehicle);
      const ExecutionResult r = ex.run(pp.plan, sc.initial);
      j["driven"] = execution_to_json(pp.plan, r);
      j["metrics"] = j["driven"]["metrics"];
      j["driven"].erase("metrics");
      success = r.metrics.success;
    } else {
      j["driven"] = nullptr;
      j["metrics"] = nullptr;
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
    return success ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot run: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

// dockpilot run: plans, smooths, profiles and drives a scenario on the plant model (steering lag
// and dead time on), and writes the run as JSON: the plan, the driven samples (plan sample fields
// plus e_lat and phase) and the metrics of 5.1.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/execution/PlanExecutor.hpp"
#include "io/AtomicFile.hpp"
#include "io/PlanJson.hpp"
#include "io/RunSvg.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {
void run_usage() {
  std::fprintf(
      stderr,
      "usage: dockpilot run SCENARIO.json [--planner cascade|iam|clrrt] [--seed N]\n"
      "                     [--budget-ms MS] [--search-threads 1|2]\n"
      "                     [--start-offset DX,DY,DYAW] [--out PATH]\n"
      "                     [--svg PATH]\n"
      "  Plans from the scenario's start; the truck is driven from that start displaced\n"
      "  by --start-offset (metres in the truck frame at the rear axle, x forward, y left;\n"
      "  radians about it), reached through the closed-loop steering connection (4.5).\n"
      "  Writes {plan, connection, smoothing, driven, metrics} as JSON to PATH or stdout\n"
      "  and with --svg the picture of Figure 6.26; exit 0 when the run met all success\n"
      "  criteria of 5.1, 1 otherwise (no plan, no safe connection, criteria missed).\n");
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
          {"stop_reason",
           r.stop_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.stop_reason)},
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
  PlanOptions opt;
  std::string out, svg_path, offset;
  const int rc = parse_arguments("run", run_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return run_usage(), false;
      if (take_plan_option(c, opt))
        continue;
      else if (c.is("--out"))
        out = c.value();
      else if (c.is("--svg"))
        svg_path = c.value();
      else if (c.is("--start-offset"))
        offset = c.value();
      else
        c.reject();
    }
    if (opt.scenario.empty()) throw std::invalid_argument("SCENARIO.json is required");
    return true;
  });
  if (rc >= 0) return rc;
  try {
    const Scenario sc = load_scenario_file(opt.scenario);
    const TrailerAxleState actual =
        offset.empty() ? sc.initial : parse_start_offset_option(offset, sc.initial, sc.vehicle);
    const TwoLevelCollisionChecker chk(sc);
    DrivableTimedPlan dp = plan_drivable(opt, sc, chk, actual);
    PostProcessed& pp = dp.result.processed;
    pp.plan.vehicle = sc.vehicle;
    nlohmann::json j;
    j["plan"] = io::plan_to_json(pp.plan);
    j["connection"] = {{"status", to_string(pp.connection)},
                       {"length_m", pp.connection_length},
                       {"junctions_connected", pp.junctions_connected},
                       {"dropped_unsmoothable", pp.connection_dropped},
                       {"start",
                        {{"beta", actual.beta},
                         {"delta", actual.delta},
                         {"x_trailer", actual.x},
                         {"y_trailer", actual.y}}}};
    j["smoothing"] = to_string(pp.smoothing);
    j["search"] = {{"attempts", dp.result.attempts},
                   {"accepted_seed", dp.result.accepted_seed},
                   {"failures", dp.result.failures},
                   {"ms", dp.ms}};
    j["drivable"] = pp.drivable;
    j["not_drivable_because"] = pp.drivable ? nlohmann::json(nullptr) : nlohmann::json(pp.why);
    j["rollout"] = {{"status", to_string(pp.rollout.status)},
                    {"start_offset_m", pp.rollout.start_offset},
                    {"end_distance_m", pp.rollout.end_distance},
                    {"end_beta_rad", pp.rollout.end_beta},
                    {"end_delta_rad", pp.rollout.end_delta},
                    {"max_lateral_m", pp.rollout.max_lateral},
                    {"maneuver_end_distance_m", pp.rollout.maneuver_end_distance}};
    bool success = false;
    ExecutionResult r;
    if (pp.plan.solved() && pp.drivable) {
      PlanExecutor ex(sc.vehicle);
      r = ex.run(pp.plan, actual, &chk);
      j["driven"] = execution_to_json(pp.plan, r);
      j["metrics"] = j["driven"]["metrics"];
      j["driven"].erase("metrics");
      success = r.metrics.success;
    } else {
      j["driven"] = nullptr;
      j["metrics"] = nullptr;
    }
    if (!pp.drivable && pp.plan.solved())
      std::fprintf(stderr, "dockpilot run: not driven: %s\n", pp.why.c_str());
    const std::string text = j.dump(1) + "\n";
    std::vector<std::pair<std::string, std::string>> files;
    if (!out.empty()) files.emplace_back(out, text);
    if (!svg_path.empty())
      files.emplace_back(svg_path, io::run_svg(sc, pp.plan, r, pp.connection_length));
    if (out.empty()) std::cout << text;
    io::write_files_atomically(files);
    return success ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot run: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

// dockpilot bench plan: planners over the standard scenario set; prints a table and writes
// api/schemas/bench_plan.schema.json. Timing figures are wall-clock on whatever machine runs it.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "collision/TwoLevelCollisionChecker.hpp"
#include "execution/PlanExecutor.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {

void bench_usage() {
  std::fprintf(stderr,
               "usage: dockpilot bench plan --json PATH [--planners iam,cascade,clrrt] [--runs N]\n"
               "                            [--scenes DIR] [--budget-ms MS] [--no-execute]\n"
               "  DIR defaults to tests/data/scenarios/standard. Solved IAM plans are smoothed,\n"
               "  profiled and executed on the lagged plant (run 0 of each case).\n");
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// The thesis's field-test figures (6.4), the target of the issue: ef_lat <= 0.06 m,
// MAE_lat <= 0.08 m, MO_lat <= 0.35 m, ef_beta and ef_delta <= 1.8 deg, run completed.
bool meets_field_figures(const ExecutionResult& r) {
  const ExecutionMetrics& m = r.metrics;
  return r.status == ExecutionStatus::Completed && m.ef_lat_m <= 0.06 && m.mae_lat_m <= 0.08 &&
         m.mo_lat_m <= 0.35 && m.ef_beta_deg <= 1.8 && m.ef_delta_deg <= 1.8;
}

nlohmann::json dist(const std::vector<double>& v) {
  return {{"p50", quantile(v, 0.5)},
          {"p95", quantile(v, 0.95)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

}  // namespace

int run_bench_plan(const std::vector<std::string>& args) {
  std::string json_path, scenes = "tests/data/scenarios/standard";
  std::vector<std::string> planners = {"iam", "cascade"};
  int runs = 1;
  double budget = 2000.0;
  bool execute = true;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + ": missing value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        bench_usage();
        return 0;
      } else if (a == "--json") {
        json_path = value();
      } else if (a == "--scenes") {
        scenes = value();
      } else if (a == "--planners") {
        planners.clear();
        std::stringstream ss(value());
        std::string p;
        while (std::getline(ss, p, ','))
          if (!p.empty()) planners.push_back(p);
        if (planners.empty()) throw std::invalid_argument("--planners: empty list");
      } else if (a == "--runs") {
        runs = std::stoi(value());
        if (runs < 1) throw std::invalid_argument("--runs: must be >= 1");
      } else if (a == "--budget-ms") {
        budget = parse_budget_ms_option(value());
      } else if (a == "--no-execute") {
        execute = false;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
    if (json_path.empty()) throw std::invalid_argument("--json PATH is required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot bench plan: %s\n", e.what());
    bench_usage();
    return 2;
  }
  try {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(scenes))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error(scenes + ": no scenario files");
    std::vector<Scenario> cases;
    for (const auto& f : files) cases.push_back(load_scenario_file(f));

    nlohmann::json attempts = nlohmann::json::array(), planners_j = nlohmann::json::array();
    int iam_chosen = 0, iam_chosen_solved = 0;
    std::vector<double> ef_lat, ef_b, ef_d, mo, mae;
    int exec_runs = 0, met = 0, met_field = 0;
    for (const auto& pname : planners) {
      std::vector<double> ms, costs, nodes;
      int solved = 0, n = 0;
      for (std::size_t c = 0; c < cases.size(); ++c) {
        const Scenario& sc = cases[c];
        TwoLevelCollisionChecker chk(sc);
        for (int r = 0; r < runs; ++r) {
          auto planner = make_planner(pname, sc.vehicle);
          const TimedPlan tp =
              plan_with_budget(*planner, sc, chk, static_cast<std::uint64_t>(r + 1), budget);
          ++n;
          ms.push_back(tp.ms);
          nodes.push_back(tp.plan.stats.nodes);
          if (tp.plan.solved()) {
            ++solved;
            costs.push_back(tp.plan.stats.cost);
          }
          if (pname == "cascade" && r == 0 && tp.plan.stats.iam_chosen) {
            ++iam_chosen;
            iam_chosen_solved += tp.plan.solved() && tp.plan.planner == "iam";
          }
          attempts.push_back({{"planner", pname},
                              {"case", files[c].stem().string()},
                              {"run", r},
                              {"solved", tp.plan.solved()},
                              {"status", to_string(tp.plan.status)},
                              {"ms", tp.ms},
                              {"cost", tp.plan.solved() ? nlohmann::json(tp.plan.stats.cost)
                                                        : nlohmann::json(nullptr)},
                              {"maneuvers", tp.plan.maneuvers.size()}});
          if (execute && pname == "iam" && r == 0 && tp.plan.solved()) {
            const PostProcessed pp = post_process(tp.plan, chk, sc.initial);
            const ExecutionResult er = PlanExecutor(sc.vehicle).run(pp.plan, sc.initial);
            ++exec_runs;
            met += er.metrics.success;
            const bool field = meets_field_figures(er);
            met_field += field;
            attempts.back()["execution"] = {
                {"status", to_string(er.status)},        {"ef_lat_m", er.metrics.ef_lat_m},
                {"ef_beta_deg", er.metrics.ef_beta_deg}, {"ef_delta_deg", er.metrics.ef_delta_deg},
                {"mo_lat_m", er.metrics.mo_lat_m},       {"mae_lat_m", er.metrics.mae_lat_m},
                {"success", er.metrics.success},         {"field_figures", field}};
            ef_lat.push_back(er.metrics.ef_lat_m);
            ef_b.push_back(er.metrics.ef_beta_deg);
            ef_d.push_back(er.metrics.ef_delta_deg);
            mo.push_back(er.metrics.mo_lat_m);
            mae.push_back(er.metrics.mae_lat_m);
          }
        }
      }
      double mean_ms = 0, mean_cost = 0, mean_nodes = 0;
      for (double x : ms) mean_ms += x / ms.size();
      for (double x : costs) mean_cost += x / costs.size();
      for (double x : nodes) mean_nodes += x / nodes.size();
      planners_j.push_back(
          {{"name", pname},
           {"cases", cases.size()},
           {"attempts", n},
           {"success_rate", n ? static_cast<double>(solved) / n : 0.0},
           {"mean_ms", mean_ms},
           {"p50_ms", quantile(ms, 0.5)},
           {"p95_ms", quantile(ms, 0.95)},
           {"mean_cost", mean_cost},
           {"max_cost", costs.empty() ? 0.0 : *std::max_element(costs.begin(), costs.end())},
           {"mean_nodes", mean_nodes}});
    }
    nlohmann::json j = {
        {"planners", planners_j},
        {"selector", {{"iam_chosen", iam_chosen}, {"iam_chosen_and_solved", iam_chosen_solved}}},
        {"execution",
         {{"runs", exec_runs},
          {"met_criteria", met},
          {"met_field_figures", met_field},
          {"ef_lat_m", dist(ef_lat)},
          {"ef_beta_deg", dist(ef_b)},
          {"ef_delta_deg", dist(ef_d)},
          {"mo_lat_m", dist(mo)},
          {"mae_lat_m", dist(mae)}}},
        {"attempts", attempts}};
    std::printf("%-10s %6s %8s %9s %9s %9s %9s %9s\n", "planner", "cases", "attempts", "success",
                "mean_ms", "p50_ms", "p95_ms", "mean_cost");
    for (const auto& p : planners_j)
      std::printf("%-10s %6d %8d %8.1f%% %9.2f %9.2f %9.2f %9.1f\n",
                  p["name"].get<std::string>().c_str(), p["cases"].get<int>(),
                  p["attempts"].get<int>(), 100.0 * p["success_rate"].get<double>(),
                  p["mean_ms"].get<double>(), p["p50_ms"].get<double>(), p["p95_ms"].get<double>(),
                  p["mean_cost"].get<double>());
    if (std::find(planners.begin(), planners.end(), "cascade") != planners.end())
      std::printf(
          "selector: IAM chosen in %d cases, IAM solved %d of them (%.1f %%; thesis 85.1 %%)\n",
          iam_chosen, iam_chosen_solved, iam_chosen ? 100.0 * iam_chosen_solved / iam_chosen : 0.0);
    if (exec_runs > 0) {
      std::printf(
          "execution of IAM plans on the lagged plant: %d runs, %d met all criteria of 5.1 (%.1f "
          "%%)\n",
          exec_runs, met, 100.0 * met / exec_runs);
      std::printf(
          "  field-test figures of 6.4 (ef_lat <= 0.06 m, MAE_lat <= 0.08 m, MO_lat <= 0.35 m,\n"
          "  ef_beta, ef_delta <= 1.8 deg): %d of %d (%.1f %%; target >= 95 %%)\n",
          met_field, exec_runs, 100.0 * met_field / exec_runs);
      auto line = [&](const char* name, const std::vector<double>& v) {
        std::printf("  %-13s p50 %7.3f  p95 %7.3f  max %7.3f\n", name, quantile(v, 0.5),
                    quantile(v, 0.95), *std::max_element(v.begin(), v.end()));
      };
      line("ef_lat [m]", ef_lat);
      line("ef_beta [deg]", ef_b);
      line("ef_delta [deg]", ef_d);
      line("MO_lat [m]", mo);
      line("MAE_lat [m]", mae);
    }
    const std::string tmp = json_path + ".tmp";
    {
      std::ofstream f(tmp);
      if (!f) throw std::runtime_error(json_path + ": cannot write");
      f << j.dump(1) << "\n";
    }
    std::rename(tmp.c_str(), json_path.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot bench plan: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

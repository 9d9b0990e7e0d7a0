// dockpilot bench plan: planners over the standard scenario set; prints a table and writes
// api/schemas/bench_plan.schema.json. Timing figures are wall-clock on whatever machine runs it.
#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "BenchPlanPeers.hpp"
#include "Commands.hpp"
#include "OmplControlPeer.hpp"
#include "PlanningPipeline.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/execution/PlanExecutor.hpp"
#include "io/DataDir.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {

void bench_usage() {
  std::fprintf(
      stderr,
      "usage: dockpilot bench plan --json PATH [--planners LIST] [--runs N] [--ompl-runs N]\n"
      "         [--cases GLOB] [--scenes DIR] [--budget-ms MS] [--markdown PATH]\n"
      "         [--no-execute]\n"
      "  LIST defaults to cascade,clrrt,clrrt_midpoint,iam,ompl_rrt,ompl_kpiece1,ompl_sst;\n"
      "  N = 10 runs per case (seeds 1..N), OMPL rows 2 (--ompl-runs).\n"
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
  std::vector<std::string> planners = {"cascade",  "clrrt",        "clrrt_midpoint", "iam",
                                       "ompl_rrt", "ompl_kpiece1", "ompl_sst"};
  if (!ompl_peers_available()) std::erase_if(planners, is_ompl_peer);
  int runs = 10;
  int ompl_runs = 2;  // OMPL rows: fewer runs per case (each spends the whole budget when it fails)
  std::string glob = "*", markdown_path;
  double budget = 2000.0;
  bool execute = true;
  const int rc = parse_arguments("bench plan", bench_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return bench_usage(), false;
      if (c.is("--json"))
        json_path = c.value();
      else if (c.is("--scenes"))
        scenes = c.value();
      else if (c.is("--planners"))
        planners = c.list_value();
      else if (c.is("--runs"))
        runs = c.int_value(1);
      else if (c.is("--budget-ms"))
        budget = c.positive_value();
      else if (c.is("--ompl-runs"))
        ompl_runs = c.int_value(1);
      else if (c.is("--cases"))
        glob = c.value();
      else if (c.is("--markdown"))
        markdown_path = c.value();
      else if (c.is("--no-execute"))
        execute = false;
      else
        c.reject();
    }
    if (json_path.empty()) throw std::invalid_argument("--json PATH is required");
    return true;
  });
  if (rc >= 0) return rc;
  try {
    std::vector<std::filesystem::path> files;
    // Relative to the working directory first, then to the data directory (io::data_dir()).
    for (const auto& e : std::filesystem::directory_iterator(io::resolve_data_path(scenes)))
      if (e.path().extension() == ".json" &&
          fnmatch(glob.c_str(), e.path().stem().string().c_str(), 0) == 0)
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error(scenes + ": no scenario file matches --cases");
    std::vector<Scenario> cases;
    std::vector<std::pair<std::string, Scenario>> named;
    for (const auto& f : files) {
      cases.push_back(load_scenario_file(f));
      named.emplace_back(f.stem().string(), cases.back());
    }
    seed_ompl(1);
    // Solved times per planner and case, for the comparison on the cases both solve.
    std::map<std::string, std::map<std::string, std::vector<double>>> solved_ms;
    std::map<std::string, int> runs_of;
    const std::size_t total_attempts = cases.size() * static_cast<std::size_t>(runs);
    std::size_t done = 0;

    nlohmann::json attempts = nlohmann::json::array(), planners_j = nlohmann::json::array();
    int iam_chosen = 0, iam_chosen_solved = 0;
    std::vector<double> ef_lat, ef_b, ef_d, mo, mae;
    int exec_runs = 0, met = 0, met_field = 0;
    for (const auto& pname : planners) {
      if (pname != "cascade" && pname != "iam") {
        // Tree planners and OMPL peers: the rows of `dockpilot bench clrrt` (BenchPlanPeers).
        const bool ompl = pname.rfind("ompl_", 0) == 0;
        std::vector<PeerAttempt> pa;
        const auto rows = run_peer_rows({pname}, named, ompl ? ompl_runs : runs, budget, pa);
        runs_of[pname] = ompl ? ompl_runs : runs;
        nlohmann::json row = peer_row_json(rows.front());
        row["runs_per_case"] = runs_of[pname];
        planners_j.push_back(row);
        for (const PeerAttempt& a : pa) {
          if (a.solved) solved_ms[pname][a.case_name].push_back(a.ms);
          attempts.push_back({{"planner", a.planner},
                              {"case", a.case_name},
                              {"run", a.run - 1},
                              {"solved", a.solved},
                              {"ms", a.ms},
                              {"cost", a.solved ? nlohmann::json(a.cost) : nlohmann::json(nullptr)},
                              {"maneuvers", a.maneuvers}});
        }
        continue;
      }
      runs_of[pname] = runs;
      done = 0;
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
          if (isatty(2)) {
            const int width = 40;
            const int filled =
                static_cast<int>(width * ++done / std::max<std::size_t>(1, total_attempts));
            std::fprintf(stderr, "\r[%-*s] %zu/%zu %-14s", width, std::string(filled, '#').c_str(),
                         done, total_attempts, pname.c_str());
            std::fflush(stderr);
          }
          if (tp.plan.solved()) solved_ms[pname][files[c].stem().string()].push_back(tp.ms);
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
            const PostProcessed pp = PlanPostProcessor().process(tp.plan, chk, sc.initial);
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
           {"mean_nodes", mean_nodes},
           {"runs_per_case", runs}});
      if (isatty(2)) std::fprintf(stderr, "\n");
    }
    // Cascade against each OMPL planner on the cases both solved at least once: mean over those
    // cases of each planner's mean solved time.
    nlohmann::json comparison = nlohmann::json::array();
    std::string comparison_text;
    if (solved_ms.count("cascade"))
      for (const std::string& peer : planners) {
        if (peer.rfind("ompl_", 0) != 0) continue;
        const auto& per_case = solved_ms[peer];  // empty when it solved nothing
        double ours = 0.0, theirs = 0.0;
        int common = 0;
        for (const auto& [case_name, times] : per_case) {
          auto it = solved_ms["cascade"].find(case_name);
          if (it == solved_ms["cascade"].end()) continue;
          double a = 0.0, b = 0.0;
          for (double t : it->second) a += t / it->second.size();
          for (double t : times) b += t / times.size();
          ours += a;
          theirs += b;
          ++common;
        }
        const double speedup = common > 0 && ours > 0.0 ? theirs / ours : 0.0;
        comparison.push_back({{"planner", peer},
                              {"cases_solved", per_case.size()},
                              {"cases_solved_by_cascade", solved_ms["cascade"].size()},
                              {"common_cases", common},
                              {"cascade_mean_ms", common ? ours / common : 0.0},
                              {"peer_mean_ms", common ? theirs / common : 0.0},
                              {"speedup", speedup}});
        char line[256];
        std::snprintf(
            line, sizeof line,
            "cascade vs %s: cases solved %zu vs %zu; on %d common cases %.1f ms vs %.1f ms "
            "(%.1fx)\n",
            peer.c_str(), solved_ms["cascade"].size(), per_case.size(), common,
            common ? ours / common : 0.0, common ? theirs / common : 0.0, speedup);
        comparison_text += line;
      }
    nlohmann::json j = {
        {"planners", planners_j},
        {"budget_ms", budget},
        {"comparison", comparison},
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
    std::string md =
        "| planner | runs/case | success | mean ms | p50 ms | p95 ms | mean cost | max cost | mean "
        "nodes |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : planners_j) {
      char line[320];
      std::snprintf(line, sizeof line,
                    "| %s | %d | %.1f %% (%d) | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f |\n",
                    p["name"].get<std::string>().c_str(), p["runs_per_case"].get<int>(),
                    100.0 * p["success_rate"].get<double>(), p["attempts"].get<int>(),
                    p["mean_ms"].get<double>(), p["p50_ms"].get<double>(),
                    p["p95_ms"].get<double>(), p["mean_cost"].get<double>(),
                    p["max_cost"].get<double>(), p["mean_nodes"].get<double>());
      md += line;
    }
    std::printf("%zu cases, budget %.0f ms per attempt (wall time)\n\n%s\n%s", cases.size(), budget,
                md.c_str(), comparison_text.c_str());
    if (!markdown_path.empty()) {
      std::ofstream f(markdown_path);
      if (!f) throw std::runtime_error("--markdown: cannot write " + markdown_path);
      f << md << "\n" << comparison_text;
    }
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

// `dockpilot bench clrrt [--planners LIST] [--runs N] [--budget-ms MS] [--cases GLOB]
//  [--json PATH]`: CL-RRT and its OMPL peers over the standard scenario set.
#include "BenchPlanPeers.hpp"

#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "OmplControlPeer.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/DataDir.hpp"
#include "io/ScenarioJson.hpp"
#include "io/SteadyDeadline.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot::cli {
namespace {

using Clock = std::chrono::steady_clock;

const std::vector<std::string> kKnown = {"clrrt", "clrrt_midpoint", "ompl_rrt", "ompl_kpiece1",
                                         "ompl_sst"};

void clrrt_usage() {
  std::fprintf(stderr,
               "usage: dockpilot bench clrrt [--planners LIST] [--runs N] [--budget-ms MS]\n"
               "                             [--cases GLOB] [--dir DIR] [--json PATH]\n"
               "  CL-RRT and OMPL rows over the standard set (LIST from clrrt, clrrt_midpoint,\n"
               "  ompl_rrt, ompl_kpiece1, ompl_sst; default all; 10 runs; 2000 ms).\n");
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(idx);
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

nlohmann::json peer_row_json(const PeerRow& r) {
  return {{"name", r.name},         {"cases", r.cases},
          {"attempts", r.attempts}, {"success_rate", r.success_rate},
          {"mean_ms", r.mean_ms},   {"p50_ms", r.p50_ms},
          {"p95_ms", r.p95_ms},     {"mean_cost", r.mean_cost},
          {"max_cost", r.max_cost}, {"mean_nodes", r.mean_nodes}};
}

std::vector<PeerRow> run_peer_rows(const std::vector<std::string>& planners,
                                   const std::vector<std::pair<std::string, Scenario>>& cases,
                                   int runs, double budget_ms, std::vector<PeerAttempt>& attempts) {
  std::vector<PeerRow> rows;
  const std::size_t total = planners.size() * cases.size() * static_cast<std::size_t>(runs);
  std::size_t done = 0;
  for (const std::string& name : planners) {
    PeerRow row;
    row.name = name;
    row.cases = static_cast<int>(cases.size());
    std::vector<double> ms, costs;
    double nodes = 0.0;
    for (const auto& [case_name, scene] : cases) {
      const TwoLevelCollisionChecker checker(scene);
      const ClRrtProblem pb = make_clrrt_problem(scene);
      ClRrtParams params;
      if (name == "clrrt_midpoint") params.sampling = ClRrtSampling::MidpointOnly;
      if (scene.layout == Layout::Maze && name == "clrrt") params.sampling = ClRrtSampling::Maze;
      const ClRrtPlanner planner(scene.vehicle, params);
      for (int run = 1; run <= runs; ++run) {
        const auto t0 = Clock::now();
        const StopCondition stop = io::steady_deadline(budget_ms / 1000.0, t0);
        ClRrtResult r;
        if (name == "ompl_rrt")
          r = solve_with_ompl(OmplPeerKind::Rrt, scene.vehicle, pb, checker, stop);
        else if (name == "ompl_kpiece1")
          r = solve_with_ompl(OmplPeerKind::Kpiece1, scene.vehicle, pb, checker, stop);
        else if (name == "ompl_sst")
          r = solve_with_ompl(OmplPeerKind::Sst, scene.vehicle, pb, checker, stop);
        else
          r = planner.solve(pb, checker, static_cast<std::uint64_t>(run), stop);
        const double t = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        PeerAttempt a{name,
                      case_name,
                      run,
                      r.solved(),
                      t,
                      r.solved() ? r.stats.cost : 0.0,
                      static_cast<int>(r.maneuvers.size()),
                      r.stats.nodes};
        attempts.push_back(a);
        ++row.attempts;
        nodes += r.stats.nodes;
        if (r.solved()) {
          ++row.solved;
          ms.push_back(t);
          costs.push_back(r.stats.cost);
        }
        ++done;
        if (!isatty(2)) continue;
        const int width = 40;
        const int filled = static_cast<int>(width * done / std::max<std::size_t>(1, total));
        std::fprintf(stderr, "\r[%-*s] %zu/%zu %-14s", width, std::string(filled, '#').c_str(),
                     done, total, name.c_str());
        std::fflush(stderr);
      }
    }
    row.success_rate = row.attempts ? static_cast<double>(row.solved) / row.attempts : 0.0;
    if (!ms.empty()) {
      double s = 0.0;
      for (double v : ms) s += v;
      row.mean_ms = s / static_cast<double>(ms.size());
      row.p50_ms = percentile(ms, 0.5);
      row.p95_ms = percentile(ms, 0.95);
      double c = 0.0;
      for (double v : costs) c += v;
      row.mean_cost = c / static_cast<double>(costs.size());
      row.max_cost = *std::max_element(costs.begin(), costs.end());
    }
    row.mean_nodes = row.attempts ? nodes / row.attempts : 0.0;
    rows.push_back(row);
  }
  if (isatty(2)) std::fprintf(stderr, "\n");
  return rows;
}

int run_bench_clrrt(const std::vector<std::string>& args) {
  std::vector<std::string> planners = kKnown;
  if (!ompl_peers_available()) std::erase_if(planners, is_ompl_peer);
  int runs = 10;
  double budget_ms = 2000.0;
  std::string glob = "*";
  std::string json_path;
  std::string dir = io::resolve_data_path("tests/data/scenarios/standard").string();
  const int rc = parse_arguments("bench clrrt", clrrt_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return clrrt_usage(), false;
      if (c.is("--runs"))
        runs = c.int_value(1);
      else if (c.is("--budget-ms"))
        budget_ms = c.positive_value();
      else if (c.is("--cases"))
        glob = c.value();
      else if (c.is("--json"))
        json_path = c.value();
      else if (c.is("--dir"))
        dir = c.value();
      else if (c.is("--planners")) {
        planners = c.list_value();
        for (const std::string& p : planners)
          if (std::find(kKnown.begin(), kKnown.end(), p) == kKnown.end())
            throw std::invalid_argument("--planners: unknown planner '" + p + "'");
          else if (is_ompl_peer(p) && !ompl_peers_available())
            throw std::invalid_argument("--planners: '" + p +
                                        "' needs OMPL (built with DOCKPILOT_WITH_OMPL=OFF)");
      } else
        c.reject();
    }
    return true;
  });
  if (rc >= 0) return rc;
  std::vector<std::pair<std::string, Scenario>> cases;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string stem = f.stem().string();
    if (fnmatch(glob.c_str(), stem.c_str(), 0) != 0) continue;
    try {
      cases.emplace_back(stem, load_scenario_file(f));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dockpilot bench clrrt: %s: %s\n", f.c_str(), e.what());
      return 1;
    }
  }
  if (cases.empty()) {
    std::fprintf(stderr, "dockpilot bench clrrt: --cases: no case matches '%s'\n", glob.c_str());
    return 2;
  }
  seed_ompl(1);
  std::vector<PeerAttempt> attempts;
  const auto rows = run_peer_rows(planners, cases, runs, budget_ms, attempts);
  std::printf("%zu cases x %d runs, budget %.0f ms per attempt (wall time, shared machine)\n\n",
              cases.size(), runs, budget_ms);
  std::printf(
      "| planner | success | mean ms | p50 ms | p95 ms | mean cost | max cost | mean nodes |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const PeerRow& r : rows)
    std::printf("| %s | %.1f %% (%d/%d) | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f |\n",
                r.name.c_str(), 100.0 * r.success_rate, r.solved, r.attempts, r.mean_ms, r.p50_ms,
                r.p95_ms, r.mean_cost, r.max_cost, r.mean_nodes);
  if (!json_path.empty()) {
    nlohmann::json j;
    j["budget_ms"] = budget_ms;
    j["runs"] = runs;
    j["planners"] = nlohmann::json::array();
    for (const PeerRow& r : rows) j["planners"].push_back(peer_row_json(r));
    j["attempts"] = nlohmann::json::array();
    for (const PeerAttempt& a : attempts)
      j["attempts"].push_back({{"planner", a.planner},
                               {"case", a.case_name},
                               {"run", a.run},
                               {"solved", a.solved},
                               {"ms", a.ms},
                               {"cost", a.cost},
                               {"maneuvers", a.maneuvers},
                               {"nodes", a.nodes}});
    const std::string tmp = json_path + ".tmp";
    {
      std::ofstream out(tmp);
      if (!out) {
        std::fprintf(stderr, "dockpilot bench clrrt: --json: cannot write '%s'\n",
                     json_path.c_str());
        return 1;
      }
      out << j.dump(2) << "\n";
    }
    std::filesystem::rename(tmp, json_path);
  }
  return 0;
}

}  // namespace dockpilot::cli

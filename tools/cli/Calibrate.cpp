// dockpilot calibrate selector: fits the algorithm selector (4.1)-(4.4) the honest way
// (parameters.md, slip 7): IAM is run on generated scenes (not the standard benchmark set), the
// Gaussians are fitted to the start configurations relative to the slot, and to the bounding
// boxes of the plans, for which IAM succeeds, and the thresholds are chosen to maximise the
// accuracy of "IAM will succeed" on the same generated cases. The result is a versioned file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/SelectorJson.hpp"
#include "dockpilot/planning/IamPlanner.hpp"
#include "dockpilot/scene/ScenarioGenerator.hpp"

namespace dockpilot::cli {

namespace {
void calib_usage() {
  std::fprintf(stderr,
               "usage: dockpilot calibrate selector --out PATH [--seed S] [--families N]\n"
               "  generates N families (default 3) of docking, construction and maze cases from\n"
               "  seeds S.. (default 1000; the standard set uses seed 1), runs IAM on each and\n"
               "  fits the selector; writes PATH (e.g. data/selector_v1.json).\n");
}
}  // namespace

int run_calibrate(const std::vector<std::string>& args) {
  std::string out;
  std::uint64_t seed = 1000;
  int families = 3;
  const int rc = parse_arguments("calibrate", calib_usage, [&] {
    if (args.empty() || args[0] != "selector") throw std::invalid_argument("expected 'selector'");
    ArgCursor c(args, 1);
    while (c.next()) {
      if (c.is_help()) return calib_usage(), false;
      if (c.is("--out"))
        out = c.value();
      else if (c.is("--seed"))
        seed = c.unsigned_value();
      else if (c.is("--families"))
        families = c.int_value(1, 1000);
      else
        c.reject();
    }
    if (out.empty()) throw std::invalid_argument("--out PATH is required");
    return true;
  });
  if (rc >= 0) return rc;
  try {
    ScenarioGenerator gen;
    struct Case {
      Scenario sc;
      bool ok;
    };
    std::vector<Case> cases;
    std::vector<Eigen::Vector4d> starts, boxes;
    for (int f = 0; f < families; ++f) {
      for (Layout l : {Layout::Docking, Layout::ConstructionSite, Layout::Maze}) {
        for (auto& gc : gen.generate(l, seed + static_cast<std::uint64_t>(f))) {
          const Scenario& sc = gc.scenario;
          TwoLevelCollisionChecker chk(sc);
          PlanningRequest req(sc, chk);
          IamPlanner iam(sc.vehicle);
          const Plan p = iam.plan(req);
          cases.push_back({sc, p.solved()});
          if (!p.solved()) continue;
          const ParkingSlot* slot = find_slot(sc, sc.target_slot);
          starts.push_back(AlgorithmSelector::relative_start(sc.initial, *slot));
          Eigen::Vector4d b(1e9, 1e9, -1e9, -1e9);
          const double c = std::cos(slot->pose.yaw), s = std::sin(slot->pose.yaw);
          const double margin = 2.0;  // half a body width plus a little: axles to footprints
          for (const auto& m : p.maneuvers)
            for (const auto& q : m.samples)
              for (auto [x, y] :
                   {std::pair{q.x_truck, q.y_truck}, std::pair{q.x_trailer, q.y_trailer}}) {
                const double lx = c * (x - slot->pose.x) + s * (y - slot->pose.y);
                const double ly = -s * (x - slot->pose.x) + c * (y - slot->pose.y);
                b[0] = std::min(b[0], lx - margin);
                b[1] = std::min(b[1], ly - margin);
                b[2] = std::max(b[2], lx + margin);
                b[3] = std::max(b[3], ly + margin);
              }
          boxes.push_back(b);
        }
      }
    }
    SelectorModel m;
    AlgorithmSelector::fit(starts, m.start_mean, m.start_cov);
    AlgorithmSelector::fit(boxes, m.box_mean, m.box_cov);
    m.samples = static_cast<int>(starts.size());
    // Thresholds: maximise the accuracy of the prediction "IAM succeeds" over all cases.
    m.mu_threshold = 0.0;
    m.rho_threshold = 1e9;
    AlgorithmSelector sel0(m);
    std::vector<std::pair<double, double>> fig;  // (mu, rho)
    for (const auto& c : cases) {
      const ParkingSlot* slot = find_slot(c.sc, c.sc.target_slot);
      const SelectorDecision d = sel0.decide(c.sc, c.sc.initial, *slot);
      fig.push_back({d.mu_l, d.rho_obs});
    }
    double best_acc = -1, best_mu = 0, best_rho = 1;
    std::vector<double> mus;
    for (auto& f : fig) mus.push_back(f.first);
    std::sort(mus.begin(), mus.end());
    for (double rho : {0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0}) {
      for (double mu : mus) {
        int right = 0;
        for (std::size_t i = 0; i < cases.size(); ++i) {
          const bool pick = fig[i].first >= mu && fig[i].second <= rho;
          right += pick == cases[i].ok;
        }
        const double acc = static_cast<double>(right) / cases.size();
        if (acc > best_acc) {
          best_acc = acc;
          best_mu = mu;
          best_rho = rho;
        }
      }
    }
    m.mu_threshold = best_mu;
    m.rho_threshold = best_rho;
    const nlohmann::json prov = {
        {"command", "dockpilot calibrate selector --out " + out + " --seed " +
                        std::to_string(seed) + " --families " + std::to_string(families)},
        {"cases", cases.size()},
        {"iam_solved", starts.size()},
        {"calibration_accuracy", best_acc},
        {"note",
         "fitted on generated scenes (ScenarioGenerator, seeds from --seed), not on driver data "
         "(none exists; parameters.md slip 7) and not on the standard benchmark set (seed 1)"}};
    {
      const std::string tmp = out + ".tmp";
      std::ofstream f(tmp);
      if (!f) throw std::runtime_error(out + ": cannot write");
      f << io::selector_to_json(m, prov).dump(1) << "\n";
      f.close();
      std::rename(tmp.c_str(), out.c_str());
    }
    std::printf(
        "calibrated on %zu generated cases, IAM solved %zu; thresholds mu_L >= %.4f, "
        "rho_obs <= %.2f; accuracy on the calibration cases %.1f %%\n",
        cases.size(), starts.size(), best_mu, best_rho, 100.0 * best_acc);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot calibrate: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

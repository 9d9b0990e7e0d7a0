// dockpilot render-tree SCENARIO.json --svg OUT.svg [--seed N] [--budget-ms MS]: one CL-RRT run
// drawn as in Figs. 4.7 and 6.1-6.8: the tree as grown from the slot (forward branches blue,
// reverse green) and the plan (forward maneuvers yellow, reverse red) over the scene.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/AtomicFile.hpp"
#include "io/ScenarioJson.hpp"
#include "io/SceneSvg.hpp"
#include "io/SteadyDeadline.hpp"
#include "io/SvgWriter.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"

namespace dockpilot::cli {
namespace {

void usage() {
  std::fprintf(
      stderr,
      "usage: dockpilot render-tree SCENARIO.json --svg OUT.svg [--seed N] [--budget-ms MS]\n"
      "  plans with CL-RRT (maze sampling on maze layouts) and draws the tree and the plan\n");
}

std::vector<svg::Vec2> vec(const std::vector<Point2>& pts) {
  std::vector<svg::Vec2> out;
  for (const Point2& p : pts) out.push_back({p.x, p.y});
  return out;
}

}  // namespace

int run_render_tree(const std::vector<std::string>& args) {
  std::string in, out;
  std::uint64_t seed = 1;
  double budget_ms = 5000.0;
  const int rc = parse_arguments("render-tree", usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return usage(), false;
      if (c.is("--svg"))
        out = c.value();
      else if (c.is("--seed"))
        seed = c.unsigned_value();
      else if (c.is("--budget-ms"))
        budget_ms = c.positive_value();
      else
        c.positional(in);
    }
    if (in.empty() || out.empty())
      throw std::invalid_argument("SCENARIO.json and --svg are required");
    return true;
  });
  if (rc >= 0) return rc;
  try {
    const Scenario sc = load_scenario_file(in);
    const TwoLevelCollisionChecker checker(sc);
    ClRrtParams params;
    if (sc.layout == Layout::Maze) params.sampling = ClRrtSampling::Maze;
    const ClRrtPlanner planner(sc.vehicle, params);
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const ClRrtResult r = planner.solve(make_clrrt_problem(sc), checker, seed,
                                        io::steady_deadline(budget_ms / 1000.0, t0), true);
    const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();

    SceneSvgOptions opt;
    opt.px_per_m = 8.0;
    svg::Bounds world{sc.workspace.x_min, sc.workspace.y_min, sc.workspace.x_max,
                      sc.workspace.y_max};
    world = world.padded(opt.margin_m);
    const double w = (world.x_max - world.x_min) * opt.px_per_m;
    const double h = (world.y_max - world.y_min) * opt.px_per_m;
    svg::SvgDocument doc(w, h + 50.0);
    doc.background("#ffffff");
    svg::TextStyle ts;
    ts.size = 13;
    ts.bold = true;
    char head[256];
    std::snprintf(head, sizeof head,
                  "%s: CL-RRT %s, %d nodes, %d maneuvers, cost (4.12) %.1f, %.0f ms",
                  sc.name.c_str(), to_string(r.status), r.stats.nodes,
                  static_cast<int>(r.maneuvers.size()), r.stats.cost, ms);
    doc.text({8, 18}, head, ts);
    svg::TextStyle sub;
    sub.size = 11;
    doc.text({8, 36},
             "tree from the slot: forward branches blue, reverse green; plan: forward yellow, "
             "reverse red",
             sub);
    const svg::ViewTransform view(world, {0.0, 50.0, w, h}, true);
    draw_scene(doc, view, sc, opt);
    for (const ClRrtTreeEdge& e : r.tree)
      doc.polyline(
          view, vec(e.truck),
          svg::Style::line(e.direction == Direction::Forward ? "#1f5fd4" : "#2a9d4a", 0.8));
    for (const ClRrtManeuver& m : r.maneuvers) {
      std::vector<Point2> pts;
      for (const TruckAxleState& s : m.states) pts.push_back({s.x, s.y});
      doc.polyline(
          view, vec(pts),
          svg::Style::line(m.direction == Direction::Forward ? "#f0c419" : "#d62728", 3.0));
    }
    io::write_file_atomically(out, doc.str());
    std::printf("%s: %s, %d nodes, %d maneuvers, cost %.1f, %.0f ms -> %s\n", sc.name.c_str(),
                to_string(r.status), r.stats.nodes, static_cast<int>(r.maneuvers.size()),
                r.stats.cost, ms, out.c_str());
    return r.solved() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot render-tree: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

// dockpilot simulate-online: online CL-RRT (4.3.3) parking among moving objects on the plant
// model, as in Figs. 6.9 / 6.10; one scenario (JSON or generated) with an SVG and a JSON, or the
// seeded dynamic suite with its summary.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "io/AtomicFile.hpp"
#include "io/ScenarioJson.hpp"
#include "io/SceneSvg.hpp"
#include "io/SvgWriter.hpp"
#include "dockpilot/scene/ScenarioGenerator.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"
#include "dockpilot/simulation/OnlineParkingSimulation.hpp"

namespace dockpilot::cli {
namespace {

void usage() {
  std::fprintf(
      stderr,
      "usage: dockpilot simulate-online (SCENARIO.json | --generated SEED:K | --suite N)\n"
      "         [--seed S] [--planner-seed N] [--perfect-prediction] [--svg OUT.svg]\n"
      "         [--json OUT.json] [--write-scenario OUT.json]\n"
      "  Parks with online CL-RRT among the scenario's moving objects (their timed poses are\n"
      "  their actual motion; the planner gets constant-velocity predictions unless\n"
      "  --perfect-prediction). --generated SEED:K takes case K (1-based) of the seeded dynamic\n"
      "  set; --suite N runs its first N cases (seed --seed, default 1) and prints the summary.\n");
}

using svg::Vec2;

template <typename Points>
std::vector<Vec2> vec(const Points& pts) {
  std::vector<Vec2> out;
  for (const auto& p : pts) out.push_back({p.x, p.y});
  return out;
}

const char* action_colour(OnlineAction a) {
  switch (a) {
    case OnlineAction::Continue:
      return "#2ca02c";
    case OnlineAction::Switched:
      return "#1f77b4";
    case OnlineAction::SmoothStop:
      return "#ff7f0e";
    case OnlineAction::EmergencyStop:
      return "#d62728";
  }
  return "#000";
}

void draw_vehicle(svg::SvgDocument& doc, const svg::ViewTransform& view, const TruckAxleState& s,
                  const VehicleParams& vp, const std::string& colour, double opacity) {
  const TrailerAxleState t = to_trailer_axle(s, vp);
  doc.polygon(view, vec(trailer_corners(t, vp)), svg::Style::filled(colour, "#222", 1.0, opacity));
  doc.polygon(view, vec(truck_corners(t, vp)), svg::Style::filled(colour, "#222", 1.0, opacity));
}

void draw_objects(svg::SvgDocument& doc, const svg::ViewTransform& view, const Scenario& sc,
                  const std::vector<Pose2>& poses) {
  const double k = view.scale_x();
  for (std::size_t i = 0; i < sc.dynamic_obstacles.size() && i < poses.size(); ++i) {
    const DynamicObstacle& o = sc.dynamic_obstacles[i];
    const auto poly = vec(shape_polygon(o.shape, poses[i]));
    const char* col = obstacle_colour(o.type);
    const double m = sc.safety.margin(o.type);
    doc.polygon(view, poly, svg::Style::filled(col, col, 2.0 * m * k, 0.2));
    doc.polygon(view, poly, svg::Style::filled(col, "#222", 1.2, 0.95));
  }
}

// Panels: one per snapshot (tree, removed nodes, current trajectory, truck and objects at that
// instant) and a last one with the whole run (driven path, objects' actual tracks).
std::string render(const Scenario& sc, const OnlineSimulationResult& r) {
  SceneSvgOptions opt;
  opt.px_per_m = 6.0;
  svg::Bounds world{sc.workspace.x_min, sc.workspace.y_min, sc.workspace.x_max, sc.workspace.y_max};
  world = world.padded(opt.margin_m);
  // The static scene under every panel (objects are drawn at each panel's instant).
  Scenario still = sc;
  still.dynamic_obstacles.clear();
  const double w = (world.x_max - world.x_min) * opt.px_per_m;
  const double h = (world.y_max - world.y_min) * opt.px_per_m;
  const std::size_t panels = r.snapshots.size() + 1;
  const double title_h = 24.0;
  svg::SvgDocument doc(w, (h + title_h) * static_cast<double>(panels) + 40.0);
  doc.background("#ffffff");
  svg::TextStyle head;
  head.size = 14;
  head.bold = true;
  doc.text({8, 18},
           sc.name + ": " + r.outcome + ", " + std::to_string(r.dynamic_collision_steps) +
               " collision steps, min zone clearance " + svg::format_number(r.min_zone_clearance) +
               " m",
           head);
  for (std::size_t p = 0; p < panels; ++p) {
    const double top = 30.0 + static_cast<double>(p) * (h + title_h);
    const svg::ViewTransform view(world, {0.0, top + title_h, w, h}, true);
    draw_scene(doc, view, still, opt);
    svg::TextStyle ts;
    ts.size = 12;
    if (p < r.snapshots.size()) {
      const OnlineSnapshot& s = r.snapshots[p];
      doc.text({8, top + 16},
               "(" + std::string(1, static_cast<char>('a' + p)) +
                   ") t = " + svg::format_number(s.t, 1) + " s: " + to_string(s.action),
               ts);
      for (const ClRrtTreeEdge& e : s.tree) {
        // Every fourth sample of a branch is plenty at this scale (keeps the file small).
        std::vector<Point2> pts;
        for (std::size_t i = 0; i < e.truck.size(); i += 4) pts.push_back(e.truck[i]);
        if (!e.truck.empty()) pts.push_back(e.truck.back());
        doc.polyline(
            view, vec(pts),
            svg::Style::line(e.direction == Direction::Forward ? "#4a7fd4" : "#3aa55a", 0.6));
      }
      doc.polyline(view, vec(s.trajectory), svg::Style::line("#111", 2.0));
      for (const Point2& q : s.removed) {
        const Vec2 c = view.to_screen({q.x, q.y});
        doc.rect({c.x - 3, c.y - 3, 6, 6}, svg::Style::filled("none", "#d62728", 1.5));
      }
      draw_objects(doc, view, sc, s.objects);
      draw_vehicle(doc, view, s.truck, sc.vehicle, action_colour(s.action), 0.8);
    } else {
      doc.text({8, top + 16}, "whole run: driven truck path, objects' actual tracks, events", ts);
      for (std::size_t i = 0; i < sc.dynamic_obstacles.size(); ++i) {
        std::vector<Vec2> track;
        for (const OnlineTraceSample& t : r.trace)
          track.push_back({t.objects[i].x, t.objects[i].y});
        doc.polyline(view, track,
                     svg::Style::line(obstacle_colour(sc.dynamic_obstacles[i].type), 1.2, "6 3"));
      }
      std::vector<Vec2> path;
      for (const OnlineTraceSample& t : r.trace) path.push_back({t.truck.x, t.truck.y});
      doc.polyline(view, path, svg::Style::line("#111", 2.0));
      for (const OnlineSimulationEvent& e : r.events) {
        const Vec2 c = view.to_screen({e.truck.x, e.truck.y});
        doc.circle(c, 4.0, svg::Style::filled(action_colour(e.action), "#222", 0.8));
      }
      if (!r.trace.empty()) {
        draw_vehicle(doc, view, r.trace.front().truck, sc.vehicle, "#f2b134", 0.5);
        draw_vehicle(doc, view, r.trace.back().truck, sc.vehicle, "#e04e39", 0.8);
      }
    }
  }
  return doc.str();
}

nlohmann::json result_json(const OnlineSimulationResult& r) {
  nlohmann::json ev = nlohmann::json::array();
  for (const OnlineSimulationEvent& e : r.events)
    ev.push_back({{"t", e.t},
                  {"action", to_string(e.action)},
                  {"reason", to_string(e.reason)},
                  {"speed", e.speed},
                  {"x", e.truck.x},
                  {"y", e.truck.y},
                  {"object", e.object}});
  return {{"outcome", r.outcome},
          {"parked", r.parked},
          {"success", r.success},
          {"duration_s", r.duration},
          {"dynamic_collision_steps", r.dynamic_collision_steps},
          {"static_collision_steps", r.static_collision_steps},
          {"min_zone_clearance_m", r.min_zone_clearance},
          {"switches", r.switches},
          {"smooth_stops", r.smooth_stops},
          {"emergency_stops", r.emergency_stops},
          {"resumes", r.resumes},
          {"updates", r.updates},
          {"metrics",
           {{"ef_lat_m", r.metrics.ef_lat_m},
            {"ef_beta_deg", r.metrics.ef_beta_deg},
            {"ef_delta_deg", r.metrics.ef_delta_deg},
            {"mo_lat_m", r.metrics.mo_lat_m},
            {"mae_lat_m", r.metrics.mae_lat_m}}},
          {"events", ev}};
}

void print_result(const std::string& name, const OnlineSimulationResult& r) {
  std::printf(
      "%-18s %-9s %6.1f s  collisions %d/%d  clearance %6.2f m  stops %d smooth / %d "
      "emergency  switches %d  resumes %d  ef_lat %.3f m  ef_beta %.2f deg  ef_delta %.2f deg  "
      "MO_lat %.2f m  MAE_lat %.3f m  5.1 %s\n",
      name.c_str(), r.outcome.c_str(), r.duration, r.dynamic_collision_steps,
      r.static_collision_steps, r.min_zone_clearance, r.smooth_stops, r.emergency_stops, r.switches,
      r.resumes, r.metrics.ef_lat_m, r.metrics.ef_beta_deg, r.metrics.ef_delta_deg,
      r.metrics.mo_lat_m, r.metrics.mae_lat_m, r.success ? "met" : "not met");
  std::fflush(stdout);
}

}  // namespace

int run_simulate_online(const std::vector<std::string>& args) {
  std::string input, svg_path, json_path, scenario_out, generated;
  int suite = 0;
  std::uint64_t seed = 1, planner_seed = 1;
  OnlineSimulationParams params;
  const int rc = parse_arguments("simulate-online", usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return usage(), false;
      if (c.is("--svg"))
        svg_path = c.value();
      else if (c.is("--json"))
        json_path = c.value();
      else if (c.is("--write-scenario"))
        scenario_out = c.value();
      else if (c.is("--generated"))
        generated = c.value();
      else if (c.is("--suite"))
        suite = c.int_value(1, 99999);
      else if (c.is("--seed"))
        seed = c.unsigned_value();
      else if (c.is("--planner-seed"))
        planner_seed = c.unsigned_value();
      else if (c.is("--perfect-prediction"))
        params.perfect_prediction = true;
      else
        c.positional(input);
    }
    const int sources = !input.empty() + !generated.empty() + (suite > 0);
    if (sources != 1)
      throw std::invalid_argument("give exactly one of SCENARIO.json, --generated, --suite");
    return true;
  });
  if (rc >= 0) return rc;
  try {
    const OnlineParkingSimulation sim(params);
    if (suite > 0) {
      const auto cases = ScenarioGenerator::dynamic_set(seed, suite);
      int parked = 0, success = 0, collided = 0, objects = 0, stops = 0, switches = 0, resumes = 0;
      double min_clear = 1e9;
      nlohmann::json rows = nlohmann::json::array();
      for (std::size_t k = 0; k < cases.size(); ++k) {
        const OnlineSimulationResult r = sim.run(cases[k].scenario, planner_seed + k);
        print_result(cases[k].name, r);
        parked += r.parked;
        success += r.success;
        collided += r.dynamic_collision_steps + r.static_collision_steps > 0;
        objects += static_cast<int>(cases[k].scenario.dynamic_obstacles.size());
        stops += r.smooth_stops + r.emergency_stops;
        switches += r.switches;
        resumes += r.resumes;
        min_clear = std::min(min_clear, r.min_zone_clearance);
        nlohmann::json j = result_json(r);
        j["case"] = cases[k].name;
        rows.push_back(std::move(j));
      }
      const double n = static_cast<double>(cases.size());
      std::printf(
          "dynamic suite (seed %llu): %zu scenes, %d moving objects; scenes with a collision: %d; "
          "min zone clearance %.2f m; parked %d (%.1f %%); within the 5.1 criteria %d (%.1f %%); "
          "%d stops, %d switches, %d resumptions\n",
          static_cast<unsigned long long>(seed), cases.size(), objects, collided, min_clear, parked,
          100.0 * parked / n, success, 100.0 * success / n, stops, switches, resumes);
      if (!json_path.empty())
        io::write_file_atomically(json_path, nlohmann::json({{"seed", seed},
                                                             {"scenes", cases.size()},
                                                             {"scenes_with_collision", collided},
                                                             {"parked", parked},
                                                             {"success_5_1", success},
                                                             {"runs", rows}})
                                                     .dump(1) +
                                                 "\n");
      return collided == 0 ? 0 : 1;
    }
    Scenario sc;
    std::string name;
    if (!generated.empty()) {
      const auto colon = generated.find(':');
      if (colon == std::string::npos)
        throw std::invalid_argument("--generated: expected SEED:K, got '" + generated + "'");
      const std::uint64_t gs = parse_unsigned_option("--generated", generated.substr(0, colon));
      const std::string ks = generated.substr(colon + 1);
      if (ks.empty() || ks.find_first_not_of("0123456789") != std::string::npos || ks.size() > 5 ||
          std::stoi(ks) < 1)
        throw std::invalid_argument("--generated: K must be a positive integer");
      const int k = std::stoi(ks);
      auto cases = ScenarioGenerator::dynamic_set(gs, k);
      if (static_cast<int>(cases.size()) < k)
        throw std::invalid_argument("--generated: the set has fewer than K cases");
      sc = std::move(cases.back().scenario);
      name = cases.back().name;
    } else {
      sc = load_scenario_file(input);
      name = sc.name;
    }
    if (!scenario_out.empty()) save_scenario_file(sc, scenario_out);
    const OnlineSimulationResult r = sim.run(sc, planner_seed);
    print_result(name, r);
    for (const OnlineSimulationEvent& e : r.events)
      std::printf("  t %6.1f s  %-14s %-22s v %5.2f m/s  at (%.1f, %.1f)%s%s\n", e.t,
                  to_string(e.action), to_string(e.reason), e.speed, e.truck.x, e.truck.y,
                  e.object.empty() ? "" : "  object ", e.object.c_str());
    if (!svg_path.empty()) io::write_file_atomically(svg_path, render(sc, r));
    if (!json_path.empty()) io::write_file_atomically(json_path, result_json(r).dump(1) + "\n");
    return r.dynamic_collision_steps + r.static_collision_steps == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot simulate-online: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli

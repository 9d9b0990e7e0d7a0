#include "io/RunSvg.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "io/SceneSvg.hpp"
#include "io/SimulationSvg.hpp"
#include "io/SvgWriter.hpp"

namespace dockpilot::io {

using svg::format_fixed;
using svg::kRadToDeg;
using svg::PlotPanel;
using svg::Series;
using svg::Style;
using svg::Vec2;

namespace {

// Unwraps an angle sequence [rad] so that a plot does not jump by 360 deg.
double unwrap_next(double prev, double a) {
  return prev + wrap_angle(a - prev);
}

}  // namespace

std::string run_svg(const Scenario& sc, const Plan& plan, const ExecutionResult& run,
                    double connection_length) {
  namespace c = run_colours;
  const VehicleParams& v = plan.vehicle;
  const double W = 1100.0, path_h = 620.0, panel_h = 210.0, header = 60.0;
  svg::SvgDocument doc(W, header + path_h + 3 * panel_h + 10.0);
  doc.background("#fafafa");

  const auto& m = run.metrics;
  doc.text({16, 24},
           "dockpilot run: " + (sc.name.empty() ? std::string("(unnamed scenario)") : sc.name) +
               ", planner " + plan.planner + ", " + std::to_string(plan.maneuvers.size()) +
               " maneuvers, execution " + to_string(run.status) +
               (m.success ? ", criteria of 5.1 met" : ", criteria of 5.1 NOT met"),
           {15.0, "#111", svg::Anchor::Start, true});
  doc.text({16, 46},
           "ef_lat " + format_fixed(m.ef_lat_m, 3) + " m, ef_beta " +
               format_fixed(m.ef_beta_deg, 2) + " deg, ef_delta " +
               format_fixed(m.ef_delta_deg, 2) + " deg, MO_lat " + format_fixed(m.mo_lat_m, 3) +
               " m, MAE_lat " + format_fixed(m.mae_lat_m, 3) + " m, IAE_lat " +
               format_fixed(m.iae_lat, 2) + " m s, T " + format_fixed(m.duration_s, 1) + " s",
           {12.0, "#333"});

  // (a) Planned guidance paths by direction, the connection, the driven paths.
  std::vector<Series> path_series;
  bool named_fwd = false, named_rev = false;
  svg::Bounds b = svg::Bounds::of({});
  bool any = false;
  auto include = [&](const Vec2& p) {
    if (!any) b = {p.x, p.y, p.x, p.y};
    any = true;
    b.include(p);
  };
  for (std::size_t k = 0; k < plan.maneuvers.size(); ++k) {
    const Maneuver& mv = plan.maneuvers[k];
    const bool fwd = mv.direction == Direction::Forward;
    Series s;
    s.colour = fwd ? c::kPlannedForward : c::kPlannedReverse;
    s.width = 2.0;
    if (fwd && !named_fwd) s.name = "planned forward (truck axle)", named_fwd = true;
    if (!fwd && !named_rev) s.name = "planned reverse (trailer axle)", named_rev = true;
    for (const auto& p : mv.samples) {
      s.points.push_back(fwd ? Vec2{p.x_truck, p.y_truck} : Vec2{p.x_trailer, p.y_trailer});
      include(s.points.back());
    }
    path_series.push_back(std::move(s));
  }
  if (connection_length > 0.0 && !plan.maneuvers.empty()) {
    const Maneuver& mv = plan.maneuvers.front();
    const bool fwd = mv.direction == Direction::Forward;
    Series s{"closed-loop connection", c::kConnection, {}, 3.0, "", false};
    for (const auto& p : mv.samples) {
      if (p.s > connection_length + 1e-9) break;
      s.points.push_back(fwd ? Vec2{p.x_truck, p.y_truck} : Vec2{p.x_trailer, p.y_trailer});
    }
    path_series.push_back(std::move(s));
  }
  Series truck{"driven truck axle", c::kDrivenTruck, {}, 1.4, "5 3", false};
  Series trailer{"driven trailer axle", c::kDrivenTrailer, {}, 1.4, "5 3", false};
  for (const auto& d : run.driven) {
    truck.points.push_back({d.sample.x_truck, d.sample.y_truck});
    trailer.points.push_back({d.sample.x_trailer, d.sample.y_trailer});
    include(truck.points.back());
    include(trailer.points.back());
  }
  path_series.push_back(truck);
  path_series.push_back(trailer);
  if (!any) include({0.0, 0.0});
  const double pad = 0.5 * v.trailer.length + 2.0;

  PlotPanel world;
  world.area = {0, header, W, path_h};
  world.title = "(a) Planned path (forward black, reverse red) and driven paths (world frame, m)";
  world.x_label = "x [m]";
  world.y_label = "y [m]";
  world.equal_aspect = true;
  world.bounds = b.padded(pad);
  world.series = path_series;
  world.underlay = [&sc](svg::SvgDocument& d, const svg::ViewTransform& view) {
    SceneSvgOptions opt;
    draw_scene(d, view, sc, opt);
  };
  doc.begin_group("panel-path");
  const svg::ViewTransform view = world.draw(doc);
  if (!run.driven.empty()) {
    // The final footprints over the data.
    const std::string clip = doc.add_clip_rect(view.screen());
    doc.begin_group("final-footprints", nullptr, clip);
    const PlanSample& f = run.driven.back().sample;
    doc.polygon(view, footprint_points(f.x_trailer, f.y_trailer, f.delta, v.trailer),
                Style::filled(c::kDrivenTrailer, "#0b3d0b", 1.0, 0.3));
    doc.polygon(view, footprint_points(f.x_truck, f.y_truck, f.beta, v.truck),
                Style::filled(c::kDrivenTruck, "#5a0d4a", 1.0, 0.35));
    doc.end_group();
  }
  doc.end_group();

  // Forward maneuvers shaded in the time panels.
  std::vector<svg::XBand> bands;
  {
    int cur = -1;
    double t0 = 0.0, t1 = 0.0;
    auto flush = [&] {
      if (cur >= 0 && static_cast<std::size_t>(cur) < plan.maneuvers.size() &&
          plan.maneuvers[static_cast<std::size_t>(cur)].direction == Direction::Forward)
        bands.push_back({t0, t1, c::kForwardBand, 0.5});
    };
    for (const auto& d : run.driven) {
      if (d.maneuver != cur) {
        flush();
        cur = d.maneuver;
        t0 = d.sample.t;
      }
      t1 = d.sample.t;
    }
    flush();
  }

  // (b) lateral error, one series per maneuver, coloured by direction (standstill steering
  // holds the previous maneuver's error and is left out).
  std::vector<Series> elat;
  bool e_fwd_named = false, e_rev_named = false;
  int cur = -1;
  for (const auto& d : run.driven) {
    if (d.phase == DrivePhase::SteeringAtStandstill) continue;
    if (d.maneuver != cur || elat.empty()) {
      cur = d.maneuver;
      const bool fwd =
          static_cast<std::size_t>(cur) < plan.maneuvers.size() &&
          plan.maneuvers[static_cast<std::size_t>(cur)].direction == Direction::Forward;
      Series s;
      s.colour = fwd ? c::kPlannedForward : c::kPlannedReverse;
      if (fwd && !e_fwd_named) s.name = "e_lat forward (truck axle)", e_fwd_named = true;
      if (!fwd && !e_rev_named) s.name = "e_lat reverse (trailer axle)", e_rev_named = true;
      elat.push_back(s);
    }
    elat.back().points.push_back({d.sample.t, d.e_lat});
  }
  const double y0 = header + path_h;
  PlotPanel pe;
  pe.area = {0, y0, W, panel_h};
  pe.title = "(b) Lateral error at the guidance point (forward grey, reverse white)";
  pe.x_label = "t [s]";
  pe.y_label = "e_lat [m]";
  pe.series = elat;
  pe.bands = bands;
  pe.hlines = {{0.1, "+0.1 m", "#aaa"}, {-0.1, "-0.1 m", "#aaa"}};
  doc.begin_group("panel-lateral-error");
  pe.draw(doc);
  doc.end_group();

  // (c) steering, (d) yaw angles.
  Series steer{"steering alpha", c::kSteering, {}, 1.5, "", false};
  Series beta{"beta (truck)", c::kBeta, {}, 1.5, "", false};
  Series delta{"delta (trailer)", c::kDelta, {}, 1.5, "", false};
  double ub = 0.0, ud = 0.0;
  for (std::size_t i = 0; i < run.driven.size(); ++i) {
    const PlanSample& s = run.driven[i].sample;
    ub = i == 0 ? s.beta : unwrap_next(ub, s.beta);
    ud = i == 0 ? s.delta : unwrap_next(ud, s.delta);
    steer.points.push_back({s.t, s.steering * kRadToDeg});
    beta.points.push_back({s.t, ub * kRadToDeg});
    delta.points.push_back({s.t, ud * kRadToDeg});
  }
  PlotPanel pa;
  pa.area = {0, y0 + panel_h, W, panel_h};
  pa.title = "(c) Steering angle";
  pa.x_label = "t [s]";
  pa.y_label = "alpha [deg]";
  pa.series = {steer};
  pa.bands = bands;
  pa.hlines = {{v.alpha_max * kRadToDeg, "+alpha_max", "#c00"},
               {-v.alpha_max * kRadToDeg, "-alpha_max", "#c00"}};
  doc.begin_group("panel-steering");
  pa.draw(doc);
  doc.end_group();

  PlotPanel py;
  py.area = {0, y0 + 2 * panel_h, W, panel_h};
  py.title = "(d) Truck and trailer yaw, final desired heading";
  py.x_label = "t [s]";
  py.y_label = "yaw [deg]";
  py.series = {beta, delta};
  py.bands = bands;
  if (!plan.maneuvers.empty() && !plan.maneuvers.back().samples.empty()) {
    const double goal = plan.maneuvers.back().samples.back().delta;
    const double at = run.driven.empty() ? goal : unwrap_next(ud, goal);
    py.hlines = {{at * kRadToDeg, "final desired heading", c::kFinalHeading}};
  }
  doc.begin_group("panel-yaw");
  py.draw(doc);
  doc.end_group();

  return doc.str();
}

}  // namespace dockpilot::io

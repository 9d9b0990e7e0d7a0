#include "io/SimulationSvg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot::io {

using svg::format_fixed;
using svg::kRadToDeg;
using svg::PlotPanel;
using svg::Series;
using svg::Style;
using svg::Vec2;

namespace {

const char* kPathColour = "#7f7f7f";
const char* kTruckColour = "#1f77b4";
const char* kTrailerColour = "#d62728";
const char* kRefColour = "#2ca02c";

}  // namespace

std::vector<Vec2> footprint_points(double x, double y, double yaw, const Footprint& f) {
  std::vector<Vec2> out;
  for (const Point2& p : dockpilot::footprint_corners(x, y, yaw, f)) out.push_back({p.x, p.y});
  return out;
}

std::string simulation_svg(const SimulationInput& in, const SimulationResult& r) {
  const VehicleParams& v = in.vehicle;
  const double W = 1100.0, path_h = 560.0, panel_h = 210.0, header = 56.0;
  svg::SvgDocument doc(W, header + path_h + 3 * panel_h + 10.0);
  doc.background("#fafafa");

  // Header: what ran and how it ended.
  const auto& m = r.metrics;
  doc.text({16, 24},
           std::string("dockpilot simulate: ") + controller_type_name(in.controller.type) + ", " +
               direction_name(in.direction) + " at " + format_fixed(in.speed, 2) + " m/s, " +
               in.path_type + " path " + format_fixed(in.path.length(), 1) + " m",
           {15.0, "#111", svg::Anchor::Start, true});
  doc.text({16, 44},
           std::string("status ") + to_string(r.status) + ", T " + format_fixed(m.duration, 1) +
               " s, IAE_lat " + format_fixed(m.iae_lat, 2) + " m s, MAE_lat " +
               format_fixed(m.mae_lat, 3) + " m, MO_lat " + format_fixed(m.mo_lat, 3) +
               " m, ef_lat " + format_fixed(m.ef_lat, 3) + " m, ef_beta " +
               format_fixed(m.ef_beta * kRadToDeg, 2) + " deg, ef_delta " +
               format_fixed(m.ef_delta * kRadToDeg, 2) + " deg",
           {12.0, "#333"});

  // Traces in the world frame.
  Series path_s{"reference path", kPathColour, {}, 2.0, "6 4", false};
  for (const auto& p : in.path.samples()) path_s.points.push_back({p.x, p.y});
  Series truck_s{"truck rear axle", kTruckColour, {}, 1.6, "", false};
  Series trailer_s{"trailer axle", kTrailerColour, {}, 1.6, "", false};
  std::vector<TrailerAxleState> trailer_states;
  for (const auto& p : r.trajectory) {
    const TrailerAxleState t = to_trailer_axle(p.state, v);
    trailer_states.push_back(t);
    truck_s.points.push_back({p.state.x, p.state.y});
    trailer_s.points.push_back({t.x, t.y});
  }

  // Bounds: traces plus the footprints (they stick out by up to a trailer length).
  svg::Bounds b = svg::Bounds::of(path_s.points);
  for (const auto& p : truck_s.points) b.include(p);
  for (const auto& p : trailer_s.points) b.include(p);
  b = b.padded(0.5 * v.trailer.length * 0.6 + 2.0);

  PlotPanel world;
  world.area = {0, header, W, path_h};
  world.title = "Path and traces (world frame, m)";
  world.x_label = "x [m]";
  world.y_label = "y [m]";
  world.equal_aspect = true;
  world.bounds = b;
  world.series = {path_s, truck_s, trailer_s};
  const svg::ViewTransform view = world.draw(doc);

  // Footprints at evenly spaced times, start and end included, drawn over the traces.
  const std::size_t n = r.trajectory.size();
  const int k = in.output.footprints;
  if (n > 0 && k > 0) {
    const std::string clip = doc.add_clip_rect(view.screen());
    doc.begin_group("footprints", nullptr, clip);
    for (int i = 0; i < k; ++i) {
      const std::size_t idx = k == 1 ? n - 1 : (n - 1) * static_cast<std::size_t>(i) / (k - 1);
      const auto& p = r.trajectory[idx];
      const auto& t = trailer_states[idx];
      const double op = 0.25 + 0.6 * (k == 1 ? 1.0 : static_cast<double>(i) / (k - 1));
      doc.polygon(view, footprint_points(t.x, t.y, t.delta, v.trailer),
                  Style::filled(kTrailerColour, "#5a0d0d", 0.8, 0.25 * op));
      doc.polygon(view, footprint_points(p.state.x, p.state.y, p.state.beta, v.truck),
                  Style::filled(kTruckColour, "#0b3050", 0.8, 0.3 * op));
      doc.circle(view, {t.x, t.y}, 2.5, Style::filled(kTrailerColour));
      doc.circle(view, {p.state.x, p.state.y}, 2.5, Style::filled(kTruckColour));
      char label[32];
      std::snprintf(label, sizeof label, "t=%.1fs", p.t);
      const Vec2 at = view.to_screen({p.state.x, p.state.y});
      doc.text({at.x + 5, at.y - 5}, label, {9.0, "#333"});
    }
    // Path start and end.
    const auto& s0 = in.path.samples().front();
    const auto& s1 = in.path.samples().back();
    doc.circle(view, {s0.x, s0.y}, 4.0, Style::filled("none", kRefColour, 2.0));
    doc.circle(view, {s1.x, s1.y}, 4.0, Style::filled(kRefColour));
    const Vec2 e = view.to_screen({s1.x, s1.y});
    doc.text({e.x + 6, e.y + 12}, "path end", {10.0, kRefColour});
    doc.end_group();
  }

  // Time panels.
  const double y0 = header + path_h;
  Series elat{"e_lat", "#9467bd", {}, 1.5, "", false};
  Series steer{"steering (actual)", kTruckColour, {}, 1.5, "", false};
  Series steer_cmd{"steering command", "#ff7f0e", {}, 1.0, "3 2", false};
  Series gamma{"gamma", kTrailerColour, {}, 1.5, "", false};
  Series gamma_ref{"gamma_ref", kRefColour, {}, 1.0, "3 2", false};
  for (const auto& p : r.trajectory) {
    elat.points.push_back({p.t, p.lateral_error});
    steer.points.push_back({p.t, p.steering * kRadToDeg});
    steer_cmd.points.push_back({p.t, p.steering_cmd * kRadToDeg});
    gamma.points.push_back({p.t, p.gamma * kRadToDeg});
    if (in.direction == Direction::Reverse)
      gamma_ref.points.push_back({p.t, p.gamma_ref * kRadToDeg});
  }

  PlotPanel pe;
  pe.area = {0, y0, W, panel_h};
  pe.title = "Lateral error at the guidance point (" +
             std::string(in.direction == Direction::Reverse ? "trailer axle" : "truck rear axle") +
             ")";
  pe.x_label = "t [s]";
  pe.y_label = "e_lat [m]";
  pe.series = {elat};
  pe.hlines = {{0.1, "+0.1 m", "#aaa"}, {-0.1, "-0.1 m", "#aaa"}};
  pe.draw(doc);

  PlotPanel pa;
  pa.area = {0, y0 + panel_h, W, panel_h};
  pa.title = "Steering angle";
  pa.x_label = "t [s]";
  pa.y_label = "alpha [deg]";
  pa.series = {steer_cmd, steer};
  pa.hlines = {{v.alpha_max * kRadToDeg, "+alpha_max", "#c00"},
               {-v.alpha_max * kRadToDeg, "-alpha_max", "#c00"}};
  pa.draw(doc);

  PlotPanel pg;
  pg.area = {0, y0 + 2 * panel_h, W, panel_h};
  pg.title = "Hitch angle";
  pg.x_label = "t [s]";
  pg.y_label = "gamma [deg]";
  pg.series = {gamma};
  if (!gamma_ref.points.empty()) pg.series.push_back(gamma_ref);
  pg.hlines = {{v.gamma_max * kRadToDeg, "+gamma_max", "#c00"},
               {-v.gamma_max * kRadToDeg, "-gamma_max", "#c00"}};
  pg.draw(doc);

  return doc.str();
}

}  // namespace dockpilot::io

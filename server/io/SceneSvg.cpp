#include "io/SceneSvg.hpp"

#include <algorithm>
#include <cmath>

#include "io/ScenarioJson.hpp"
#include "io/SvgWriter.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {

namespace {

using svg::Vec2;

template <typename Points>
std::vector<Vec2> vec(const Points& pts) {
  std::vector<Vec2> out;
  for (const auto& p : pts) out.push_back({p.x, p.y});
  return out;
}

std::string fmt1(double v) {
  return svg::format_number(v, 1);
}

}  // namespace

const char* obstacle_colour(ObstacleType t) {
  switch (t) {
    case ObstacleType::Pedestrian:
      return "#d62728";
    case ObstacleType::Bicycle:
      return "#ff7f0e";
    case ObstacleType::Car:
      return "#1f77b4";
    case ObstacleType::Truck:
      return "#9467bd";
    case ObstacleType::Generic:
      return "#7f7f7f";
  }
  return "#7f7f7f";
}

void draw_scene(svg::SvgDocument& doc, const svg::ViewTransform& view, const Scenario& s,
                const SceneSvgOptions& opt) {
  const double k = view.scale_x();  // px per metre
  // Workspace.
  const std::vector<Vec2> ws = {{s.workspace.x_min, s.workspace.y_min},
                                {s.workspace.x_max, s.workspace.y_min},
                                {s.workspace.x_max, s.workspace.y_max},
                                {s.workspace.x_min, s.workspace.y_max}};
  doc.polygon(view, ws, svg::Style::filled("#f3f6f0", "#2ca02c", 2.0));

  // Occupancy: one rectangle per run of occupied cells in a row.
  if (s.grid) {
    const auto& g = *s.grid;
    svg::Style occ = svg::Style::filled("#c9a227");
    doc.begin_group("occupancy", &occ);
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width;) {
        if (!g.occupied(c, r)) {
          ++c;
          continue;
        }
        int e = c;
        while (e < g.width && g.occupied(e, r)) ++e;
        const Vec2 tl =
            view.to_screen({g.origin_x + c * g.resolution, g.origin_y + (r + 1) * g.resolution});
        const Vec2 br =
            view.to_screen({g.origin_x + e * g.resolution, g.origin_y + r * g.resolution});
        // A hair wider than the cell so that neighbouring runs leave no anti-aliasing seams.
        doc.rect({tl.x, tl.y, br.x - tl.x + 0.3, br.y - tl.y + 0.3}, svg::Style::filled("#c9a227"));
        c = e;
      }
    }
    doc.end_group();
  }

  // Slots.
  for (const auto& sl : s.slots) {
    const bool target = sl.id == s.target_slot;
    const auto c = slot_corners(sl);
    doc.polygon(view, vec(c),
                target ? svg::Style::filled("#d8f5d0", "#1a9e1a", 3.0)
                       : svg::Style{"#888888", 1.2, "none", 1.0, "6 4", ""});
    // Id just outside the entrance, on the centre line (parked vehicles fill the slot).
    const double d = sl.depth - sl.back_offset + 1.6;
    const Vec2 at = view.to_screen(
        {sl.pose.x + d * std::cos(sl.pose.yaw), sl.pose.y + d * std::sin(sl.pose.yaw)});
    svg::TextStyle ts;
    ts.size = 12;
    ts.anchor = svg::Anchor::Middle;
    ts.bold = target;
    ts.fill = target ? "#137a13" : "#555";
    doc.text({at.x, at.y + 4}, sl.id, ts);
    // Final trailer-axle pose.
    const Vec2 p = view.to_screen({sl.pose.x, sl.pose.y});
    doc.circle(p, 2.5, svg::Style::filled(target ? "#137a13" : "#888"));
  }
  if (opt.target_ghost) {
    for (const auto& sl : s.slots) {
      if (sl.id != s.target_slot) continue;
      const TrailerAxleState fin{sl.pose.yaw, sl.pose.yaw, sl.pose.x, sl.pose.y};
      const svg::Style ghost{"#137a13", 1.0, "none", 0.8, "3 3", ""};
      doc.polygon(view, vec(trailer_corners(fin, s.vehicle)), ghost);
      doc.polygon(view, vec(truck_corners(fin, s.vehicle)), ghost);
    }
  }

  // Static obstacles: halo first, then the shape.
  for (const auto& o : s.obstacles) {
    const auto poly = vec(shape_polygon(o.shape));
    const char* col = obstacle_colour(o.type);
    const double m = s.safety.margin(o.type);
    if (m > 0.0) doc.polygon(view, poly, svg::Style::filled(col, col, 2.0 * m * k, 0.18));
    doc.polygon(view, poly, svg::Style::filled(col, "#222", 1.0, 0.85));
  }

  // Moving objects: prediction, ghosts, halo, current shape.
  for (const auto& o : s.dynamic_obstacles) {
    const char* col = obstacle_colour(o.type);
    const double m =
        s.safety.margin(o.type) + (o.prediction.empty() ? s.safety.unpredicted_extra : 0.0);
    std::vector<Vec2> track;
    for (const auto& tp : o.prediction) {
      track.push_back({tp.pose.x, tp.pose.y});
      doc.polygon(view, vec(shape_polygon(o.shape, tp.pose)),
                  svg::Style{col, 0.8, "none", 0.6, "2 2", ""});
    }
    if (track.size() > 1) doc.polyline(view, track, svg::Style::line(col, 2.0, "8 4"));
    for (const auto& tp : o.prediction) {
      doc.circle(view, {tp.pose.x, tp.pose.y}, 2.5, svg::Style::filled(col));
    }
    if (!o.prediction.empty()) {
      const auto& last = o.prediction.back();
      const Vec2 p = view.to_screen({last.pose.x, last.pose.y});
      svg::TextStyle ts;
      ts.size = 10;
      ts.fill = col;
      doc.text({p.x + 5, p.y - 5}, "t=" + fmt1(last.t) + " s", ts);
    }
    const auto poly = vec(shape_polygon(o.shape, o.pose));
    if (m > 0.0) doc.polygon(view, poly, svg::Style::filled(col, col, 2.0 * m * k, 0.18));
    doc.polygon(view, poly, svg::Style::filled(col, "#222", 1.5, 0.95));
    const Vec2 p = view.to_screen({o.pose.x, o.pose.y});
    svg::TextStyle ts;
    ts.size = 10;
    doc.text({p.x + 6, p.y + 12}, o.id, ts);
  }

  // The vehicle at its initial pose: trailer along delta from the trailer axle, truck along beta
  // from the truck rear axle.
  const TrailerAxleState& P = s.initial;
  doc.polygon(view, vec(trailer_corners(P, s.vehicle)),
              svg::Style::filled("#f2b134", "#5a3d00", 1.5, 0.9));
  doc.polygon(view, vec(truck_corners(P, s.vehicle)),
              svg::Style::filled("#e04e39", "#5a0d00", 1.5, 0.9));
  const TruckAxleState T = to_truck_axle(P, s.vehicle);
  const Point2 hitch = hitch_point(T, s.vehicle);
  doc.polyline(view, {{P.x, P.y}, {hitch.x, hitch.y}}, svg::Style::line("#333", 1.2));
  doc.polyline(view, {{T.x, T.y}, {hitch.x, hitch.y}}, svg::Style::line("#333", 1.2));
  doc.circle(view, {P.x, P.y}, 3.0, svg::Style::filled("#000"));
  doc.circle(view, {T.x, T.y}, 3.0, svg::Style::filled("#000"));
  const double front = s.vehicle.truck.length - s.vehicle.truck.rear_overhang;
  doc.polyline(view, {{T.x, T.y}, {T.x + front * std::cos(P.beta), T.y + front * std::sin(P.beta)}},
               svg::Style::line("#fff", 1.5));
}

std::string scene_svg(const Scenario& s, const SceneSvgOptions& opt) {
  svg::Bounds world{s.workspace.x_min, s.workspace.y_min, s.workspace.x_max, s.workspace.y_max};
  if (s.grid) {
    const auto& g = *s.grid;
    world.include({g.origin_x, g.origin_y});
    world.include({g.origin_x + g.width * g.resolution, g.origin_y + g.height * g.resolution});
  }
  world = world.padded(opt.margin_m);
  const double header = 56.0, legend = 30.0;
  const double w = (world.x_max - world.x_min) * opt.px_per_m;
  const double h = (world.y_max - world.y_min) * opt.px_per_m;
  svg::SvgDocument doc(std::max(w, 1000.0), h + header + legend);  // room for the legend
  const svg::ViewTransform view(world, {0.0, header, w, h}, true);
  const double k = view.scale_x();  // px per metre
  doc.background("#ffffff");

  svg::TextStyle title;
  title.size = 16;
  title.bold = true;
  doc.text({10, 22}, s.name.empty() ? std::string("(unnamed scenario)") : s.name, title);
  svg::TextStyle sub;
  sub.size = 12;
  sub.fill = "#555";
  doc.text({10, 42},
           std::string("layout ") + layout_name(s.layout) + " | workspace " +
               fmt1(s.workspace.x_max - s.workspace.x_min) + " x " +
               fmt1(s.workspace.y_max - s.workspace.y_min) + " m | target " + s.target_slot +
               " | " + std::to_string(s.obstacles.size()) + " static, " +
               std::to_string(s.dynamic_obstacles.size()) + " moving objects | 1 m = " + fmt1(k) +
               " px",
           sub);

  draw_scene(doc, view, s, opt);

  // Legend.
  double x = 10;
  const double y = header + h + 20;
  svg::TextStyle ls;
  ls.size = 11;
  for (ObstacleType t : {ObstacleType::Pedestrian, ObstacleType::Bicycle, ObstacleType::Car,
                         ObstacleType::Truck, ObstacleType::Generic}) {
    doc.rect({x, y - 9, 12, 12}, svg::Style::filled(obstacle_colour(t), "#222", 0.8));
    const std::string label =
        std::string(obstacle_type_name(t)) + " (zone " + fmt1(s.safety.margin(t)) + " m)";
    doc.text({x + 16, y + 1}, label, ls);
    x += 24 + 6.2 * static_cast<double>(label.size());
  }
  doc.rect({x, y - 9, 12, 12}, svg::Style::filled("#c9a227"));
  doc.text({x + 16, y + 1}, "occupied", ls);
  return doc.str();
}

}  // namespace dockpilot

// The hard scenario set (ScenarioGenerator::hard_set): scene families the standard set keeps out
// on purpose (its obstacles avoid the funnels and corridors, its slots are 4 m wide, its starts
// face along the dock), plus scenes that no planner can solve.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <numbers>
#include <stdexcept>

#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/planning/Planner.hpp"
#include "dockpilot/planning/PortableRandom.hpp"
#include "dockpilot/scene/ScenarioGenerator.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"
#include "dockpilot/scene/SubSeed.hpp"

namespace dockpilot {

namespace {

constexpr double kPi = std::numbers::pi;

/// A stream of its own per hard case, salted apart from the standard set's sub-seeds.
std::uint64_t hard_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> parts) {
  return sub_seed(seed ^ 0x68617264ULL, parts);  // "hard"
}

struct Rect {
  double x0, y0, x1, y1;
};

/// Every cell the rectangle touches (conservative, like the standard generator).
void fill(OccupancyGrid& g, const Rect& r) {
  const double eps = 1e-9;
  const int c0 =
      std::max(0, static_cast<int>(std::floor((r.x0 - g.origin_x) / g.resolution + eps)));
  const int c1 =
      std::min(g.width, static_cast<int>(std::ceil((r.x1 - g.origin_x) / g.resolution - eps)));
  const int r0 =
      std::max(0, static_cast<int>(std::floor((r.y0 - g.origin_y) / g.resolution + eps)));
  const int r1 =
      std::min(g.height, static_cast<int>(std::ceil((r.y1 - g.origin_y) / g.resolution - eps)));
  for (int row = r0; row < r1; ++row)
    for (int col = c0; col < c1; ++col) g.cells[static_cast<std::size_t>(row) * g.width + col] = 1;
}

/// Frees the cells lying wholly inside the rectangle (carving corridors out of solid ground).
void carve(OccupancyGrid& g, const Rect& r) {
  const double eps = 1e-9;
  const int c0 = std::max(0, static_cast<int>(std::ceil((r.x0 - g.origin_x) / g.resolution - eps)));
  const int c1 =
      std::min(g.width, static_cast<int>(std::floor((r.x1 - g.origin_x) / g.resolution + eps)));
  const int r0 = std::max(0, static_cast<int>(std::ceil((r.y0 - g.origin_y) / g.resolution - eps)));
  const int r1 =
      std::min(g.height, static_cast<int>(std::floor((r.y1 - g.origin_y) / g.resolution + eps)));
  for (int row = r0; row < r1; ++row)
    for (int col = c0; col < c1; ++col) g.cells[static_cast<std::size_t>(row) * g.width + col] = 0;
}

Scenario yard(const ScenarioGeneratorParams& p, Layout layout, double length, double depth) {
  Scenario s;
  s.layout = layout;
  s.vehicle = p.vehicle;
  s.safety = p.safety;
  s.workspace = {0.0, 0.0, length, depth};
  OccupancyGrid g;
  g.resolution = p.resolution;
  g.width = static_cast<int>(std::lround(length / p.resolution));
  g.height = static_cast<int>(std::lround(depth / p.resolution));
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  s.grid = g;
  return s;
}

std::string two(int i) {
  return (i < 10 ? "0" : "") + std::to_string(i);
}

/// A row of `n` slots against the top edge, reversed into heading down (like the standard dock).
void add_row(Scenario& s, double x0, int n, double width, double depth, double back_offset) {
  for (int i = 0; i < n; ++i) {
    ParkingSlot sl;
    sl.id = "D" + two(i + 1);
    sl.pose = {x0 + (i + 0.5) * width, s.workspace.y_max - back_offset, -kPi / 2};
    sl.width = width;
    sl.depth = depth;
    sl.back_offset = back_offset;
    if (i > 0) sl.neighbours.push_back("D" + two(i));
    if (i + 1 < n) sl.neighbours.push_back("D" + two(i + 2));
    s.slots.push_back(sl);
  }
}

/// A trailer (and optionally its tractor) of the scene's own rig parked at `P`.
void park_rig(Scenario& s, const std::string& id, const TrailerAxleState& P, ObstacleType type,
              bool tractor) {
  const VehicleParams& v = s.vehicle;
  const double tc = 0.5 * v.trailer.length - v.trailer.rear_overhang;
  StaticObstacle tr;
  tr.id = "parked_" + id + "_trailer";
  tr.type = type;
  tr.shape = OrientedBox{{P.x + tc * std::cos(P.delta), P.y + tc * std::sin(P.delta), P.delta},
                         v.trailer.length,
                         v.trailer.width};
  s.obstacles.push_back(tr);
  if (!tractor) return;
  const TruckAxleState T = to_truck_axle(P, v);
  const double kc = 0.5 * v.truck.length - v.truck.rear_overhang;
  StaticObstacle tk;
  tk.id = "parked_" + id + "_tractor";
  tk.type = type;
  tk.shape = OrientedBox{{T.x + kc * std::cos(T.beta), T.y + kc * std::sin(T.beta), T.beta},
                         v.truck.length,
                         v.truck.width};
  s.obstacles.push_back(tk);
}

void park_in_slot(Scenario& s, std::size_t i, ObstacleType type, bool tractor, double dy) {
  const ParkingSlot& sl = s.slots[i];
  const double yaw = sl.pose.yaw;
  park_rig(s, sl.id, {yaw, yaw, sl.pose.x - std::sin(yaw) * dy, sl.pose.y + std::cos(yaw) * dy},
           type, tractor);
}

/// Parked rigs in the non-target slots with probability `p_parked`; the target's neighbours are
/// always occupied when `neighbours_full`.
void fill_row(Scenario& s, std::size_t target, PortableRandom& rng, double p_parked,
              ObstacleType type, bool neighbours_full) {
  for (std::size_t i = 0; i < s.slots.size(); ++i) {
    const bool parked = rng.bernoulli(p_parked);
    const bool tractor = rng.bernoulli(0.4);
    const double dy = rng.uniform(-0.1, 0.1);
    if (i == target) continue;
    const bool neighbour = i + 1 == target || i == target + 1;
    if (neighbour && neighbours_full) {
      park_in_slot(s, i, type, tractor, 0.0);  // centred: the gap is exactly the slot's
    } else if (parked) {
      park_in_slot(s, i, type, tractor, dy);
    }
  }
}

void add_box(Scenario& s, const std::string& id, ObstacleType type, double x, double y, double yaw,
             double length, double width) {
  StaticObstacle o;
  o.id = id;
  o.type = type;
  o.shape = OrientedBox{{x, y, yaw}, length, width};
  s.obstacles.push_back(o);
}

TrailerAxleState start(double x, double y, double delta, double gamma) {
  return {wrap_angle(delta + gamma), wrap_angle(delta), x, y};
}

TrailerAxleState parked(const ParkingSlot& sl) {
  return {sl.pose.yaw, sl.pose.yaw, sl.pose.x, sl.pose.y};
}

void target(Scenario& s, std::size_t i) {
  s.target_slot = s.slots[i].id;
}

void expect(Scenario& s, bool feasible, const std::string& kind, const std::string& why) {
  ScenarioExpectation e;
  e.feasible = feasible;
  e.kind = kind;
  e.why = why;
  s.expected = e;
}

/// A few yard obstacles inside `area`, clear of the start and the target slot's funnel, so that
/// the scene is not bare; the deliberate obstacles come from each family.
void scatter(Scenario& s, PortableRandom& rng, int n, const Rect& area) {
  const ParkingSlot* sl = find_slot(s, s.target_slot);
  std::vector<std::vector<Point2>> keep;
  for (const auto& body :
       {truck_corners(s.initial, s.vehicle), trailer_corners(s.initial, s.vehicle)})
    keep.emplace_back(body.begin(), body.end());
  if (sl != nullptr) {
    const auto f = footprint_corners(sl->pose.x, sl->pose.y, sl->pose.yaw,
                                     Footprint{sl->depth + 12.0, sl->width + 6.0, sl->back_offset});
    keep.emplace_back(f.begin(), f.end());
  }
  int placed = 0;
  for (int tries = 0; placed < n && tries < 200; ++tries) {
    const double u = rng.uniform();
    const ObstacleType type = u < 0.4   ? ObstacleType::Pedestrian
                              : u < 0.7 ? ObstacleType::Car
                                        : ObstacleType::Generic;
    const double len = type == ObstacleType::Pedestrian ? 0.6
                       : type == ObstacleType::Car      ? 4.6
                                                        : rng.uniform(1.0, 3.0);
    const double wid = type == ObstacleType::Pedestrian ? 0.6
                       : type == ObstacleType::Car      ? 1.9
                                                        : rng.uniform(1.0, 2.0);
    const OrientedBox b{
        {rng.uniform(area.x0, area.x1), rng.uniform(area.y0, area.y1), rng.uniform(-kPi, kPi)},
        len,
        wid};
    const auto c = box_corners(b);
    const std::vector<Point2> poly(c.begin(), c.end());
    bool ok = true;
    for (const auto& k : keep) ok = ok && polygon_distance(poly, k) > s.safety.margin(type) + 3.0;
    for (const auto& o : s.obstacles)
      ok = ok && polygon_distance(poly, shape_polygon(o.shape)) > 0.5;
    for (const auto& q : poly)
      ok = ok && q.x > s.workspace.x_min + 0.5 && q.x < s.workspace.x_max - 0.5 &&
           q.y > s.workspace.y_min + 0.5 && q.y < s.workspace.y_max - 0.5;
    if (!ok) continue;
    StaticObstacle o;
    o.id = "yard_" + std::to_string(s.obstacles.size() + 1);
    ++placed;
    o.type = type;
    o.shape = b;
    s.obstacles.push_back(o);
  }
}

// ---------------------------------------------------------------- the families
// Each builds variant k from its own stream; the caller checks start and goal and redraws.

/// The standard dock yard (100 m x 60 m, 4 m slots) with obstacles where the standard set never
/// puts them: 5-16 m in front of the target's entrance beside the centre line, and in the
/// corridor between the start and the slot.
void funnel(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Docking, 100.0, 60.0);
  const double x0 = rng.uniform(20.0, 40.0);
  add_row(s, x0, 12, 4.0, 18.0, p.back_offset);
  const std::size_t t = 4 + rng.index(4);
  target(s, t);
  fill_row(s, t, rng, 0.6, ObstacleType::Truck, false);
  const ParkingSlot& sl = s.slots[t];
  const double entrance = s.workspace.y_max - sl.depth;
  const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  const double dx = rng.uniform(25.0, 35.0);
  const double sx = std::clamp(sl.pose.x - side * dx, 16.0, 84.0);
  s.initial = start(sx, rng.uniform(17.0, 23.0), (side > 0 ? 0.0 : kPi) + rng.uniform(-0.1, 0.1),
                    rng.uniform(-0.1, 0.1));
  const double xc = sl.pose.x;
  // In the corridor, between the start and the slot: the straight approach is cut.
  const double mid = 0.5 * (sx + xc);
  switch (k) {
    case 0:
      add_box(s, "funnel_car", ObstacleType::Car, xc + side * rng.uniform(4.8, 6.0),
              entrance - rng.uniform(7.0, 11.0), rng.uniform(-kPi, kPi), 4.6, 1.9);
      add_box(s, "corridor_crate", ObstacleType::Generic, mid, rng.uniform(18.0, 24.0), 0.0, 2.0,
              2.0);
      break;
    case 1:
      add_box(s, "funnel_pedestrian_1", ObstacleType::Pedestrian, xc - rng.uniform(5.0, 6.0),
              entrance - rng.uniform(5.0, 8.0), 0.0, 0.6, 0.6);
      add_box(s, "funnel_pedestrian_2", ObstacleType::Pedestrian, xc + rng.uniform(5.0, 6.0),
              entrance - rng.uniform(9.0, 13.0), 0.0, 0.6, 0.6);
      break;
    case 2:
      add_box(s, "funnel_pillar", ObstacleType::Generic, xc + side * rng.uniform(4.0, 4.6),
              entrance - rng.uniform(10.0, 15.0), 0.0, 1.2, 1.2);
      add_box(s, "corridor_car", ObstacleType::Car, mid, rng.uniform(26.0, 30.0), 0.0, 4.6, 1.9);
      break;
    default:
      // A gate of two crates the rig has to thread.
      for (const double sgn : {-1.0, 1.0})
        add_box(s, sgn < 0 ? "funnel_crate_left" : "funnel_crate_right", ObstacleType::Generic,
                xc + sgn * rng.uniform(5.5, 6.5), entrance - rng.uniform(8.0, 11.0), 0.0, 2.0, 2.0);
      add_box(s, "corridor_van", ObstacleType::Truck, mid, rng.uniform(14.0, 16.0), 0.0, 7.5, 2.5);
      break;
  }
  scatter(s, rng, 2, {2.0, 2.0, 98.0, 10.0});
  expect(s, true, "funnel",
         "obstacles stand in the approach funnel in front of the slot and in the corridor");
}

/// 3.2-3.5 m slots with both neighbours taken by parked trailers. The parked trailers carry the
/// generic 0.3 m zone: with the truck zone (0.5 m) no slot narrower than 2.55 + 2 x 0.5 = 3.55 m
/// could be entered at all.
void narrow_slot(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Docking, 100.0, 60.0);
  const double w = 3.5 - 0.1 * k;
  add_row(s, rng.uniform(25.0, 35.0), 14, w, 18.0, p.back_offset);
  const std::size_t t = 5 + rng.index(4);
  target(s, t);
  fill_row(s, t, rng, 0.6, ObstacleType::Generic, true);
  const ParkingSlot& sl = s.slots[t];
  const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  s.initial = start(std::clamp(sl.pose.x - side * rng.uniform(22.0, 30.0), 16.0, 84.0),
                    rng.uniform(18.0, 24.0), (side > 0 ? 0.0 : kPi) + rng.uniform(-0.1, 0.1),
                    rng.uniform(-0.1, 0.1));
  scatter(s, rng, 2, {2.0, 2.0, 98.0, 10.0});
  const double gap = 0.5 * (w - s.vehicle.trailer.width);
  expect(s, true, "narrow_slot",
         "a " + std::to_string(w).substr(0, 3) + " m slot between parked trailers: " +
             std::to_string(gap).substr(0, 5) + " m each side of the trailer");
}

/// A 140 m x 80 m yard, the row at the far end, the rig at the other facing away from the dock
/// (south or west) with a 0.4 rad hitch angle.
void far_start(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Docking, 140.0, 80.0);
  add_row(s, rng.uniform(84.0, 92.0), 10, 4.0, 18.0, p.back_offset);
  const std::size_t t = 2 + rng.index(6);
  target(s, t);
  fill_row(s, t, rng, 0.6, ObstacleType::Truck, false);
  const double gamma = (k % 2 == 0 ? 0.4 : -0.4);
  if (k < 2) {
    s.initial = start(rng.uniform(15.0, 30.0), rng.uniform(30.0, 36.0),
                      -kPi / 2 + rng.uniform(-0.15, 0.15), gamma);
  } else {
    s.initial = start(rng.uniform(36.0, 46.0), rng.uniform(10.0, 20.0),
                      kPi + rng.uniform(-0.15, 0.15), gamma);
  }
  scatter(s, rng, 2, {45.0, 2.0, 130.0, 10.0});
  scatter(s, rng, 2, {5.0, 50.0, 70.0, 78.0});
  expect(s, true, "far_start",
         "the rig starts far across the yard facing away from the dock with a 0.4 rad hitch "
         "angle");
}

/// The rig of Table 6.8's Pradalier/Astolfi kind: the hitch behind the truck rear axle (H < 0).
void hitch_behind(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  ScenarioGeneratorParams q = p;
  q.vehicle.H = -0.4 - 0.3 * k;
  s = yard(q, Layout::Docking, 100.0, 60.0);
  add_row(s, rng.uniform(20.0, 40.0), 12, 4.0, 18.0, p.back_offset);
  const std::size_t t = 2 + rng.index(8);
  target(s, t);
  fill_row(s, t, rng, 0.6, ObstacleType::Truck, false);
  const ParkingSlot& sl = s.slots[t];
  const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  s.initial = start(std::clamp(sl.pose.x - side * rng.uniform(20.0, 32.0), 16.0, 84.0),
                    rng.uniform(17.0, 25.0), (side > 0 ? 0.0 : kPi) + rng.uniform(-0.2, 0.2),
                    rng.uniform(-0.15, 0.15));
  scatter(s, rng, 3, {2.0, 2.0, 98.0, 10.0});
  expect(s, true, "hitch_behind",
         "hitch " + std::to_string(-q.vehicle.H).substr(0, 3) +
             " m behind the truck rear axle (H < 0): the hitch angle reacts the other way");
}

/// A 16 m trailer (L1 11 m, rear overhang 3.6 m) in 4.5 m x 21 m slots.
void long_trailer(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  ScenarioGeneratorParams q = p;
  q.vehicle.L1 = 11.0;
  q.vehicle.trailer = {16.0, 2.55, 3.6};
  s = yard(q, Layout::Docking, 110.0, 70.0);
  const double back = q.vehicle.trailer.rear_overhang + 0.5;
  add_row(s, rng.uniform(20.0, 40.0), 10, 4.5, 21.0, back);
  const std::size_t t = 2 + rng.index(6);
  target(s, t);
  fill_row(s, t, rng, 0.6, ObstacleType::Truck, false);
  const ParkingSlot& sl = s.slots[t];
  const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  if (k < 2) {
    s.initial = start(std::clamp(sl.pose.x - side * rng.uniform(22.0, 32.0), 20.0, 90.0),
                      rng.uniform(20.0, 28.0), (side > 0 ? 0.0 : kPi) + rng.uniform(-0.15, 0.15),
                      rng.uniform(-0.1, 0.1));
  } else {
    s.initial = start(std::clamp(sl.pose.x - side * rng.uniform(25.0, 35.0), 20.0, 90.0),
                      rng.uniform(20.0, 26.0),
                      (side > 0 ? kPi / 4 : 3 * kPi / 4) + rng.uniform(-0.1, 0.1), 0.0);
  }
  scatter(s, rng, 3, {2.0, 2.0, 108.0, 12.0});
  expect(s, true, "long_trailer", "a 16 m trailer (L1 11 m) in a 21 m deep slot");
}

/// A gap along a kerb between two parked rigs standing in line: the rig must slip the trailer
/// in sideways; the slot's entrance end is blocked by the rig ahead.
void parallel(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Custom, 110.0, 40.0);
  fill(*s.grid, {0.0, 0.0, 110.0, 1.4});  // kerb
  const double gap = 38.0 - 3.0 * k;
  const double closed = rng.uniform(28.0, 36.0);  // x of the gap's west end
  ParkingSlot sl;
  sl.id = "K01";
  sl.width = 3.5;
  sl.depth = gap;
  sl.back_offset = p.back_offset;
  sl.pose = {closed + sl.back_offset, 1.4 + 0.4 + 0.5 * sl.width, 0.0};
  s.slots.push_back(sl);
  target(s, 0);
  const VehicleParams& v = s.vehicle;
  // The rig behind: its tractor's front bumper 0.4 m short of the gap.
  const double front = v.L1 - v.H + v.truck.length - v.truck.rear_overhang;
  park_rig(s, "west", {0.0, 0.0, closed - 0.4 - front, sl.pose.y}, ObstacleType::Truck, true);
  // The rig ahead: its trailer's rear bumper 0.4 m beyond the gap.
  park_rig(s, "east", {0.0, 0.0, closed + gap + 0.4 + v.trailer.rear_overhang, sl.pose.y},
           ObstacleType::Truck, rng.bernoulli(0.5));
  if (k < 2) {
    s.initial = start(closed + gap + rng.uniform(8.0, 14.0), rng.uniform(14.0, 20.0),
                      rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
  } else {
    s.initial = start(closed - rng.uniform(4.0, 8.0), rng.uniform(14.0, 20.0),
                      rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
  }
  expect(s, true, "parallel",
         "parallel parking: a " + std::to_string(static_cast<int>(gap)) +
             " m gap along the kerb between two parked rigs");
}

/// Solid ground with an L-shaped corridor carved out: east along the bottom, a 90 degree kink
/// to the north, then the dock yard at the top.
void kinked_corridor(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Maze, 120.0, 90.0);
  std::fill(s.grid->cells.begin(), s.grid->cells.end(), std::uint8_t{1});
  const double w1 = 16.0 + 2.0 * k + rng.uniform(-0.5, 0.5);
  const double w2 = w1 + 2.0;
  const double xb = rng.uniform(58.0, 64.0);
  carve(*s.grid, {0.0, 4.0, xb + w2, 4.0 + w1});  // east leg
  carve(*s.grid, {xb, 4.0, xb + w2, 56.0});       // north leg
  carve(*s.grid, {40.0, 50.0, 120.0, 90.0});      // the dock yard
  add_row(s, 56.0, 12, 4.0, 18.0, p.back_offset);
  const std::size_t t = 3 + rng.index(6);
  target(s, t);
  fill_row(s, t, rng, 0.5, ObstacleType::Truck, false);
  s.initial = start(rng.uniform(16.0, 24.0), 4.0 + 0.5 * w1 + rng.uniform(-1.0, 1.0),
                    rng.uniform(-0.05, 0.05), 0.0);
  expect(s, true, "kinked_corridor",
         "a " + std::to_string(static_cast<int>(w1)) +
             " m corridor with a 90 degree kink between the start and the dock yard");
}

/// The start inside a U of walls whose opening faces away from the slot: the way out leads
/// away from the goal first.
void bug_trap(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Docking, 100.0, 80.0);
  add_row(s, 48.0, 12, 4.0, 18.0, p.back_offset);
  const std::size_t t = 3 + rng.index(6);
  target(s, t);
  fill_row(s, t, rng, 0.5, ObstacleType::Truck, false);
  const double xu = rng.uniform(22.0, 26.0), wi = k == 0 ? 16.0 : 18.0, y0 = 18.0, y1 = y0 + 26.0;
  fill(*s.grid, {xu - 0.5 * wi - 1.0, y0, xu - 0.5 * wi, y1 + 1.0});        // west arm
  fill(*s.grid, {xu + 0.5 * wi, y0, xu + 0.5 * wi + 1.0, y1 + 1.0});        // east arm
  fill(*s.grid, {xu - 0.5 * wi - 1.0, y1, xu + 0.5 * wi + 1.0, y1 + 1.0});  // closed end
  if (k < 2) {  // facing the closed end, i.e. the dock
    s.initial = start(xu + rng.uniform(-1.0, 1.0), y0 + rng.uniform(5.0, 6.0),
                      kPi / 2 + rng.uniform(-0.08, 0.08), 0.0);
  } else {  // facing the opening
    s.initial = start(xu + rng.uniform(-1.0, 1.0), y1 - rng.uniform(5.0, 6.0),
                      -kPi / 2 + rng.uniform(-0.08, 0.08), 0.0);
  }
  expect(s, true, "bug_trap", "the start stands in a U of walls that opens away from the slot");
}

/// Scenes without a solution; the reason is geometric and checkable (tests/io/HardSetTest.cpp).
void infeasible(Scenario& s, PortableRandom& rng, int k, const ScenarioGeneratorParams& p) {
  s = yard(p, Layout::Docking, 100.0, 60.0);
  add_row(s, rng.uniform(20.0, 40.0), 12, 4.0, 18.0, p.back_offset);
  const std::size_t t = 3 + rng.index(6);
  target(s, t);
  fill_row(s, t, rng, 0.5, ObstacleType::Truck, false);
  ParkingSlot& sl = s.slots[t];
  const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  s.initial = start(std::clamp(sl.pose.x - side * rng.uniform(22.0, 30.0), 16.0, 84.0),
                    rng.uniform(18.0, 24.0), (side > 0 ? 0.0 : kPi) + rng.uniform(-0.1, 0.1),
                    rng.uniform(-0.1, 0.1));
  const double xl = sl.pose.x - 0.5 * sl.width, xr = sl.pose.x + 0.5 * sl.width;
  const double entrance = s.workspace.y_max - sl.depth, top = s.workspace.y_max;
  switch (k) {
    case 0:
    case 1: {
      // Bay walls on both sides and a wall across the entrance (k = 1: a few metres out, a
      // closed forecourt): the slot's free cells are cut off from the start's.
      const double front = k == 0 ? entrance - 0.4 : entrance - rng.uniform(4.0, 8.0);
      fill(*s.grid, {xl - 0.2, front, xl + 0.2, top});
      fill(*s.grid, {xr - 0.2, front, xr + 0.2, top});
      fill(*s.grid, {xl - 0.2, front - 0.4, xr + 0.2, front});
      // The neighbours' rigs would stand in the walls.
      std::erase_if(s.obstacles, [&](const StaticObstacle& o) {
        const auto poly = shape_polygon(o.shape);
        return polygon_distance(poly, {{xl - 0.2, front - 0.4},
                                       {xr + 0.2, front - 0.4},
                                       {xr + 0.2, top},
                                       {xl - 0.2, top}}) < 1.0;
      });
      expect(s, false, "walled_slot",
             k == 0 ? "a wall closes the slot's entrance between its bay walls"
                    : "the slot and its forecourt are walled in");
      break;
    }
    case 2:
    case 3: {
      sl.width = k == 2 ? 2.4 : 2.5;
      const double a = sl.pose.x - 0.5 * sl.width, b = sl.pose.x + 0.5 * sl.width;
      fill(*s.grid, {a - 0.4, entrance, a, top});
      fill(*s.grid, {b, entrance, b + 0.4, top});
      std::erase_if(s.obstacles, [&](const StaticObstacle& o) {
        return polygon_distance(
                   shape_polygon(o.shape),
                   {{a - 1.5, entrance}, {b + 1.5, entrance}, {b + 1.5, top}, {a - 1.5, top}}) <
               0.5;
      });
      expect(s, false, "too_narrow",
             "the slot between its bay walls is " + std::to_string(sl.width).substr(0, 3) +
                 " m wide, narrower than the 2.55 m trailer");
      break;
    }
    case 4:
    case 5: {
      // A closed ring of walls 2-4 m around the start's footprints.
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const auto& body :
           {truck_corners(s.initial, s.vehicle), trailer_corners(s.initial, s.vehicle)}) {
        for (const auto& q : body) {
          x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x),
          y1 = std::max(y1, q.y);
        }
      }
      const double m = rng.uniform(2.0, 4.0);
      x0 -= m, y0 -= m, x1 += m, y1 += m;
      fill(*s.grid, {x0 - 1.0, y0 - 1.0, x1 + 1.0, y0});
      fill(*s.grid, {x0 - 1.0, y1, x1 + 1.0, y1 + 1.0});
      fill(*s.grid, {x0 - 1.0, y0 - 1.0, x0, y1 + 1.0});
      fill(*s.grid, {x1, y0 - 1.0, x1 + 1.0, y1 + 1.0});
      expect(s, false, "enclosed_start", "the start is enclosed by a closed ring of walls");
      break;
    }
    default: {
      park_in_slot(s, t, ObstacleType::Truck, false, rng.uniform(-0.1, 0.1));
      s.obstacles.back().id = "parked_" + sl.id + "_intruder";
      expect(s, false, "slot_taken", "a parked trailer stands in the target slot");
      break;
    }
  }
}

/// Start and goal the planners can stand in: exact geometry and their own checker agree.
bool ends_free(const Scenario& s) {
  const ParkingSlot* sl = find_slot(s, s.target_slot);
  if (sl == nullptr) return false;
  const ExactCollisionReference ref(s);
  const TwoLevelCollisionChecker chk(s);
  for (const TrailerAxleState& P : {s.initial, parked(*sl)}) {
    const TruckAxleState T = to_truck_axle(P, s.vehicle);
    if (ref.exact_collides(T) || !chk.is_valid(T)) return false;
  }
  // And not hard by accident: the start has room to move (0.5 m beyond every zone).
  return footprint_clear(s, s.initial, 0.5);
}

}  // namespace

std::vector<GeneratedCase> ScenarioGenerator::hard_set(std::uint64_t seed,
                                                       const ScenarioGeneratorParams& base) {
  using Maker = void (*)(Scenario&, PortableRandom&, int, const ScenarioGeneratorParams&);
  const struct {
    const char* kind;
    int count;
    Maker make;
  } kinds[] = {{"funnel", 4, funnel},
               {"narrow_slot", 4, narrow_slot},
               {"far_start", 4, far_start},
               {"hitch_behind", 3, hitch_behind},
               {"long_trailer", 3, long_trailer},
               {"parallel", 3, parallel},
               {"kinked_corridor", 3, kinked_corridor},
               {"bug_trap", 3, bug_trap},
               {"infeasible", 7, infeasible}};
  std::vector<GeneratedCase> out;
  std::map<std::string, int> serial;  // per kind: the infeasible family has several
  for (std::uint64_t f = 0; f < std::size(kinds); ++f) {
    for (int k = 0; k < kinds[f].count; ++k) {
      GeneratedCase c;
      bool ok = false;
      for (std::uint64_t attempt = 0; attempt < 200 && !ok; ++attempt) {
        PortableRandom rng(hard_seed(seed, {f, static_cast<std::uint64_t>(k), attempt}));
        c.scenario = Scenario{};
        kinds[f].make(c.scenario, rng, k, base);
        const bool feasible = c.scenario.expected && c.scenario.expected->feasible;
        // Infeasible scenes keep a free start unless the start itself is the point; the
        // slot may be blocked.
        if (feasible) {
          ok = ends_free(c.scenario);
        } else {
          const TruckAxleState T = to_truck_axle(c.scenario.initial, c.scenario.vehicle);
          ok = !ExactCollisionReference(c.scenario).exact_collides(T) &&
               TwoLevelCollisionChecker(c.scenario).is_valid(T);
        }
      }
      if (!ok)
        throw std::logic_error(std::string("hard_set: no valid ") + kinds[f].kind + " scene");
      const std::string kind = c.scenario.expected->kind;
      c.name = "hard_s" + std::to_string(seed) + "_" + kind + "_" + std::to_string(++serial[kind]);
      c.scenario.name = c.name + " (target " + c.scenario.target_slot + ")";
      out.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace dockpilot

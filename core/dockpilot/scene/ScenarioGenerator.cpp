#include "dockpilot/scene/ScenarioGenerator.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/planning/PortableRandom.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"
#include "dockpilot/scene/SubSeed.hpp"

namespace dockpilot {

namespace {

constexpr double kPi = std::numbers::pi;

struct Rect {
  double x0, y0, x1, y1;
};

std::vector<Point2> poly_of(const Rect& r) {
  return {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
}

template <std::size_t N>
std::vector<Point2> poly_of(const std::array<Point2, N>& a) {
  return {a.begin(), a.end()};
}

void fill(OccupancyGrid& g, const Rect& r) {
  // Every cell the rectangle touches (conservative rasterisation).
  const double eps = 1e-9;
  const int c0 =
      std::max(0, static_cast<int>(std::floor((r.x0 - g.origin_x) / g.resolution + eps)));
  const int c1 =
      std::min(g.width, static_cast<int>(std::ceil((r.x1 - g.origin_x) / g.resolution - eps)));
  const int r0 =
      std::max(0, static_cast<int>(std::floor((r.y0 - g.origin_y) / g.resolution + eps)));
  const int r1 =
      std::min(g.height, static_cast<int>(std::ceil((r.y1 - g.origin_y) / g.resolution - eps)));
  for (int row = r0; row < r1; ++row) {
    for (int col = c0; col < c1; ++col) g.cells[static_cast<std::size_t>(row) * g.width + col] = 1;
  }
}

/// No occupied cell within `clearance` of the polygon.
bool grid_clear(const OccupancyGrid& g, const std::vector<Point2>& poly, double clearance) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : poly) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const double m = clearance + g.resolution;
  const int c0 = std::max(0, static_cast<int>(std::floor((x0 - m - g.origin_x) / g.resolution)));
  const int c1 =
      std::min(g.width - 1, static_cast<int>(std::floor((x1 + m - g.origin_x) / g.resolution)));
  const int r0 = std::max(0, static_cast<int>(std::floor((y0 - m - g.origin_y) / g.resolution)));
  const int r1 =
      std::min(g.height - 1, static_cast<int>(std::floor((y1 + m - g.origin_y) / g.resolution)));
  for (int row = r0; row <= r1; ++row) {
    for (int col = c0; col <= c1; ++col) {
      if (!g.occupied(col, row)) continue;
      const double cx = g.origin_x + col * g.resolution, cy = g.origin_y + row * g.resolution;
      const Rect cell{cx, cy, cx + g.resolution, cy + g.resolution};
      if (polygon_distance(poly, poly_of(cell)) <= clearance) return false;
    }
  }
  return true;
}

bool body_clear(const Scenario& s, const std::vector<Point2>& body, double c) {
  const Workspace& w = s.workspace;
  for (const auto& p : body) {
    if (p.x < w.x_min + c || p.x > w.x_max - c || p.y < w.y_min + c || p.y > w.y_max - c) {
      return false;
    }
  }
  for (const auto& o : s.obstacles) {
    if (polygon_distance(body, shape_polygon(o.shape)) <= s.safety.margin(o.type) + c) return false;
  }
  for (const auto& o : s.dynamic_obstacles) {
    const double m =
        s.safety.margin(o.type) + (o.prediction.empty() ? s.safety.unpredicted_extra : 0.0);
    if (polygon_distance(body, shape_polygon(o.shape, o.pose)) <= m + c) return false;
  }
  return !s.grid || grid_clear(*s.grid, body, c);
}

TrailerAxleState parked_state(const ParkingSlot& sl) {
  return {sl.pose.yaw, sl.pose.yaw, sl.pose.x, sl.pose.y};
}

/// Region in front of a slot's entrance (and the slot itself) kept free of obstacles: `ahead`
/// metres out from the entrance, `half_width` either side of the centre line.
std::vector<Point2> funnel(const ParkingSlot& sl, double ahead, double half_width) {
  return poly_of(footprint_corners(sl.pose.x, sl.pose.y, sl.pose.yaw,
                                   Footprint{sl.depth + ahead, 2.0 * half_width, sl.back_offset}));
}

/// Family-level geometry shared by all its cases.
struct Family {
  Layout layout = Layout::Custom;
  std::string tag;
  Scenario base;                             ///< workspace, grid, slots, vehicle, zones
  std::vector<std::vector<Point2>> keepout;  ///< driving corridors, always obstacle-free
  std::vector<Rect> obstacle_areas;          ///< where random obstacles may go
  std::vector<std::size_t> candidate_pool;   ///< slot indices that may be targets
  double funnel_ahead = 26.0, funnel_half_width = 12.0;
  // Layout specifics.
  double lane_x0 = 0.0, lane_x1 = 0.0;  ///< construction lane
  std::vector<double> corridor_mid;     ///< maze corridors (x of the middle)
  double first_corridor_x1 = 0.0;
};

class Builder {
 public:
  explicit Builder(const ScenarioGeneratorParams& p) : p_(p) {}

  Family family(Layout layout, std::uint64_t seed) const {
    PortableRandom rng(sub_seed(seed, {static_cast<std::uint64_t>(layout), 0}));
    Family f;
    f.layout = layout;
    f.base.layout = layout;
    f.base.vehicle = p_.vehicle;
    f.base.safety = p_.safety;
    switch (layout) {
      case Layout::Docking:
        docking_base(f, rng);
        break;
      case Layout::ConstructionSite:
        construction_base(f, rng);
        break;
      case Layout::Maze:
        maze_base(f, rng);
        break;
      case Layout::Custom:
        throw std::invalid_argument("ScenarioGenerator: Custom is not a layout");
    }
    return f;
  }

  TrailerAxleState pose(const Family& f, std::uint64_t seed, int i) const {
    PortableRandom rng(
        sub_seed(seed, {static_cast<std::uint64_t>(f.layout), 1, static_cast<std::uint64_t>(i)}));
    for (int attempt = 0; attempt < 5000; ++attempt) {
      const TrailerAxleState P = draw_pose(f, rng);
      if (std::abs(hitch_angle(P.beta, P.delta)) > p_.vehicle.gamma_max) continue;
      const auto tr = poly_of(trailer_corners(P, f.base.vehicle));
      const auto tk = poly_of(truck_corners(P, f.base.vehicle));
      if (!body_clear(f.base, tr, p_.start_clearance + 1.0) ||
          !body_clear(f.base, tk, p_.start_clearance + 1.0)) {
        continue;
      }
      bool off_slots = true;
      for (const auto& sl : f.base.slots) {
        const auto sp = poly_of(slot_corners(sl));
        off_slots = off_slots && polygon_distance(tr, sp) > 2.0 && polygon_distance(tk, sp) > 2.0;
      }
      if (off_slots) return P;
    }
    throw std::logic_error("ScenarioGenerator: no free initial pose found");
  }

  /// One environment configuration for pose P: the scene (target unset) and its candidates.
  Scenario environment(const Family& f, const TrailerAxleState& P, std::uint64_t seed, int i, int j,
                       std::vector<std::string>& candidates) const {
    for (int attempt = 0; attempt < 100; ++attempt) {
      PortableRandom rng(
          sub_seed(seed, {static_cast<std::uint64_t>(f.layout), 2, static_cast<std::uint64_t>(i),
                          static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(attempt)}));
      Scenario s = f.base;
      s.initial = P;
      // Target candidates: distinct slots from the pool.
      std::vector<std::size_t> pool = f.candidate_pool;
      const std::size_t k =
          std::min<std::size_t>(static_cast<std::size_t>(p_.slot_choices), pool.size());
      for (std::size_t a = 0; a < k; ++a) {
        const std::size_t b = a + static_cast<std::size_t>(rng.index(pool.size() - a));
        std::swap(pool[a], pool[b]);
      }
      pool.resize(k);
      std::sort(pool.begin(), pool.end());
      candidates.clear();
      for (std::size_t c : pool) candidates.push_back(s.slots[c].id);

      std::vector<std::vector<Point2>> keep = f.keepout;
      for (std::size_t c : pool)
        keep.push_back(funnel(s.slots[c], f.funnel_ahead, f.funnel_half_width));
      // The initial footprints, grown by 3 m.
      for (const auto& body :
           {poly_of(trailer_corners(P, s.vehicle)), poly_of(truck_corners(P, s.vehicle))}) {
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const auto& q : body) {
          x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x),
          y1 = std::max(y1, q.y);
        }
        keep.push_back(poly_of(Rect{x0 - 3.0, y0 - 3.0, x1 + 3.0, y1 + 3.0}));
      }

      switch (f.layout) {
        case Layout::Docking:
          docking_env(f, s, pool, keep, rng);
          break;
        case Layout::ConstructionSite:
          blocks_env(f, s, keep, rng, 3, true);
          break;
        case Layout::Maze:
          blocks_env(f, s, keep, rng, 3, false);
          break;
        case Layout::Custom:
          break;
      }
      const auto& lp =
          f.layout == Layout::Docking
              ? std::pair{p_.docking.obstacles_min, p_.docking.obstacles_max}
          : f.layout == Layout::Maze
              ? std::pair{p_.maze.obstacles_min, p_.maze.obstacles_max}
              : std::pair{p_.construction.obstacles_min, p_.construction.obstacles_max};
      const int n = lp.first + static_cast<int>(
                                   rng.index(static_cast<std::uint64_t>(lp.second - lp.first + 1)));
      int placed = 0;
      for (int tries = 0; placed < n && tries < 400 * (n + 1); ++tries) {
        if (place_obstacle(f, s, keep, rng, placed)) ++placed;
      }

      // Every case of this environment must start and end collision-free.
      bool ok = footprint_clear(s, P, p_.start_clearance);
      for (std::size_t c : pool)
        ok = ok && footprint_clear(s, parked_state(s.slots[c]), p_.goal_clearance);
      // And for the planners' own checker (its level-1 cover is conservative): a case it calls
      // blocked at the start or in the slot would be unsolvable for them.
      if (ok) {
        const TwoLevelCollisionChecker checker(s);
        ok = checker.is_valid(to_truck_axle(P, s.vehicle));
        for (std::size_t c : pool) {
          ok = ok && checker.is_valid(to_truck_axle(parked_state(s.slots[c]), s.vehicle));
        }
      }
      if (ok) return s;
    }
    throw std::logic_error("ScenarioGenerator: no valid environment found");
  }

 private:
  // ---------------------------------------------------------------- docking station
  void docking_base(Family& f, PortableRandom& rng) const {
    const DockingLayoutParams& d = p_.docking;
    f.tag = "docking";
    Scenario& s = f.base;
    s.workspace = {0.0, 0.0, d.length, d.depth};
    s.grid = grid_for(s.workspace);
    const double row = d.slots * d.slot_width;
    const double x0 = rng.uniform(6.0, std::max(6.0, d.length - 6.0 - row));
    for (int i = 0; i < d.slots; ++i) {
      ParkingSlot sl;
      sl.id = "D" + two(i + 1);
      sl.pose = {x0 + (i + 0.5) * d.slot_width, d.depth - p_.back_offset, -kPi / 2};
      sl.width = d.slot_width;
      sl.depth = d.slot_depth;
      sl.back_offset = p_.back_offset;
      if (i > 0) sl.neighbours.push_back("D" + two(i));
      if (i + 1 < d.slots) sl.neighbours.push_back("D" + two(i + 2));
      s.slots.push_back(sl);
      if (i > 0 && i + 1 < d.slots) f.candidate_pool.push_back(static_cast<std::size_t>(i));
    }
    const double front = d.depth - d.slot_depth;  // y of the slot entrances
    // Driving corridor along the yard.
    f.keepout.push_back(poly_of(Rect{0.0, 13.0, d.length, std::min(29.0, front - 6.0)}));
    f.obstacle_areas = {Rect{1.0, 1.0, d.length - 1.0, 11.0},
                        Rect{1.0, std::min(29.0, front - 6.0) + 1.0, d.length - 1.0, front - 0.5},
                        Rect{1.0, front, x0 - 1.0, d.depth - 1.0},
                        Rect{x0 + row + 1.0, front, d.length - 1.0, d.depth - 1.0}};
    f.first_corridor_x1 = x0;  // row start, for the building wings
    f.lane_x1 = x0 + row;
  }

  void docking_env(const Family& f, Scenario& s, const std::vector<std::size_t>& targets,
                   std::vector<std::vector<Point2>>& keep, PortableRandom& rng) const {
    const DockingLayoutParams& d = p_.docking;
    // Building wings beside the row.
    const double x0 = f.first_corridor_x1, x1 = f.lane_x1;
    if (rng.bernoulli(0.5) && x0 > 8.0) {
      const Rect r{0.0, d.depth - rng.uniform(6.0, 14.0), x0 - rng.uniform(2.5, 5.0), d.depth};
      if (clear_of(keep, poly_of(r), 0.5)) fill(*s.grid, r);
    }
    if (rng.bernoulli(0.5) && d.length - x1 > 8.0) {
      const Rect r{x1 + rng.uniform(2.5, 5.0), d.depth - rng.uniform(6.0, 14.0), d.length, d.depth};
      if (clear_of(keep, poly_of(r), 0.5)) fill(*s.grid, r);
    }
    // Parked trailers (some with their tractor) in the other slots.
    for (std::size_t i = 0; i < s.slots.size(); ++i) {
      const bool target = std::find(targets.begin(), targets.end(), i) != targets.end();
      const bool parked = rng.bernoulli(d.p_parked);
      const bool tractor = rng.bernoulli(d.p_tractor);
      const double dy = rng.uniform(-0.15, 0.15), dyaw = rng.uniform(-0.02, 0.02);
      if (target || !parked) continue;
      const ParkingSlot& sl = s.slots[i];
      const double yaw = sl.pose.yaw + dyaw;
      const double c = std::cos(sl.pose.yaw), sn = std::sin(sl.pose.yaw);
      // Lateral offset across the slot.
      const TrailerAxleState P{yaw, yaw, sl.pose.x - sn * dy, sl.pose.y + c * dy};
      const VehicleParams& v = s.vehicle;
      const double tc = 0.5 * v.trailer.length - v.trailer.rear_overhang;
      StaticObstacle tr;
      tr.id = "parked_" + sl.id + "_trailer";
      tr.type = ObstacleType::Truck;
      tr.shape = OrientedBox{{P.x + tc * std::cos(yaw), P.y + tc * std::sin(yaw), yaw},
                             v.trailer.length,
                             v.trailer.width};
      s.obstacles.push_back(tr);
      if (tractor) {
        const TruckAxleState T = to_truck_axle(P, v);
        const double kc = 0.5 * v.truck.length - v.truck.rear_overhang;
        StaticObstacle tk;
        tk.id = "parked_" + sl.id + "_tractor";
        tk.type = ObstacleType::Truck;
        tk.shape = OrientedBox{{T.x + kc * std::cos(yaw), T.y + kc * std::sin(yaw), yaw},
                               v.truck.length,
                               v.truck.width};
        s.obstacles.push_back(tk);
      }
    }
  }

  // ---------------------------------------------------------------- construction site
  void construction_base(Family& f, PortableRandom& rng) const {
    const ConstructionLayoutParams& c = p_.construction;
    f.tag = "construction";
    Scenario& s = f.base;
    s.workspace = {0.0, 0.0, c.length, c.depth};
    s.grid = grid_for(s.workspace);
    const double W = rng.uniform(c.lane_width_min, c.lane_width_max);
    const double xl = rng.uniform(15.0, std::max(15.0, c.length - c.bay_depth - W - 4.0));
    const double xe = xl + W;
    const double span = c.bays * c.bay_width;
    const double yb =
        rng.uniform(c.road_width + 20.0, std::max(c.road_width + 20.0, c.depth - 4.0 - span));
    f.lane_x0 = xl;
    f.lane_x1 = xe;
    OccupancyGrid& g = *s.grid;
    fill(g, Rect{0.0, c.road_width, xl, c.depth});
    fill(g, Rect{xe, c.road_width, c.length, yb});
    fill(g, Rect{xe, yb + span, c.length, c.depth});
    fill(g, Rect{xe + c.bay_depth, yb, c.length, yb + span});
    for (int i = 0; i < c.bays; ++i) {
      ParkingSlot sl;
      sl.id = "B" + std::to_string(i + 1);
      // Closed edge at the far end of the bay (east), heading west into the lane.
      sl.pose = {xe + c.bay_depth - p_.back_offset, yb + (i + 0.5) * c.bay_width, kPi};
      sl.width = c.bay_width;
      sl.depth = c.bay_depth;
      sl.back_offset = p_.back_offset;
      if (i > 0) sl.neighbours.push_back("B" + std::to_string(i));
      if (i + 1 < c.bays) sl.neighbours.push_back("B" + std::to_string(i + 2));
      s.slots.push_back(sl);
      f.candidate_pool.push_back(static_cast<std::size_t>(i));
    }
    f.funnel_ahead = W;
    f.funnel_half_width = 0.5 * span + 10.0;
    f.keepout.push_back(poly_of(Rect{xl + 6.0, c.road_width - 1.0, xe - 6.0, c.depth}));
    f.keepout.push_back(poly_of(Rect{0.0, 3.0, c.length, c.road_width}));
    f.obstacle_areas = {Rect{xl + 0.5, c.road_width + 1.0, xl + 6.0, c.depth - 1.0},
                        Rect{xe - 6.0, c.road_width + 1.0, xe - 0.5, c.depth - 1.0},
                        Rect{1.0, 0.5, c.length - 1.0, 3.0}};
  }

  // ---------------------------------------------------------------- maze
  void maze_base(Family& f, PortableRandom& rng) const {
    const MazeLayoutParams& m = p_.maze;
    f.tag = "maze";
    Scenario& s = f.base;
    s.workspace = {0.0, 0.0, m.length, m.depth};
    s.grid = grid_for(s.workspace);
    const int n =
        m.walls_min +
        static_cast<int>(rng.index(static_cast<std::uint64_t>(m.walls_max - m.walls_min + 1)));
    const double spacing = m.length / (n + 1);
    bool bottom = rng.bernoulli(0.5);
    const double t = m.wall_thickness;
    double left = 0.0;
    for (int i = 0; i < n; ++i) {
      const double cx = spacing * (i + 1) + rng.uniform(-2.0, 2.0);
      const double gap = rng.uniform(m.gap_min, m.gap_max);
      const Rect wall = bottom ? Rect{cx - t / 2, 0.0, cx + t / 2, m.depth - gap}
                               : Rect{cx - t / 2, gap, cx + t / 2, m.depth};
      fill(*s.grid, wall);
      const double mid = 0.5 * (left + cx - t / 2);
      f.corridor_mid.push_back(mid);
      if (i == 0) f.first_corridor_x1 = cx - t / 2;
      // Corridor middle band and the turn around the wall's free end.
      f.keepout.push_back(poly_of(Rect{mid - 7.0, 0.0, mid + 7.0, m.depth}));
      f.keepout.push_back(bottom ? poly_of(Rect{cx - 14.0, m.depth - gap, cx + 14.0, m.depth})
                                 : poly_of(Rect{cx - 14.0, 0.0, cx + 14.0, gap}));
      f.obstacle_areas.push_back(Rect{left + t / 2 + 1.0, 1.0, mid - 7.0, m.depth - 1.0});
      f.obstacle_areas.push_back(Rect{mid + 7.0, 1.0, cx - t / 2 - 1.0, m.depth - 1.0});
      left = cx + t / 2;
      if (i + 1 < n) bottom = !bottom;
    }
    const double mid = 0.5 * (left + m.length);
    f.corridor_mid.push_back(mid);
    f.keepout.push_back(poly_of(Rect{mid - 7.0, 0.0, mid + 7.0, m.depth}));
    f.obstacle_areas.push_back(Rect{left + 1.0, 1.0, mid - 7.0, m.depth - 1.0});
    f.obstacle_areas.push_back(Rect{mid + 7.0, 1.0, m.length - 1.0, m.depth - 1.0});
    // Slots in the pocket of the last corridor, against the edge the last wall stands on.
    for (int i = 0; i < 3; ++i) {
      ParkingSlot sl;
      sl.id = "M" + std::to_string(i + 1);
      const double x = mid + (i - 1) * m.slot_width;
      sl.pose =
          bottom ? Pose2{x, p_.back_offset, kPi / 2} : Pose2{x, m.depth - p_.back_offset, -kPi / 2};
      sl.width = m.slot_width;
      sl.depth = m.slot_depth;
      sl.back_offset = p_.back_offset;
      if (i > 0) sl.neighbours.push_back("M" + std::to_string(i));
      if (i < 2) sl.neighbours.push_back("M" + std::to_string(i + 2));
      s.slots.push_back(sl);
      f.candidate_pool.push_back(static_cast<std::size_t>(i));
    }
  }

  /// Construction piles along the lane's west edge, or maze pillars.
  void blocks_env(const Family& f, Scenario& s, const std::vector<std::vector<Point2>>& keep,
                  PortableRandom& rng, int max_blocks, bool piles) const {
    const int n = static_cast<int>(rng.index(static_cast<std::uint64_t>(max_blocks + 1)));
    for (int b = 0, tries = 0; b < n && tries < 200; ++tries) {
      Rect r;
      if (piles) {
        const double y =
            rng.uniform(p_.construction.road_width + 2.0, p_.construction.depth - 12.0);
        r = {f.lane_x0, y, f.lane_x0 + rng.uniform(1.0, 3.0), y + rng.uniform(3.0, 10.0)};
      } else {
        const Rect& a = f.obstacle_areas[rng.index(f.obstacle_areas.size())];
        if (a.x1 - a.x0 < 2.0) continue;
        const double x = rng.uniform(a.x0, a.x1 - 1.5), y = rng.uniform(a.y0, a.y1 - 1.5);
        r = {x, y, x + 1.5, y + 1.5};
      }
      if (!clear_of(keep, poly_of(r), 0.5)) continue;
      fill(*s.grid, r);
      ++b;
    }
  }

  // ---------------------------------------------------------------- shared
  OccupancyGrid grid_for(const Workspace& w) const {
    OccupancyGrid g;
    g.origin_x = w.x_min;
    g.origin_y = w.y_min;
    g.resolution = p_.resolution;
    g.width = static_cast<int>(std::lround((w.x_max - w.x_min) / p_.resolution));
    g.height = static_cast<int>(std::lround((w.y_max - w.y_min) / p_.resolution));
    g.cells.assign(static_cast<std::size_t>(g.width) * g.height, 0);
    return g;
  }

  static std::string two(int i) { return (i < 10 ? "0" : "") + std::to_string(i); }

  static bool clear_of(const std::vector<std::vector<Point2>>& keep,
                       const std::vector<Point2>& poly, double margin) {
    for (const auto& k : keep) {
      if (polygon_distance(poly, k) <= margin) return false;
    }
    return true;
  }

  TrailerAxleState draw_pose(const Family& f, PortableRandom& rng) const {
    const Workspace& w = f.base.workspace;
    const double gamma = rng.uniform(-0.2, 0.2);
    double x = 0, y = 0, delta = 0;
    switch (f.layout) {
      case Layout::Docking: {
        const double u = rng.uniform();
        if (u < 0.7) {  // along the dock, either way
          delta = (rng.bernoulli(0.5) ? 0.0 : kPi) + rng.uniform(-0.3, 0.3);
          x = rng.uniform(8.0, w.x_max - 8.0);
          y = rng.uniform(15.0, 27.0);
        } else {  // diagonal across the yard
          const double base = rng.bernoulli(0.5) ? kPi / 4 : 3 * kPi / 4;
          delta = (rng.bernoulli(0.5) ? base : -base) + rng.uniform(-0.2, 0.2);
          x = rng.uniform(12.0, w.x_max - 12.0);
          y = rng.uniform(17.0, 25.0);
        }
        break;
      }
      case Layout::ConstructionSite: {
        const double u = rng.uniform();
        const double mid = 0.5 * (f.lane_x0 + f.lane_x1);
        if (u < 0.4) {  // in the lane, heading into the site
          delta = kPi / 2 + rng.uniform(-0.15, 0.15);
          x = mid + rng.uniform(-3.0, 3.0);
          y = rng.uniform(p_.construction.road_width + 2.0, p_.construction.road_width + 10.0);
        } else if (u < 0.6) {  // in the lane, heading out
          delta = -kPi / 2 + rng.uniform(-0.15, 0.15);
          x = mid + rng.uniform(-3.0, 3.0);
          y = rng.uniform(w.y_max - 22.0, w.y_max - 6.0);
        } else {  // on the road across the site
          delta = (rng.bernoulli(0.5) ? 0.0 : kPi) + rng.uniform(-0.08, 0.08);
          x = rng.uniform(15.0, w.x_max - 15.0);
          y = rng.uniform(5.5, p_.construction.road_width - 5.5);
        }
        break;
      }
      case Layout::Maze:
      case Layout::Custom: {
        delta = (rng.bernoulli(0.5) ? kPi / 2 : -kPi / 2) + rng.uniform(-0.15, 0.15);
        x = f.corridor_mid.front() + rng.uniform(-3.0, 3.0);
        y = rng.uniform(18.0, w.y_max - 18.0);
        break;
      }
    }
    return {wrap_angle(delta + gamma), wrap_angle(delta), x, y};
  }

  bool place_obstacle(const Family& f, Scenario& s, const std::vector<std::vector<Point2>>& keep,
                      PortableRandom& rng, int index) const {
    // Type mix per layout: yards have people, bikes and cars; sites workers, barriers, vans.
    static constexpr ObstacleType kTypes[] = {ObstacleType::Pedestrian, ObstacleType::Bicycle,
                                              ObstacleType::Car, ObstacleType::Truck,
                                              ObstacleType::Generic};
    const double dock_w[] = {0.3, 0.2, 0.3, 0.05, 0.15};
    const double site_w[] = {0.35, 0.05, 0.2, 0.15, 0.25};
    const double maze_w[] = {0.3, 0.1, 0.2, 0.0, 0.4};
    const double* wts = f.layout == Layout::Docking ? dock_w
                        : f.layout == Layout::Maze  ? maze_w
                                                    : site_w;
    double u = rng.uniform();
    ObstacleType type = ObstacleType::Generic;
    for (int t = 0; t < 5; ++t) {
      if (u < wts[t]) {
        type = kTypes[t];
        break;
      }
      u -= wts[t];
    }
    const Rect& a = f.obstacle_areas[rng.index(f.obstacle_areas.size())];
    if (a.x1 <= a.x0 || a.y1 <= a.y0) return false;
    const double x = rng.uniform(a.x0, a.x1), y = rng.uniform(a.y0, a.y1);
    const double yaw = rng.uniform(-kPi, kPi);
    Shape shape;
    switch (type) {
      case ObstacleType::Pedestrian:
        shape = OrientedBox{{x, y, yaw}, 0.6, 0.6};
        break;
      case ObstacleType::Bicycle:
        shape = OrientedBox{{x, y, yaw}, 1.8, 0.6};
        break;
      case ObstacleType::Car:
        shape = OrientedBox{{x, y, yaw}, 4.6, 1.9};
        break;
      case ObstacleType::Truck:
        shape = OrientedBox{{x, y, yaw}, 7.5, 2.5};
        break;
      case ObstacleType::Generic:
        if (rng.bernoulli(0.5)) {
          shape = OrientedBox{{x, y, yaw}, rng.uniform(1.0, 4.0), rng.uniform(1.0, 3.0)};
        } else {
          // Star-shaped pentagon around (x, y): angles increase, so it is simple and CCW.
          Polygon poly;
          const double r = rng.uniform(0.8, 2.0);
          for (int k = 0; k < 5; ++k) {
            const double ang = yaw + 2.0 * kPi * (k + rng.uniform(-0.2, 0.2)) / 5.0;
            const double rr = r * rng.uniform(0.7, 1.0);
            poly.vertices.push_back({x + rr * std::cos(ang), y + rr * std::sin(ang)});
          }
          shape = poly;
        }
        break;
    }
    const auto poly = shape_polygon(shape);
    const double zone = s.safety.margin(type);
    const Workspace& w = s.workspace;
    for (const auto& q : poly) {
      if (q.x < w.x_min + 0.3 || q.x > w.x_max - 0.3 || q.y < w.y_min + 0.3 ||
          q.y > w.y_max - 0.3) {
        return false;
      }
    }
    if (!clear_of(keep, poly, zone)) return false;
    for (const auto& o : s.obstacles) {
      if (polygon_distance(poly, shape_polygon(o.shape)) <= 0.3) return false;
    }
    if (s.grid && !grid_clear(*s.grid, poly, 0.2)) return false;
    StaticObstacle o;
    o.id = std::string(type == ObstacleType::Pedestrian ? "pedestrian"
                       : type == ObstacleType::Bicycle  ? "bicycle"
                       : type == ObstacleType::Car      ? "car"
                       : type == ObstacleType::Truck    ? "truck"
                                                        : "generic") +
           "_" + std::to_string(index + 1);
    o.type = type;
    o.shape = shape;
    s.obstacles.push_back(o);
    return true;
  }

  const ScenarioGeneratorParams& p_;
};

}  // namespace

bool footprint_clear(const Scenario& s, const TrailerAxleState& P, double clearance) {
  return body_clear(s, poly_of(trailer_corners(P, s.vehicle)), clearance) &&
         body_clear(s, poly_of(truck_corners(P, s.vehicle)), clearance);
}

ScenarioGenerator::ScenarioGenerator(ScenarioGeneratorParams p) : p_(std::move(p)) {
  if (p_.poses < 1 || p_.envs_min < 1 || p_.envs_max < p_.envs_min || p_.slot_choices < 1) {
    throw std::invalid_argument("ScenarioGenerator: poses, envs and slot_choices must be >= 1");
  }
  if (!(p_.resolution > 0.0)) throw std::invalid_argument("ScenarioGenerator: resolution > 0");
}

std::vector<GeneratedCase> ScenarioGenerator::generate(Layout layout, std::uint64_t seed,
                                                       int count) const {
  if (layout == Layout::Custom) {
    throw std::invalid_argument("ScenarioGenerator: Custom is not a generated layout");
  }
  const Builder b(p_);
  const Family f = b.family(layout, seed);
  std::vector<GeneratedCase> out;
  for (int i = 0; count > 0 ? static_cast<int>(out.size()) < count : i < p_.poses; ++i) {
    const TrailerAxleState P = b.pose(f, seed, i);
    PortableRandom nrng(
        sub_seed(seed, {static_cast<std::uint64_t>(layout), 3, static_cast<std::uint64_t>(i)}));
    const int envs =
        p_.envs_min +
        static_cast<int>(nrng.index(static_cast<std::uint64_t>(p_.envs_max - p_.envs_min + 1)));
    for (int j = 0; j < envs; ++j) {
      std::vector<std::string> cands;
      const Scenario env = b.environment(f, P, seed, i, j, cands);
      for (std::size_t k = 0; k < cands.size(); ++k) {
        if (count > 0 && static_cast<int>(out.size()) >= count) return out;
        GeneratedCase c;
        c.name = f.tag + "_s" + std::to_string(seed) + "_p" + std::to_string(i + 1) + "_e" +
                 (j + 1 < 10 ? "0" : "") + std::to_string(j + 1) + "_c" + std::to_string(k + 1);
        c.scenario = env;
        c.scenario.target_slot = cands[k];
        c.scenario.name = c.name + " (target " + cands[k] + ")";
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

std::vector<GeneratedCase> ScenarioGenerator::standard_set(std::uint64_t seed,
                                                           const ScenarioGeneratorParams& base) {
  std::vector<GeneratedCase> all;
  const struct {
    Layout layout;
    int poses, envs;
  } parts[] = {{Layout::Docking, 5, 8}, {Layout::ConstructionSite, 2, 2}, {Layout::Maze, 3, 1}};
  for (const auto& part : parts) {
    ScenarioGeneratorParams p = base;
    p.poses = part.poses;
    p.envs_min = p.envs_max = part.envs;
    p.slot_choices = 3;
    auto cases = ScenarioGenerator(p).generate(part.layout, seed);
    for (auto& c : cases) all.push_back(std::move(c));
  }
  return all;
}

void add_moving_objects(Scenario& s, std::uint64_t seed, const MovingObjectParams& p) {
  const ParkingSlot* target = nullptr;
  for (const ParkingSlot& sl : s.slots)
    if (sl.id == s.target_slot) target = &sl;
  if (target == nullptr)
    throw std::invalid_argument("/target_slot: no slot with id '" + s.target_slot + "'");
  PortableRandom rng(sub_seed(seed, {0x6d6f76, 0}));
  const Workspace& w = s.workspace;
  // The slot row's near edge: lanes stay on the yard side of every slot.
  double row_edge = w.y_max;
  for (const ParkingSlot& sl : s.slots)
    for (const Point2& c : slot_corners(sl)) row_edge = std::min(row_edge, c.y);
  double start_lo = std::numeric_limits<double>::infinity();
  double start_hi = -std::numeric_limits<double>::infinity();
  for (const auto& body :
       {truck_corners(s.initial, s.vehicle), trailer_corners(s.initial, s.vehicle)})
    for (const Point2& c : body) {
      start_lo = std::min(start_lo, c.y);
      start_hi = std::max(start_hi, c.y);
    }
  struct Kind {
    ObstacleType type;
    const char* name;
    double length, width, v_min, v_max;
  };
  const Kind car{ObstacleType::Car, "car", 4.5, 1.9, p.car_speed_min, p.car_speed_max};
  const Kind truck{ObstacleType::Truck, "truck", 16.5, 2.55, p.truck_speed_min, p.truck_speed_max};
  const Kind ped{ObstacleType::Pedestrian, "pedestrian",          0.6, 0.6,
                 p.pedestrian_speed_min,   p.pedestrian_speed_max};
  auto count = [&](int lo, int hi) {
    return lo + static_cast<int>(rng.index(static_cast<std::uint64_t>(std::max(0, hi - lo) + 1)));
  };
  const int n_cars = count(p.cars_min, p.cars_max);
  const int n_trucks = count(p.trucks_min, p.trucks_max);
  const int n_peds = count(p.pedestrians_min, p.pedestrians_max);
  double first_car = rng.uniform(p.arrival_min, p.arrival_max);
  int serial = 0;
  auto place = [&](const Kind& k, double arrival) {
    const double half = 0.5 * k.width + s.safety.margin(k.type) + p.lane_clearance;
    // Prefer lanes between the truck and the slot row (the truck must cross them), else any
    // lane of the yard clear of the truck's initial footprints.
    double y = 0.0;
    bool ok = false;
    for (int attempt = 0; attempt < 40 && !ok; ++attempt) {
      const bool between = attempt < 20 && start_hi + half < row_edge - half;
      const double lo = between ? start_hi + half : w.y_min + half;
      const double hi = row_edge - half;
      if (!(hi > lo)) break;
      y = rng.uniform(lo, hi);
      ok = y - half > start_hi || y + half < start_lo;
    }
    if (!ok) return;
    const double dir = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double v0 = rng.uniform(k.v_min, k.v_max);
    const double v1 = v0 * rng.uniform(1.0 - p.speed_change, 1.0 + p.speed_change);
    const double t_change = rng.uniform(0.0, arrival + 10.0);
    const double x_cross = target->pose.x;
    // x(t) along the lane; speed v0 until t_change, v1 after; x(arrival) = x_cross.
    auto travelled = [&](double t) {
      return t <= t_change ? v0 * t : v0 * t_change + v1 * (t - t_change);
    };
    const double x_at0 = x_cross - dir * travelled(arrival);
    const double far =
        std::max(std::abs(w.x_max - x_at0), std::abs(x_at0 - w.x_min)) + k.length + 10.0;
    DynamicObstacle o;
    o.id = std::string(k.name) + std::to_string(++serial);
    o.type = k.type;
    o.shape = OrientedBox{{0.0, 0.0, 0.0}, k.length, k.width};
    const double yaw = dir > 0 ? 0.0 : kPi;
    for (double t = 0.0;; t += p.pose_step) {
      const double x = x_at0 + dir * travelled(t);
      o.prediction.push_back({t, {x, y, yaw}});
      if (travelled(t) > far) break;
    }
    o.pose = o.prediction.front().pose;
    s.dynamic_obstacles.push_back(std::move(o));
  };
  for (int i = 0; i < n_cars; ++i)
    place(car, i == 0 ? first_car : rng.uniform(p.arrival_min, p.arrival_max));
  for (int i = 0; i < n_trucks; ++i)
    place(truck, first_car + rng.uniform(p.truck_after_min, p.truck_after_max));
  for (int i = 0; i < n_peds; ++i) place(ped, rng.uniform(p.arrival_min, p.arrival_max));
}

std::vector<GeneratedCase> ScenarioGenerator::dynamic_set(std::uint64_t seed, int count,
                                                          const MovingObjectParams& moving,
                                                          const ScenarioGeneratorParams& base) {
  std::vector<GeneratedCase> out = ScenarioGenerator(base).generate(Layout::Docking, seed, count);
  for (std::size_t k = 0; k < out.size(); ++k) {
    add_moving_objects(out[k].scenario, sub_seed(seed, {0x64796e, k}), moving);
    out[k].name = "dynamic_s" + std::to_string(seed) + "_" + std::to_string(k + 1);
    out[k].scenario.name = out[k].name;
  }
  return out;
}

}  // namespace dockpilot

#pragma once
// Random scenes for the collision property tests and benchmark-like checks. Deterministic for a
// seed (std::mt19937_64 and libstdc++'s distributions).

#include <cmath>
#include <numbers>
#include <random>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::testing {

inline Polygon star_polygon(std::mt19937_64& rng, Point2 c, double r_min, double r_max, int n) {
  // Star-shaped about c with strictly increasing angles: simple, usually non-convex.
  std::uniform_real_distribution<double> rad(r_min, r_max);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Polygon p;
  const double phase = std::uniform_real_distribution<double>(0.0, 2.0 * std::numbers::pi)(rng);
  for (int i = 0; i < n; ++i) {
    const double a = phase + (i + 0.5 + jitter(rng)) * 2.0 * std::numbers::pi / n;
    const double r = rad(rng);
    p.vertices.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

inline Shape random_shape(std::mt19937_64& rng, Point2 c) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double kind = u(rng);
  if (kind < 0.5) {
    OrientedBox b;
    b.center = {c.x, c.y, (u(rng) * 2.0 - 1.0) * std::numbers::pi};
    b.length = 0.2 + 6.0 * u(rng);
    b.width = 0.1 + 2.5 * u(rng);  // down to 10 cm: thin things
    return b;
  }
  if (kind < 0.75) return star_polygon(rng, c, 1.5, 1.5, 5 + static_cast<int>(u(rng) * 4));
  return star_polygon(rng, c, 0.3, 3.0, 5 + static_cast<int>(u(rng) * 8));
}

/// A random scene: workspace 60 m x 40 m at a random offset, a grid of random resolution with an
/// origin not aligned to the workspace, blocks, thin walls and single cells; static obstacles of
/// random types (boxes, convex and non-convex polygons); moving objects with and without a
/// prediction.
inline Scenario random_scene(std::uint64_t seed, int n_static = 10, int n_dynamic = 4) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario sc;
  sc.name = "random";
  const double x0 = -50.0 + 100.0 * u(rng), y0 = -50.0 + 100.0 * u(rng);
  sc.workspace = {x0, y0, x0 + 60.0, y0 + 40.0};
  const double resolutions[] = {0.1, 0.15, 0.2, 0.25, 0.5};
  OccupancyGrid g;
  g.resolution = resolutions[rng() % 5];
  g.origin_x = x0 - 2.0 + 2.0 * u(rng);
  g.origin_y = y0 - 2.0 + 2.0 * u(rng);
  g.width = static_cast<int>(std::ceil(62.0 / g.resolution)) - static_cast<int>(rng() % 20);
  g.height = static_cast<int>(std::ceil(42.0 / g.resolution)) - static_cast<int>(rng() % 20);
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  auto fill = [&](double xa, double ya, double xb, double yb) {
    const int c0 = std::max(0, static_cast<int>((xa - g.origin_x) / g.resolution));
    const int c1 = std::min(g.width - 1, static_cast<int>((xb - g.origin_x) / g.resolution));
    const int r0 = std::max(0, static_cast<int>((ya - g.origin_y) / g.resolution));
    const int r1 = std::min(g.height - 1, static_cast<int>((yb - g.origin_y) / g.resolution));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) g.cells[static_cast<std::size_t>(r) * g.width + c] = 100;
  };
  const int blocks = 3 + static_cast<int>(rng() % 5);
  for (int i = 0; i < blocks; ++i) {
    const double bx = x0 + 60.0 * u(rng), by = y0 + 40.0 * u(rng);
    fill(bx, by, bx + 1.0 + 6.0 * u(rng), by + 1.0 + 6.0 * u(rng));
  }
  const int walls = 2 + static_cast<int>(rng() % 3);
  for (int i = 0; i < walls; ++i) {  // one cell thick
    const double bx = x0 + 60.0 * u(rng), by = y0 + 40.0 * u(rng);
    if (rng() % 2)
      fill(bx, by, bx + 4.0 + 12.0 * u(rng), by);
    else
      fill(bx, by, bx, by + 4.0 + 12.0 * u(rng));
  }
  const int singles = 10 + static_cast<int>(rng() % 30);
  for (int i = 0; i < singles; ++i) {
    const double bx = x0 + 60.0 * u(rng), by = y0 + 40.0 * u(rng);
    fill(bx, by, bx, by);
  }
  sc.grid = std::move(g);
  const ObstacleType types[] = {ObstacleType::Pedestrian, ObstacleType::Bicycle, ObstacleType::Car,
                                ObstacleType::Truck, ObstacleType::Generic};
  for (int i = 0; i < n_static; ++i) {
    StaticObstacle o;
    o.id = "s" + std::to_string(i);
    o.type = types[rng() % 5];
    o.shape = random_shape(rng, {x0 + 60.0 * u(rng), y0 + 40.0 * u(rng)});
    sc.obstacles.push_back(std::move(o));
  }
  for (int i = 0; i < n_dynamic; ++i) {
    DynamicObstacle o;
    o.id = "d" + std::to_string(i);
    o.type = types[rng() % 5];
    // Shape in the object frame around its reference point.
    o.shape = random_shape(rng, {0.0, 0.0});
    o.pose = {x0 + 60.0 * u(rng), y0 + 40.0 * u(rng), (u(rng) * 2.0 - 1.0) * std::numbers::pi};
    if (i % 4 != 3) {
      double t = 0.0;
      Pose2 p = o.pose;
      for (int k = 0; k < 6; ++k) {
        o.prediction.push_back({t, p});
        t += 0.5 + 2.0 * u(rng);
        p.x += (u(rng) * 2.0 - 1.0) * 8.0;
        p.y += (u(rng) * 2.0 - 1.0) * 8.0;
        p.yaw += (u(rng) * 2.0 - 1.0) * 1.0;
      }
    }
    sc.dynamic_obstacles.push_back(std::move(o));
  }
  return sc;
}

/// Random truck-axle pose over the workspace (and 5 m beyond, to exercise the bounds), any
/// heading, hitch angle within the jackknife bound.
inline TruckAxleState random_pose(std::mt19937_64& rng, const Scenario& sc) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Workspace& w = sc.workspace;
  TruckAxleState s;
  s.x = w.x_min - 5.0 + (w.x_max - w.x_min + 10.0) * u(rng);
  s.y = w.y_min - 5.0 + (w.y_max - w.y_min + 10.0) * u(rng);
  s.beta = (u(rng) * 2.0 - 1.0) * std::numbers::pi;
  s.delta = s.beta - (u(rng) * 2.0 - 1.0) * sc.vehicle.gamma_max;
  return s;
}

}  // namespace dockpilot::testing

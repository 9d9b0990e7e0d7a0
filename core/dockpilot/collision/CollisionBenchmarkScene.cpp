#include "dockpilot/collision/CollisionBenchmarkScene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {
namespace {

OrientedBox make_box(double x, double y, double yaw, double length, double width) {
  OrientedBox b;
  b.center = {x, y, yaw};
  b.length = length;
  b.width = width;
  return b;
}

}  // namespace

Scenario collision_benchmark_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario sc;
  sc.name = "collision-benchmark";
  sc.workspace = {0.0, 0.0, 100.0, 60.0};
  OccupancyGrid g;
  g.resolution = 0.1;
  g.width = 1000;
  g.height = 600;
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  auto fill = [&](double xa, double ya, double xb, double yb) {
    const int c0 = std::clamp(static_cast<int>(std::floor(xa / g.resolution)), 0, g.width - 1);
    const int c1 = std::clamp(static_cast<int>(std::floor(xb / g.resolution)), 0, g.width - 1);
    const int r0 = std::clamp(static_cast<int>(std::floor(ya / g.resolution)), 0, g.height - 1);
    const int r1 = std::clamp(static_cast<int>(std::floor(yb / g.resolution)), 0, g.height - 1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) g.cells[static_cast<std::size_t>(r) * g.width + c] = 100;
  };
  fill(0.0, 58.0, 100.0, 60.0);  // dock wall along the top
  for (int i = 0; i < 4; ++i) {  // buildings
    const double x = 5.0 + 85.0 * u(rng), y = 5.0 + 40.0 * u(rng);
    fill(x, y, x + 4.0 + 8.0 * u(rng), y + 3.0 + 6.0 * u(rng));
  }
  for (int i = 0; i < 25; ++i) {  // pallet stacks
    const double x = 100.0 * u(rng), y = 56.0 * u(rng);
    fill(x, y, x + 1.2, y + 0.8);
  }
  for (int i = 0; i < 4; ++i) {  // one-cell construction fences
    const double x = 100.0 * u(rng), y = 56.0 * u(rng);
    if (i % 2 == 0)
      fill(x, y, x + 8.0 + 10.0 * u(rng), y);
    else
      fill(x, y, x, y + 6.0 + 8.0 * u(rng));
  }
  sc.grid = std::move(g);

  auto place = [&](ObstacleType type, Shape shape) {
    StaticObstacle o;
    o.id = "o" + std::to_string(sc.obstacles.size());
    o.type = type;
    o.shape = std::move(shape);
    sc.obstacles.push_back(std::move(o));
  };
  auto yaw = [&] { return (2.0 * u(rng) - 1.0) * std::numbers::pi; };
  auto x_at = [&] { return 3.0 + 94.0 * u(rng); };
  auto y_at = [&] { return 3.0 + 52.0 * u(rng); };
  for (int i = 0; i < 8; ++i) place(ObstacleType::Car, make_box(x_at(), y_at(), yaw(), 4.5, 1.8));
  for (int i = 0; i < 4; ++i)
    place(ObstacleType::Truck, make_box(x_at(), y_at(), yaw(), 16.5, 2.55));
  for (int i = 0; i < 4; ++i)
    place(ObstacleType::Pedestrian, make_box(x_at(), y_at(), yaw(), 0.6, 0.6));
  for (int i = 0; i < 2; ++i)
    place(ObstacleType::Bicycle, make_box(x_at(), y_at(), yaw(), 1.8, 0.6));
  for (int i = 0; i < 2; ++i) {  // L-shaped site containers, non-convex
    const Pose2 f{x_at(), y_at(), yaw()};
    Polygon p;
    for (const Pose2& v : {Pose2{0, 0, 0}, Pose2{6, 0, 0}, Pose2{6, 2.5, 0}, Pose2{2.5, 2.5, 0},
                           Pose2{2.5, 6, 0}, Pose2{0, 6, 0}}) {
      const Pose2 w = compose(f, v);
      p.vertices.push_back({w.x, w.y});
    }
    place(ObstacleType::Generic, p);
  }
  return sc;
}

std::vector<TruckAxleState> collision_benchmark_poses(const Scenario& scene, std::size_t n,
                                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Workspace& w = scene.workspace;
  std::vector<TruckAxleState> out;
  out.reserve(n);
  while (out.size() < n) {
    TruckAxleState s;
    s.x = w.x_min + (w.x_max - w.x_min) * u(rng);
    s.y = w.y_min + (w.y_max - w.y_min) * u(rng);
    s.beta = (2.0 * u(rng) - 1.0) * std::numbers::pi;
    s.delta = s.beta - (2.0 * u(rng) - 1.0) * scene.vehicle.gamma_max;
    const TrailerAxleState t = to_trailer_axle(s, scene.vehicle);
    bool inside = true;
    for (const auto& corners : {truck_corners(t, scene.vehicle), trailer_corners(t, scene.vehicle)})
      for (const Point2& p : corners)
        inside = inside && p.x >= w.x_min && p.x <= w.x_max && p.y >= w.y_min && p.y <= w.y_max;
    if (inside) out.push_back(s);
  }
  return out;
}

}  // namespace dockpilot

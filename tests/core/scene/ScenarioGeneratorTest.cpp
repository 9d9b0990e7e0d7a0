#include "dockpilot/scene/ScenarioGenerator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {
namespace {

bool same_shape(const Shape& a, const Shape& b) {
  const auto pa = shape_polygon(a), pb = shape_polygon(b);
  if (pa.size() != pb.size()) return false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (pa[i].x != pb[i].x || pa[i].y != pb[i].y) return false;
  }
  return true;
}

bool same(const Scenario& a, const Scenario& b) {
  if (a.name != b.name || a.target_slot != b.target_slot ||
      a.obstacles.size() != b.obstacles.size() || a.slots.size() != b.slots.size() ||
      a.grid.has_value() != b.grid.has_value()) {
    return false;
  }
  if (a.initial.beta != b.initial.beta || a.initial.delta != b.initial.delta ||
      a.initial.x != b.initial.x || a.initial.y != b.initial.y) {
    return false;
  }
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    if (a.obstacles[i].id != b.obstacles[i].id || a.obstacles[i].type != b.obstacles[i].type ||
        !same_shape(a.obstacles[i].shape, b.obstacles[i].shape)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.slots.size(); ++i) {
    if (a.slots[i].pose.x != b.slots[i].pose.x || a.slots[i].pose.y != b.slots[i].pose.y)
      return false;
  }
  return !a.grid || a.grid->cells == b.grid->cells;
}

TEST(ScenarioGenerator, SameSeedSameCasesOtherSeedOtherCases) {
  const ScenarioGenerator g;
  for (Layout l : {Layout::Docking, Layout::ConstructionSite, Layout::Maze}) {
    const auto a = g.generate(l, 42, 9);
    const auto b = g.generate(l, 42, 9);
    const auto c = g.generate(l, 43, 9);
    ASSERT_EQ(a.size(), 9u);
    ASSERT_EQ(b.size(), 9u);
    int differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].name, b[i].name);
      EXPECT_TRUE(same(a[i].scenario, b[i].scenario)) << a[i].name;
      differ += a[i].scenario.initial.x != c[i].scenario.initial.x;
    }
    EXPECT_GT(differ, 0) << "seed 43 reproduced seed 42";
  }
}

TEST(ScenarioGenerator, ACaseDoesNotDependOnHowManyAreAskedFor) {
  const ScenarioGenerator g;
  const auto few = g.generate(Layout::Docking, 7, 10);
  const auto all = g.generate(Layout::Docking, 7);
  ASSERT_EQ(few.size(), 10u);
  ASSERT_GE(all.size(), 10u);
  for (std::size_t i = 0; i < few.size(); ++i) EXPECT_TRUE(same(few[i].scenario, all[i].scenario));
}

TEST(ScenarioGenerator, FamilyIsPosesTimesEnvironmentsTimesSlotChoices) {
  const ScenarioGenerator g;  // 5 poses x 8..12 environments x 3 slots
  const auto all = g.generate(Layout::Docking, 3);
  EXPECT_EQ(all.size() % 3, 0u);
  EXPECT_GE(all.size(), 5u * 8u * 3u);
  EXPECT_LE(all.size(), 5u * 12u * 3u);
  std::map<std::string, std::set<std::string>> targets_per_env;  // "p1_e01" -> targets
  std::set<std::string> poses;
  for (const auto& c : all) {
    const std::string env = c.name.substr(0, c.name.rfind("_c"));
    targets_per_env[env].insert(c.scenario.target_slot);
    poses.insert(std::to_string(c.scenario.initial.x) + "," + std::to_string(c.scenario.initial.y));
  }
  EXPECT_EQ(poses.size(), 5u);
  for (const auto& [env, t] : targets_per_env) EXPECT_EQ(t.size(), 3u) << env;
  // More than the family: further poses are added.
  EXPECT_EQ(g.generate(Layout::Maze, 3, 200).size(), 200u);
}

TEST(ScenarioGenerator, StandardSetHas141CasesAndEveryOneStartsAndEndsFree) {
  const ScenarioGeneratorParams p;
  const auto set = ScenarioGenerator::standard_set(1);
  std::map<Layout, int> n;
  std::set<std::string> names;
  for (const auto& c : set) {
    ++n[c.scenario.layout];
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    const Scenario& s = c.scenario;
    // The initial pose and the final pose in the target are free with the clearances asked for.
    EXPECT_TRUE(footprint_clear(s, s.initial, p.start_clearance)) << c.name;
    const ParkingSlot* target = nullptr;
    for (const auto& sl : s.slots) {
      if (sl.id == s.target_slot) target = &sl;
    }
    ASSERT_NE(target, nullptr) << c.name;
    const TrailerAxleState fin{target->pose.yaw, target->pose.yaw, target->pose.x, target->pose.y};
    EXPECT_TRUE(footprint_clear(s, fin, p.goal_clearance)) << c.name;
    // The final footprints lie inside the target slot rectangle.
    const auto slot = slot_corners(*target);
    const std::vector<Point2> slot_poly(slot.begin(), slot.end());
    for (const auto& q : trailer_corners(fin, s.vehicle))
      EXPECT_TRUE(point_in_polygon(q, slot_poly));
    for (const auto& q : truck_corners(fin, s.vehicle)) EXPECT_TRUE(point_in_polygon(q, slot_poly));
    EXPECT_LE(std::abs(hitch_angle(s.initial.beta, s.initial.delta)), 0.2 + 1e-12);
    // Realistic vehicle: Table 5.1 and the European semi footprint.
    EXPECT_EQ(s.vehicle.L1, 9.0);
    EXPECT_EQ(s.vehicle.trailer.length, 13.6);
    if (s.layout == Layout::Docking) {
      // A driving corridor along the yard stays free of everything but parked vehicles.
      int yard = 0;
      for (const auto& o : s.obstacles) {
        if (o.id.rfind("parked_", 0) == 0) continue;
        ++yard;
        for (const auto& q : shape_polygon(o.shape)) {
          EXPECT_FALSE(q.y > 13.0 && q.y < 29.0) << c.name << " " << o.id;
        }
      }
      EXPECT_GE(yard, p.docking.obstacles_min) << c.name;
    }
  }
  EXPECT_EQ(set.size(), 141u);
  EXPECT_EQ(n[Layout::Docking], 120);
  EXPECT_EQ(n[Layout::ConstructionSite], 12);
  EXPECT_EQ(n[Layout::Maze], 9);
}

TEST(ScenarioGenerator, FootprintClearSeesObstaclesZonesCellsAndBounds) {
  Scenario s;
  s.workspace = {0, 0, 60, 40};
  const TrailerAxleState P{0, 0, 20, 20};  // trailer y in [18.725, 21.275], x in [16.9, 30.5]
  EXPECT_TRUE(footprint_clear(s, P, 0.5));
  // A pedestrian 1.0 m from the trailer side: inside its 1.5 m zone.
  s.obstacles.push_back(
      {"p", ObstacleType::Pedestrian, OrientedBox{{20, 21.275 + 1.0 + 0.3, 0}, 0.6, 0.6}});
  EXPECT_FALSE(footprint_clear(s, P, 0.0));
  s.obstacles[0].type = ObstacleType::Generic;  // 0.3 m zone: free
  EXPECT_TRUE(footprint_clear(s, P, 0.0));
  EXPECT_FALSE(footprint_clear(s, P, 0.8));  // but not with 0.8 m more
  s.obstacles.clear();
  // A box wholly inside the trailer (no edge crossing) collides.
  s.obstacles.push_back({"c", ObstacleType::Generic, OrientedBox{{22, 20, 0.3}, 0.5, 0.5}});
  EXPECT_FALSE(footprint_clear(s, P, 0.0));
  s.obstacles.clear();
  // One occupied cell under the truck.
  OccupancyGrid g;
  g.resolution = 0.5;
  g.width = 120;
  g.height = 80;
  g.cells.assign(120 * 80, 0);
  s.grid = g;
  EXPECT_TRUE(footprint_clear(s, P, 0.5));
  const int col = static_cast<int>(std::floor(32.0 / 0.5)),
            row = static_cast<int>(std::floor(20.0 / 0.5));
  s.grid->cells[static_cast<std::size_t>(row) * 120 + col] = 1;
  EXPECT_FALSE(footprint_clear(s, P, 0.0));
  // Too close to the workspace edge.
  s.grid.reset();
  EXPECT_FALSE(footprint_clear(s, TrailerAxleState{0, 0, 3.5, 20}, 0.5));
  EXPECT_TRUE(footprint_clear(s, TrailerAxleState{0, 0, 3.7, 20}, 0.5));
}

TEST(ScenarioGenerator, RejectsBadParameters) {
  ScenarioGeneratorParams p;
  p.envs_max = 2;  // < envs_min
  EXPECT_THROW(ScenarioGenerator{p}, std::invalid_argument);
  EXPECT_THROW(ScenarioGenerator().generate(Layout::Custom, 1), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot

namespace dockpilot {
namespace {

TEST(ScenarioGenerator, StandardSetStartAndGoalAreValidForTheTwoLevelChecker) {
  int start_bad = 0, goal_bad = 0;
  for (const auto& c : ScenarioGenerator::standard_set(1)) {
    const Scenario& s = c.scenario;
    const TwoLevelCollisionChecker checker(s);
    if (!checker.is_valid(to_truck_axle(s.initial, s.vehicle))) {
      ++start_bad;
      ADD_FAILURE() << c.name << ": initial pose invalid (level1 "
                    << checker.level1_collides(to_truck_axle(s.initial, s.vehicle)) << ")";
    }
    for (const auto& sl : s.slots) {
      if (sl.id != s.target_slot) continue;
      const TrailerAxleState fin{sl.pose.yaw, sl.pose.yaw, sl.pose.x, sl.pose.y};
      if (!checker.is_valid(to_truck_axle(fin, s.vehicle))) {
        ++goal_bad;
        ADD_FAILURE() << c.name << ": final pose invalid (level1 "
                      << checker.level1_collides(to_truck_axle(fin, s.vehicle)) << ", level2 "
                      << checker.level2_collides(to_truck_axle(fin, s.vehicle)) << ")";
      }
    }
  }
  EXPECT_EQ(start_bad, 0);
  EXPECT_EQ(goal_bad, 0);
}

}  // namespace
}  // namespace dockpilot

namespace dockpilot {
namespace {

TEST(ScenarioGenerator, DynamicSetObjectsCrossTheYardClearOfTheTruckAndTheSlots) {
  const auto a = ScenarioGenerator::dynamic_set(4, 12);
  const auto b = ScenarioGenerator::dynamic_set(4, 12);
  ASSERT_EQ(a.size(), 12u);
  std::set<ObstacleType> types;
  int crossing_between = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Scenario& s = a[k].scenario;
    ASSERT_FALSE(s.dynamic_obstacles.empty()) << a[k].name;
    ASSERT_EQ(s.dynamic_obstacles.size(), b[k].scenario.dynamic_obstacles.size());
    const ParkingSlot* target = nullptr;
    for (const ParkingSlot& sl : s.slots)
      if (sl.id == s.target_slot) target = &sl;
    ASSERT_NE(target, nullptr);
    double row_edge = s.workspace.y_max;
    for (const ParkingSlot& sl : s.slots)
      for (const Point2& c : slot_corners(sl)) row_edge = std::min(row_edge, c.y);
    const auto tk = truck_corners(s.initial, s.vehicle);
    const auto tr = trailer_corners(s.initial, s.vehicle);
    const std::vector<Point2> truck(tk.begin(), tk.end()), trailer(tr.begin(), tr.end());
    double start_hi = -1e9;
    for (const Point2& c : truck) start_hi = std::max(start_hi, c.y);
    for (const Point2& c : trailer) start_hi = std::max(start_hi, c.y);
    for (std::size_t i = 0; i < s.dynamic_obstacles.size(); ++i) {
      const DynamicObstacle& o = s.dynamic_obstacles[i];
      types.insert(o.type);
      // Same seed, same motion.
      ASSERT_EQ(o.prediction.size(), b[k].scenario.dynamic_obstacles[i].prediction.size());
      EXPECT_EQ(o.prediction.back().pose.x,
                b[k].scenario.dynamic_obstacles[i].prediction.back().pose.x);
      ASSERT_GE(o.prediction.size(), 2u);
      const double margin = s.safety.margin(o.type);
      bool passes_slot_x = false;
      for (std::size_t j = 0; j < o.prediction.size(); ++j) {
        const TimedPose& p = o.prediction[j];
        if (j > 0) {
          EXPECT_GT(p.t, o.prediction[j - 1].t);
          const double x0 = o.prediction[j - 1].pose.x - target->pose.x,
                       x1 = p.pose.x - target->pose.x;
          passes_slot_x = passes_slot_x || x0 * x1 <= 0.0;
        }
        // Never within its zone of the truck's initial footprints, never in the slot row.
        const std::vector<Point2> body = shape_polygon(o.shape, p.pose);
        EXPECT_GT(polygon_distance(body, truck), margin);
        EXPECT_GT(polygon_distance(body, trailer), margin);
        for (const Point2& c : body) EXPECT_LT(c.y, row_edge);
      }
      EXPECT_TRUE(passes_slot_x) << o.id;
      // It leaves the workspace by the end of its motion.
      const Pose2 end = o.prediction.back().pose;
      EXPECT_TRUE(end.x < s.workspace.x_min || end.x > s.workspace.x_max) << o.id;
      if (o.prediction.front().pose.y > start_hi) ++crossing_between;
    }
  }
  EXPECT_TRUE(types.count(ObstacleType::Car));
  EXPECT_TRUE(types.count(ObstacleType::Truck));
  EXPECT_TRUE(types.count(ObstacleType::Pedestrian));
  EXPECT_GT(crossing_between, 12);  // most lanes lie between the truck and its slot
  // Another seed, other objects.
  const auto c = ScenarioGenerator::dynamic_set(5, 12);
  EXPECT_NE(c[0].scenario.dynamic_obstacles.front().prediction.front().pose.y,
            a[0].scenario.dynamic_obstacles.front().prediction.front().pose.y);
}

}  // namespace
}  // namespace dockpilot

#include "dockpilot/planning/OnlineClRrt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "PlanningTestScenes.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {
namespace {

using testing_scenes::aligned;
using testing_scenes::dock_scene;

struct Online {
  Scenario scene;
  TwoLevelCollisionChecker checker;
  OnlineClRrt planner;
  explicit Online(const OnlineClRrtParams& p = {}, std::uint64_t seed = 3)
      : scene(dock_scene()),
        checker(scene),
        planner(scene.vehicle, p, make_clrrt_problem(scene), checker, scene.safety, seed) {}

  OnlineTruckState at_start() const {
    OnlineTruckState t;
    t.state = to_truck_axle(scene.initial, scene.vehicle);
    return t;
  }
  // Updates at standstill until the first trajectory exists.
  void initialise() {
    for (int i = 0; i < 20 && !planner.current(); ++i) planner.update(0.1 * i, at_start(), {});
    ASSERT_TRUE(planner.current().has_value());
  }
};

DynamicObstacle car(const std::string& id, const Pose2& p, double vx, double vy, double t0,
                    double t1) {
  DynamicObstacle o;
  o.id = id;
  o.type = ObstacleType::Car;
  o.shape = OrientedBox{{0.0, 0.0, 0.0}, 4.5, 1.9};
  o.pose = p;
  for (double t = t0; t <= t1 + 1e-9; t += 0.5)
    o.prediction.push_back({t, {p.x + vx * (t - t0), p.y + vy * (t - t0), p.yaw}});
  return o;
}

// A car crossing the current trajectory at its pose `ahead` metres of travel in front of the
// truck (on the first maneuver), when the truck would nominally get there.
struct Crossing {
  OnlineTruckState truck;
  DynamicObstacle obstacle;
  double pass_time = 0.0;
  double tau = 0.0;  // nominal time of the truck to the crossing point
};
Crossing crossing(const Plan& plan, int from, double ahead, double speed, double now) {
  const auto& s = plan.maneuvers.front().samples;
  const PlanSample& a = s[static_cast<std::size_t>(from)];
  std::size_t j = static_cast<std::size_t>(from);
  while (j + 1 < s.size() && s[j].s - a.s < ahead) ++j;
  const PlanSample& b = s[j];
  const double heading = std::atan2(b.y_truck - s[j - 1].y_truck, b.x_truck - s[j - 1].x_truck);
  const double cross = heading + std::numbers::pi / 2;  // perpendicular to the truck's travel
  const double dt = b.t - a.t;  // the nominal passing time of the speed profile
  Crossing c;
  c.truck.state = a.truck_state();
  c.truck.speed = plan.maneuvers.front().direction == Direction::Forward ? speed : -speed;
  c.truck.maneuver = 0;
  c.pass_time = now + dt;
  c.tau = dt;
  const double v_obj = 5.0;
  // At pass_time the car is on the truck's path; it started 40 m to the side.
  const Pose2 p0{b.x_truck - 40.0 * std::cos(cross), b.y_truck - 40.0 * std::sin(cross), cross};
  c.obstacle = car("car", p0, v_obj * std::cos(cross), v_obj * std::sin(cross), c.pass_time - 8.0,
                   c.pass_time + 12.0);
  return c;
}

TEST(OnlineClRrt, InitialisesThenContinuesWithoutObjects) {
  Online o;
  OnlineVerdict v;
  int calls = 0;
  for (; calls < 20; ++calls) {
    v = o.planner.update(0.1 * calls, o.at_start(), {});
    if (v.action == OnlineAction::Switched) break;
    EXPECT_EQ(v.action, OnlineAction::SmoothStop);
    EXPECT_EQ(v.reason, OnlineReason::NoTrajectory);
  }
  ASSERT_EQ(v.action, OnlineAction::Switched);
  ASSERT_TRUE(v.trajectory.has_value());
  const Plan& p = *v.trajectory;
  ASSERT_TRUE(p.solved());
  // Ends in the slot, starts at the truck within the reverse goal tolerance, has a profile.
  // The plan is the controllers' closed-loop rollout (OnlineClRrtParams::connection = Rollout),
  // what the truck drives: it ends where the tree ends within RolloutAcceptance (0.04 m), not
  // exactly (the tree's own end is the slot to 1e-6).
  const PlanSample& last = p.maneuvers.back().samples.back();
  EXPECT_LE(std::hypot(last.x_trailer - 45.0, last.y_trailer - 6.0),
            RolloutAcceptance{}.end_distance + 1e-9);
  const PlanSample& first = p.maneuvers.front().samples.front();
  EXPECT_LT(std::hypot(first.x_trailer - o.scene.initial.x, first.y_trailer - o.scene.initial.y),
            0.61 + 8.0);
  EXPECT_GT(p.maneuvers.back().samples.back().t, 0.0);
  const OnlineVerdict next = o.planner.update(0.1 * (calls + 1), o.at_start(), {});
  EXPECT_EQ(next.action, OnlineAction::Continue);
  EXPECT_EQ(next.reason, OnlineReason::None);
}

// OnlineClRrtParams::connection = Rollout: a trajectory is the controllers' closed-loop rollout
// from the truck's pose (the offline chain), so it starts exactly at the truck and is
// continuous at every direction change; the merging connection of 4.5 may leave a residual at
// both, which the follower then absorbs as lateral error (MO_lat).
TEST(OnlineClRrt, TrajectoriesAreTheRolloutFromTheTrucksPose) {
  auto first_trajectory = [](ConnectionMode mode) {
    OnlineClRrtParams p;
    p.connection = mode;
    Online o(p);
    o.initialise();
    return *o.planner.current();
  };
  const Plan rolled = first_trajectory(ConnectionMode::Rollout);
  const Scenario d = dock_scene();
  const PlanSample& first = rolled.maneuvers.front().samples.front();
  EXPECT_NEAR(first.x_trailer, d.initial.x, 1e-6);
  EXPECT_NEAR(first.y_trailer, d.initial.y, 1e-6);
  EXPECT_NEAR(first.delta, d.initial.delta, 1e-6);
  double worst_junction = 0.0;
  for (std::size_t k = 1; k < rolled.maneuvers.size(); ++k) {
    const PlanSample& a = rolled.maneuvers[k - 1].samples.back();
    const PlanSample& b = rolled.maneuvers[k].samples.front();
    worst_junction = std::max(worst_junction, std::hypot(a.x_trailer - b.x_trailer,
                                                         a.y_trailer - b.y_trailer));
  }
  EXPECT_LT(worst_junction, 1e-6);
}

// OnlineClRrtParams::online_limits: one steering kink (a merging junction, a rollout's
// rate-saturated step) caps a whole maneuver's cruise speed at 40 % of the steering rate over
// it, down to 0.24 m/s over 40 m in the dynamic suite (runs timing out at 300 s); the online
// profile's floor keeps every maneuver at 0.5 m/s or more.
TEST(OnlineClRrt, TrajectoriesDoNotCrawl) {
  // 40 m straight forward with one 0.1 rad steering step over 0.1 m (a merging junction).
  auto cruise = [](const SpeedLimits& limits) {
    Plan p;
    p.status = PlanStatus::Solved;
    p.vehicle = dock_scene().vehicle;
    Maneuver m;
    m.direction = Direction::Forward;
    for (int i = 0; i <= 400; ++i) {
      PlanSample s;
      s.s = 0.1 * i;
      s.x_truck = s.s;
      s.x_trailer = s.s - 8.0;
      s.steering = i > 200 ? 0.1 : 0.0;
      s.curvature = std::tan(s.steering) / p.vehicle.L2;
      m.samples.push_back(s);
    }
    p.maneuvers.push_back(m);
    apply_speed_profile(p, limits);
    double vmax = 0.0;
    for (const PlanSample& s : p.maneuvers.front().samples) vmax = std::max(vmax, std::abs(s.v));
    return vmax;
  };
  EXPECT_LT(cruise(PlanPostProcessor::default_limits()), 0.3);  // 0.4 * 0.6 rad/s / (1 rad/m)
  EXPECT_GE(cruise(OnlineClRrtParams{}.speed), 0.5 - 1e-9);
}

TEST(OnlineClRrt, EffectiveZoneRemovesNodesAndTheirSubtrees) {
  Online o;
  o.initialise();
  const int before = o.planner.update(5.0, o.at_start(), {}).stats.alive_nodes;
  ASSERT_GT(before, 20);
  // A standing car in the middle of the yard (no prediction: extra zone).
  DynamicObstacle c = car("parked", {45.0, 30.0, 0.0}, 0.0, 0.0, 0.0, 0.0);
  c.prediction.clear();
  const OnlineVerdict v = o.planner.update(5.1, o.at_start(), {c});
  EXPECT_GT(v.stats.removed_by_objects, 0);
  EXPECT_FALSE(o.planner.last_removed().empty());
  // No branch of the remaining tree passes through the car's zone (shape + zone + extra).
  const double zone = o.scene.safety.car + o.scene.safety.unpredicted_extra;
  for (const ClRrtTreeEdge& e : o.planner.tree())
    for (const Point2& p : e.truck)
      EXPECT_FALSE(std::abs(p.x - 45.0) < 2.25 + zone && std::abs(p.y - 30.0) < 0.95 + zone)
          << p.x << " " << p.y;
}

TEST(OnlineClRrt, TreeSamplingKeepsTheTreeBounded) {
  OnlineClRrtParams p;
  p.max_nodes = 150;
  p.keep_nodes = 80;
  p.iterations_per_update = 60;
  Online o(p);
  o.initialise();
  int sampled = 0, peak = 0;
  for (int i = 0; i < 40; ++i) {
    const OnlineVerdict v = o.planner.update(1.0 + 0.1 * i, o.at_start(), {});
    sampled += v.stats.removed_by_sampling;
    peak = std::max(peak, v.stats.alive_nodes);
  }
  // The sampling runs (it keeps keep_nodes nodes and their paths to the slot, then the frame
  // grows): the tree stays near max_nodes while 40 frames of 60 iterations would add 2400.
  EXPECT_GT(sampled, 0);
  EXPECT_LT(peak, 3 * p.max_nodes);
}

// The crossing tests put the car 12 m ahead on the first maneuver. The post-processed speed
// profile of the default planner (40 % of the steering rate, PlanPostProcessor) is slow on
// this scene's curved first maneuver: the truck nominally gets there after ~22 s, beyond the
// default 20 s horizon, so the horizon is widened to keep the crossing inside it.
OnlineClRrtParams crossing_params() {
  OnlineClRrtParams p;
  p.horizon = 40.0;
  return p;
}

TEST(OnlineClRrt, SmoothStopBeforeAPredictedCrossing) {
  Online o(crossing_params());
  o.initialise();
  const Plan plan = *o.planner.current();
  ASSERT_GT(plan.maneuvers.front().length(), 20.0);
  const Crossing c = crossing(plan, 5, 12.0, 2.0, 10.0);
  const OnlineVerdict v = o.planner.update(10.0, c.truck, {c.obstacle});
  EXPECT_EQ(v.action, OnlineAction::SmoothStop);
  EXPECT_EQ(v.reason, OnlineReason::PredictedCollision);
  EXPECT_EQ(v.conflict_object, "car");
  // The bodies reach into the car's zone before the axle reaches the crossing point.
  EXPECT_LT(v.conflict_distance, 12.5);
  EXPECT_GT(v.conflict_distance, 4.0);
  EXPECT_NEAR(v.stop_distance, 2.0 * 2.0 / (2.0 * o.planner.params().comfort_decel), 1e-9);
  EXPECT_LE(v.stop_distance, v.conflict_distance - o.planner.params().stop_margin);
  // The same car an hour later is no concern: the trajectory is followed.
  Online o2;
  o2.initialise();
  const Crossing late = crossing(*o2.planner.current(), 5, 12.0, 2.0, 3600.0);
  const OnlineVerdict v2 = o2.planner.update(10.0, c.truck, {late.obstacle});
  EXPECT_EQ(v2.action, OnlineAction::Continue);
}

TEST(OnlineClRrt, EmergencyStopWhenTheCollisionIsTooCloseForASmoothStop) {
  Online o;
  o.initialise();
  const Crossing c = crossing(*o.planner.current(), 5, 4.0, 2.78, 10.0);
  const OnlineVerdict v = o.planner.update(10.0, c.truck, {c.obstacle});
  EXPECT_EQ(v.action, OnlineAction::EmergencyStop);
  EXPECT_EQ(v.reason, OnlineReason::NoFeasibleTrajectory);
  EXPECT_DOUBLE_EQ(v.decel, o.planner.params().emergency_decel);
}

TEST(OnlineClRrt, ResumesWhenTheWayClears) {
  Online o(crossing_params());
  o.initialise();
  const Crossing c = crossing(*o.planner.current(), 5, 12.0, 1.0, 10.0);
  ASSERT_NE(o.planner.update(10.0, c.truck, {c.obstacle}).action, OnlineAction::Continue);
  OnlineTruckState standing = c.truck;
  standing.speed = 0.0;
  // The truck keeps standing while the car could still meet it at the crossing; it resumes
  // only when, even arriving at its earliest, it finds the car gone.
  bool resumed = false;
  for (double t = 10.5; t < c.pass_time + 14.0 && !resumed; t += 0.5) {
    const OnlineVerdict v = o.planner.update(t, standing, {c.obstacle});
    if (v.action == OnlineAction::Continue) {
      EXPECT_EQ(v.reason, OnlineReason::Resumed);
      EXPECT_GT(t + 0.9 * c.tau - 0.5, c.pass_time + 1.0);
      resumed = true;
    } else if (v.action == OnlineAction::Switched) {
      // A detour is allowed only if it is feasible.
      ASSERT_TRUE(v.trajectory);
      EXPECT_FALSE(o.planner.first_conflict(*v.trajectory, 0, 0, t, true));
      resumed = true;
    } else {
      EXPECT_EQ(v.action, OnlineAction::SmoothStop);
      EXPECT_EQ(v.stop_distance, 0.0);
    }
  }
  EXPECT_TRUE(resumed);
}

TEST(OnlineClRrt, SwitchesAtStandstillWhenTheCurrentTrajectoryStaysBlocked) {
  Online o(crossing_params());
  o.initialise();
  const Plan old = *o.planner.current();
  // A car parks on the trajectory 15 m ahead and stays (prediction: standing for a minute).
  const auto& s = old.maneuvers.front().samples;
  std::size_t j = 0;
  while (j + 1 < s.size() && s[j].s < 15.0) ++j;
  const DynamicObstacle blocker =
      car("blocker", {s[j].x_truck, s[j].y_truck, s[j].beta}, 0.0, 0.0, 0.0, 600.0);
  OnlineTruckState standing = o.at_start();
  standing.maneuver = 0;
  bool switched = false;
  for (int i = 0; i < 600 && !switched; ++i) {
    const OnlineVerdict v = o.planner.update(20.0 + 0.1 * i, standing, {blocker});
    if (v.action == OnlineAction::Switched) {
      switched = true;
      ASSERT_TRUE(v.trajectory && v.trajectory->solved());
      EXPECT_FALSE(o.planner.first_conflict(*v.trajectory, 0, 0, 20.0 + 0.1 * i, true));
    } else {
      EXPECT_EQ(v.action, OnlineAction::SmoothStop);
      EXPECT_EQ(v.reason, OnlineReason::PredictedCollision);
    }
  }
  EXPECT_TRUE(switched);
}

TEST(OnlineClRrt, WaitsSwitchAfterSecondsBeforeTakingADetour) {
  // A car parks on the trajectory; the truck stands blocked from t = 20 s. Without a wait the
  // first candidate is switched to at t0; with switch_after the same (seeded) planner keeps the
  // truck standing until 20 s + switch_after, then switches.
  auto first_switch = [](double switch_after) {
    OnlineClRrtParams p = crossing_params();
    p.switch_after = switch_after;
    Online o(p);
    o.initialise();
    const auto& s = o.planner.current()->maneuvers.front().samples;
    std::size_t j = 0;
    while (j + 1 < s.size() && s[j].s < 15.0) ++j;
    const DynamicObstacle blocker =
        car("blocker", {s[j].x_truck, s[j].y_truck, s[j].beta}, 0.0, 0.0, 0.0, 600.0);
    OnlineTruckState standing = o.at_start();
    standing.maneuver = 0;
    for (int i = 0; i < 800; ++i) {
      const double t = 20.0 + 0.1 * i;
      const OnlineVerdict v = o.planner.update(t, standing, {blocker});
      if (v.action == OnlineAction::Switched) return t;
      EXPECT_EQ(v.action, OnlineAction::SmoothStop);
    }
    return -1.0;
  };
  const double t0 = first_switch(0.0);
  ASSERT_GT(t0, 0.0);
  const double wait = (t0 - 20.0) + 2.0;
  const double t1 = first_switch(wait);
  EXPECT_GE(t1, 20.0 + wait - 1e-9);
  EXPECT_LT(t1, 20.0 + wait + 10.0);
  OnlineClRrtParams bad;
  bad.switch_after = -1.0;
  EXPECT_THROW(Online{bad}, std::invalid_argument);
}

TEST(OnlineClRrt, AdoptedTrajectoryIsCheckedStoppedForAndResumedFromTheProgress) {
  // A run's offline plan instead of the initialisation: a first online tree's trajectory,
  // handed to a fresh planner whose own tree is still empty.
  Online grown;
  grown.initialise();
  const Plan plan = *grown.planner.current();
  Online o(crossing_params());
  EXPECT_THROW(o.planner.adopt(Plan{}), std::invalid_argument);
  o.planner.adopt(plan);
  ASSERT_TRUE(o.planner.current());
  EXPECT_TRUE(o.planner.candidates().empty());
  // No initialisation: the first update continues on it, without objects.
  OnlineVerdict v = o.planner.update(0.0, o.at_start(), {});
  EXPECT_EQ(v.action, OnlineAction::Continue);
  EXPECT_EQ(v.reason, OnlineReason::None);
  // A crossing car ahead: a smooth stop for that car.
  const Crossing c = crossing(plan, 5, 12.0, 1.0, 10.0);
  v = o.planner.update(10.0, c.truck, {c.obstacle});
  EXPECT_EQ(v.action, OnlineAction::SmoothStop);
  EXPECT_EQ(v.conflict_object, "car");
  // The rest to resume on starts at the tracked progress (sample 5 of maneuver 0), re-profiled
  // from standstill, and keeps the end in the slot.
  const auto rest = o.planner.rest_of_current();
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->first_maneuver, 0);
  EXPECT_EQ(o.planner.progress_sample(), 5);
  ASSERT_EQ(rest->plan.maneuvers.size(), plan.maneuvers.size());
  const PlanSample& r0 = rest->plan.maneuvers.front().samples.front();
  const PlanSample& p5 = plan.maneuvers.front().samples[5];
  EXPECT_DOUBLE_EQ(r0.x_truck, p5.x_truck);
  EXPECT_DOUBLE_EQ(r0.s, 0.0);
  EXPECT_DOUBLE_EQ(r0.v, 0.0);
  EXPECT_GT(std::abs(rest->plan.maneuvers.front().samples[10].v), 0.0);
  EXPECT_EQ(rest->plan.maneuvers.front().samples.size(), plan.maneuvers.front().samples.size() - 5);
  EXPECT_DOUBLE_EQ(rest->plan.maneuvers.back().samples.back().x_trailer,
                   plan.maneuvers.back().samples.back().x_trailer);
}

TEST(OnlineClRrt, DeterministicForASeed) {
  auto run = [](std::uint64_t seed) {
    Online o({}, seed);
    o.initialise();
    const Crossing c = crossing(*o.planner.current(), 5, 20.0, 2.0, 10.0);
    std::vector<double> xs;
    for (int i = 0; i < 10; ++i) {
      const OnlineVerdict v = o.planner.update(10.0 + 0.1 * i, c.truck, {c.obstacle});
      xs.push_back(v.stats.alive_nodes);
      xs.push_back(v.conflict_distance);
    }
    xs.push_back(o.planner.current()->maneuvers.front().samples.back().x_truck);
    return xs;
  };
  EXPECT_EQ(run(7), run(7));
}

TEST(OnlineClRrt, RejectsInvalidParameters) {
  const Scenario sc = dock_scene();
  const TwoLevelCollisionChecker chk(sc);
  OnlineClRrtParams p;
  p.emergency_decel = 0.5;  // below comfort_decel
  EXPECT_THROW(OnlineClRrt(sc.vehicle, p, make_clrrt_problem(sc), chk, sc.safety, 1),
               std::invalid_argument);
  OnlineClRrtParams q;
  q.init_drivable_wait = -1.0;
  EXPECT_THROW(OnlineClRrt(sc.vehicle, q, make_clrrt_problem(sc), chk, sc.safety, 1),
               std::invalid_argument);
}

// Candidates whose plan is the accepted rollout come first (then the merging fallbacks), each
// kind cheapest first; with init_drivable_wait the first trajectory is a rolled-out one when the
// tree offers any (here: it starts exactly at the truck, which the merging connection need not).
TEST(OnlineClRrt, RolledOutCandidatesArePreferred) {
  Online o;
  o.initialise();
  const PlanSample& first = o.planner.current()->maneuvers.front().samples.front();
  EXPECT_NEAR(first.x_trailer, o.scene.initial.x, 1e-6);
  EXPECT_NEAR(first.y_trailer, o.scene.initial.y, 1e-6);
  int seen = 0;
  for (int i = 0; i < 30; ++i) {
    o.planner.update(1.0 + 0.1 * i, o.at_start(), {});
    const auto& c = o.planner.candidates();
    seen = std::max(seen, static_cast<int>(c.size()));
    for (std::size_t k = 1; k < c.size(); ++k) {
      EXPECT_TRUE(c[k - 1].rolled || !c[k].rolled) << k;
      if (c[k - 1].rolled == c[k].rolled) EXPECT_LE(c[k - 1].cost, c[k].cost) << k;
    }
  }
  EXPECT_GT(seen, 0);
}

}  // namespace
}  // namespace dockpilot

// server/io/PlanningPipeline: planner construction by name (shared by the CLI and the daemon) and
// the post-processing chain of 1.4 on a real plan of the standard set.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanningPipeline.hpp"
#include "io/ScenarioJson.hpp"
#include "io/SelectorJson.hpp"

namespace dockpilot {
namespace {

const std::string kScene =
    std::string(DOCKPILOT_SOURCE_DIR) + "/tests/data/scenarios/standard/docking_s1_p1_e07_c2.json";

TEST(PlanningPipeline, MakesThePlannersByNameAndRefusesOthers) {
  const VehicleParams v;
  io::PlannerOptions with_selector;  // the daemon reads the selector once and passes it
  with_selector.selector =
      std::make_shared<const SelectorModel>(io::load_selector_file(io::default_selector_path()));
  for (const char* name : {"iam", "cascade", "clrrt"}) {
    EXPECT_TRUE(io::is_planner_name(name));
    const std::unique_ptr<Planner> p = io::make_planner(name, v, with_selector);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->name(), name);
  }
  EXPECT_FALSE(io::is_planner_name("astar"));
  try {
    io::make_planner("astar", v);
    FAIL() << "unknown planner accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'astar'"), std::string::npos) << e.what();
  }
}

TEST(PlanningPipeline, ClRrtKeepsItsTreeOnlyWhenAsked) {
  const Scenario sc = load_scenario_file(kScene);
  TwoLevelCollisionChecker chk(sc);
  for (bool record : {false, true}) {
    io::PlannerOptions o;
    o.record_tree = record;
    const std::unique_ptr<Planner> p = io::make_planner("clrrt", sc.vehicle, o);
    PlanningRequest req(sc, chk);
    req.seed = 3;
    PlannerData data;
    p->plan(req, &data);
    ASSERT_TRUE(data.clrrt.has_value());
    ASSERT_GT(data.clrrt->trees, 0);
    EXPECT_EQ(!data.tree.empty(), record);
    EXPECT_FALSE(data.selector.has_value());  // no cascade ran
  }
}

TEST(PlanningPipeline, CascadeHandsOverItsSelectorAndTheClRrtFigures) {
  const Scenario sc = load_scenario_file(kScene);
  TwoLevelCollisionChecker chk(sc);
  io::PlannerOptions o;
  o.selector =
      std::make_shared<const SelectorModel>(io::load_selector_file(io::default_selector_path()));
  const std::unique_ptr<Planner> p = io::make_planner("cascade", sc.vehicle, o);
  PlanningRequest req(sc, chk);
  req.seed = 3;
  PlannerData data;
  const Plan plan = p->plan(req, &data);
  ASSERT_TRUE(data.selector.has_value());
  EXPECT_EQ(data.selector->mu_l, plan.stats.mu_l);
  EXPECT_EQ(data.selector->choose_iam, plan.stats.iam_chosen);
  // The CL-RRT's figures exactly when the plan is the CL-RRT's.
  EXPECT_EQ(data.clrrt.has_value(), plan.planner == "clrrt") << plan.planner;
  // No PlannerData asked for: the same plan.
  const Plan again = p->plan(req);
  EXPECT_EQ(again.status, plan.status);
  EXPECT_EQ(again.sample_count(), plan.sample_count());
}

TEST(PlanningPipeline, PostProcessedPlanIsSmoothedAndSpeedProfiled) {
  const Scenario sc = load_scenario_file(kScene);
  TwoLevelCollisionChecker chk(sc);
  const std::unique_ptr<Planner> p = io::make_planner("iam", sc.vehicle);
  PlanningRequest req(sc, chk);
  const Plan raw = p->plan(req);
  ASSERT_TRUE(raw.solved()) << to_string(raw.status);
  for (const auto& m : raw.maneuvers)
    for (const auto& s : m.samples) ASSERT_EQ(s.v, 0.0);  // a planner sets no speeds

  const PostProcessed pp = PlanPostProcessor().process(raw, chk, sc.initial);
  ASSERT_TRUE(pp.drivable);
  EXPECT_NE(pp.smoothing, SmoothingStatus::Rejected);
  const SpeedLimits lim;
  double t_prev = -1.0;
  for (const auto& m : pp.plan.maneuvers) {
    const double sign = m.direction == Direction::Forward ? 1.0 : -1.0;
    EXPECT_EQ(m.samples.front().v, 0.0);
    EXPECT_EQ(m.samples.back().v, 0.0);
    double vmax = 0.0;
    for (const auto& s : m.samples) {
      EXPECT_GE(s.t, t_prev);
      t_prev = s.t;
      EXPECT_GE(sign * s.v, 0.0);
      EXPECT_LE(std::abs(s.v), sign > 0 ? lim.v_forward : lim.v_reverse);
      vmax = std::max(vmax, std::abs(s.v));
    }
    EXPECT_GT(vmax, 0.1);
  }
  // An unsolved plan passes through unchanged and is not drivable.
  Plan none = raw;
  none.status = PlanStatus::NoSolution;
  const PostProcessed np = PlanPostProcessor().process(none, chk, sc.initial);
  EXPECT_FALSE(np.drivable);
  EXPECT_EQ(np.plan.sample_count(), raw.sample_count());
}

// DrivablePlanSearch with a second thread (the attempt after a failing one started beside it)
// concludes the attempts in the same order: the same plan, failures and seeds as one thread,
// on cases of the standard set that need 5-7 attempts (no budget, so no clock decides).
TEST(PlanningPipeline, TwoSearchThreadsGiveTheSamePlanAsOne) {
  struct Case {
    const char* stem;
    std::uint64_t seed;
  };
  for (const Case& c : {Case{"docking_s1_p4_e08_c3", 3}, Case{"maze_s1_p3_e01_c1", 3},
                        Case{"docking_s1_p4_e02_c3", 2}}) {
    SCOPED_TRACE(c.stem);
    const Scenario sc = load_scenario_file(std::string(DOCKPILOT_SOURCE_DIR) +
                                           "/tests/data/scenarios/standard/" + c.stem + ".json");
    const TwoLevelCollisionChecker chk(sc);
    const TwoLevelCollisionChecker margin(io::with_tracking_margin(sc, io::kTrackingMargin));
    DrivablePlanResult r[2];
    for (int threads : {1, 2}) {
      io::PlannerOptions o;
      o.search_threads = threads;
      io::DrivablePlanning planning = io::make_drivable_planning("cascade", sc.vehicle, o);
      ASSERT_EQ(planning.search->threads(), threads);
      PlanningRequest req(sc, chk);
      req.seed = c.seed;
      r[threads - 1] = planning.search->search(req, sc.initial, &margin);
    }
    EXPECT_EQ(r[0].attempts, r[1].attempts);
    EXPECT_EQ(r[0].failures, r[1].failures);
    EXPECT_EQ(r[0].accepted_attempt, r[1].accepted_attempt);
    EXPECT_EQ(r[0].accepted_seed, r[1].accepted_seed);
    EXPECT_EQ(r[0].found(), r[1].found());
    const Plan& a = r[0].processed.plan;
    const Plan& b = r[1].processed.plan;
    ASSERT_EQ(a.maneuvers.size(), b.maneuvers.size());
    for (std::size_t m = 0; m < a.maneuvers.size(); ++m) {
      ASSERT_EQ(a.maneuvers[m].samples.size(), b.maneuvers[m].samples.size());
      for (std::size_t k = 0; k < a.maneuvers[m].samples.size(); ++k) {
        EXPECT_EQ(a.maneuvers[m].samples[k].x_trailer, b.maneuvers[m].samples[k].x_trailer);
        EXPECT_EQ(a.maneuvers[m].samples[k].y_trailer, b.maneuvers[m].samples[k].y_trailer);
        EXPECT_EQ(a.maneuvers[m].samples[k].t, b.maneuvers[m].samples[k].t);
      }
    }
    // The cases need several attempts, so the second thread had work.
    EXPECT_GE(r[0].attempts, 2);
  }
}

}  // namespace
}  // namespace dockpilot

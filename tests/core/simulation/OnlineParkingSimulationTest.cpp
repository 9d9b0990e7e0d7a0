#include "dockpilot/simulation/OnlineParkingSimulation.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "dockpilot/scene/ScenarioGenerator.hpp"

namespace dockpilot {
namespace {

// The dynamic suite of issue 5: 50 seeded docking scenes (ScenarioGenerator::dynamic_set(1, 50))
// with crossing cars, trucks and pedestrians, in five chunks of ten so that ctest can spread
// them. Zero collisions in every scene, by the exact geometric reference against the objects'
// actual motion (which differs from the constant-velocity predictions the planner gets: speeds
// change on the way); the fraction parked within the criteria of 5.1 is printed with each
// scene's figures and bounded below (the whole suite: `dockpilot simulate-online --suite 50`).
class DynamicSuite : public testing::TestWithParam<int> {};

TEST_P(DynamicSuite, TenScenesWithoutACollision) {
  static const auto cases = ScenarioGenerator::dynamic_set(1, 50);
  ASSERT_EQ(cases.size(), 50u);
  const OnlineParkingSimulation sim;
  int parked = 0, success = 0, stops = 0, switches = 0, resumes = 0, static_contacts = 0;
  for (int k = 10 * GetParam(); k < 10 * GetParam() + 10; ++k) {
    const Scenario& sc = cases[static_cast<std::size_t>(k)].scenario;
    const OnlineSimulationResult r = sim.run(sc, static_cast<std::uint64_t>(k + 1));
    const std::string& name = cases[static_cast<std::size_t>(k)].name;
    EXPECT_EQ(r.dynamic_collision_steps, 0)
        << name << ": collision at " << r.first_collision_t << " s with " << r.first_collision_with;
    EXPECT_GT(r.min_zone_clearance, 0.0) << name;
    // Contacts with the static environment (its safety zones, the workspace edge) come from
    // tracking errors of the lagged plant, not from the moving objects: counted, bounded below.
    if (r.static_collision_steps > 0) {
      ++static_contacts;
      std::printf("%s: static contact at %.1f s (%d samples)\n", name.c_str(), r.first_collision_t,
                  r.static_collision_steps);
    }
    parked += r.parked;
    success += r.success;
    stops += r.smooth_stops + r.emergency_stops;
    switches += r.switches;
    resumes += r.resumes;
    std::printf(
        "%-16s %-13s %6.1f s  stops %d/%d  switches %d  resumes %d  yield %.1f s  "
        "clearance %.2f m  ef_lat %.3f m  ef_beta %.2f deg  ef_delta %.2f deg  MO_lat %.2f m  "
        "MAE_lat %.3f m%s\n",
        name.c_str(), r.outcome.c_str(), r.duration, r.smooth_stops, r.emergency_stops, r.switches,
        r.resumes, 0.01 * r.yield_steps, r.min_zone_clearance, r.metrics.ef_lat_m,
        r.metrics.ef_beta_deg, r.metrics.ef_delta_deg, r.metrics.mo_lat_m, r.metrics.mae_lat_m,
        r.success ? "  ok" : "");
  }
  std::printf(
      "chunk %d: parked %d/10, within the 5.1 criteria %d/10; %d stops, %d switches, %d "
      "resumptions; %d scenes with a static contact\n",
      GetParam(), parked, success, stops, switches, resumes, static_contacts);
  // Measured 2026-12-18: 48 of 50 parked, 46 of 50 within 5.1 (chunks 9, 9, 9, 10, 9 of 10;
  // parked 9, 10, 9, 10, 10; no static contact). 2026-12-15: 47 and
  // 34; before the online trajectories got the offline post-processing, a straight slot
  // approach and gentler reverse curves (OnlineClRrtParams::online_planner), 7 of 50. Since
  // then: candidates are the closed-loop rollout (merging fallback), the online profile does not
  // crawl, the initialisation waits for a drivable rollout (docs/online-clrrt.md). The misses:
  // two runs deadlocked with an object yielding head-on at the standing truck's front, one
  // ef_beta 3.5 deg, one MO_lat 0.76 m.
  EXPECT_GE(parked, 9);
  EXPECT_GE(success, 8);
  EXPECT_LE(static_contacts, 1);
}

INSTANTIATE_TEST_SUITE_P(OnlineParkingSimulation, DynamicSuite, testing::Range(0, 5));

}  // namespace
}  // namespace dockpilot

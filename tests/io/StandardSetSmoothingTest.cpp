// The G2 smoothing measured on every IAM plan of the standard scenario set: start/end poses
// kept, curvature continuous, |K| <= K_max, steering rate at the planned speed <= alpha_rate_max,
// and the smoothed plan re-checked (never passed on unchecked).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/ScenarioJson.hpp"
#include "dockpilot/planning/IamPlanner.hpp"
#include "dockpilot/trajectory/BetaSplineSmoother.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

TEST(StandardSetSmoothing, EveryIamPlanIsG2WithinLimitsAndChecked) {
  const auto dir = std::filesystem::path(DOCKPILOT_SOURCE_DIR) / "tests/data/scenarios/standard";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 100u);
  int plans = 0;
  for (const auto& f : files) {
    const Scenario sc = load_scenario_file(f);
    TwoLevelCollisionChecker chk(sc);
    PlanningRequest req(sc, chk);
    const Plan raw = IamPlanner(sc.vehicle).plan(req);
    if (!raw.solved()) continue;
    ++plans;
    const SmoothingResult r = BetaSplineSmoother(sc.vehicle).smooth(raw, &chk);
    if (r.status == SmoothingStatus::Rejected) continue;  // the checked raw plan is used
    Plan p = r.plan;
    apply_speed_profile(p, SpeedLimits{});
    for (std::size_t k = 0; k < p.maneuvers.size(); ++k) {
      const auto& a = raw.maneuvers[k].samples;
      const auto& b = p.maneuvers[k].samples;
      for (auto [pa, pb] : {std::pair{a.front(), b.front()}, std::pair{a.back(), b.back()}}) {
        EXPECT_NEAR(pa.x_truck, pb.x_truck, 1e-9) << f;
        EXPECT_NEAR(pa.y_truck, pb.y_truck, 1e-9) << f;
        EXPECT_NEAR(std::remainder(pa.beta - pb.beta, 2 * M_PI), 0.0, 1e-9) << f;
      }
      double jump = 0.0, raw_jump = 0.0;
      for (std::size_t i = 1; i < b.size(); ++i) {
        jump = std::max(jump, std::abs(b[i].curvature - b[i - 1].curvature));
        const double dt = b[i].t - b[i - 1].t;
        ASSERT_GT(dt, 0.0);
        EXPECT_LE(std::abs(b[i].steering - b[i - 1].steering) / dt, sc.vehicle.alpha_rate_max) << f;
      }
      for (std::size_t i = 1; i < a.size(); ++i)
        raw_jump = std::max(raw_jump, std::abs(a[i].curvature - a[i - 1].curvature));
      if (raw_jump > 1e-3) {
        EXPECT_LT(jump, 0.1 * raw_jump) << f;
      }
      for (const auto& s : b) {
        EXPECT_LE(std::abs(s.curvature), sc.vehicle.max_curvature()) << f;
        EXPECT_TRUE(chk.is_valid(s.truck_state())) << f;
      }
    }
    // The last sample is still exactly in the slot.
    const ParkingSlot* slot = find_slot(sc, sc.target_slot);
    EXPECT_NEAR(p.maneuvers.back().samples.back().x_trailer, slot->pose.x, 1e-6) << f;
    EXPECT_NEAR(p.maneuvers.back().samples.back().y_trailer, slot->pose.y, 1e-6) << f;
  }
  EXPECT_GT(plans, 10);
}

}  // namespace
}  // namespace dockpilot

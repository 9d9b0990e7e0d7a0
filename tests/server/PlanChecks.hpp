#pragma once
// Checks on plan documents (the plan format) shared by daemon_tests and daemon_integration_tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace dockpilot::server::test {

/// The plan went through the shared post-processing (PlanPostProcessor::process): t is non-decreasing over
/// the whole plan and increasing inside each maneuver, v has the maneuver's sign within the speed
/// limits (+2.78 m/s forward, -1.39 m/s reverse), is zero at both ends of every maneuver (so at
/// every direction change) and reaches a real cruise speed in between.
inline void expect_speed_profiled(const nlohmann::json& plan) {
  ASSERT_FALSE(plan["maneuvers"].empty());
  double t_prev = -1.0;
  for (const auto& m : plan["maneuvers"]) {
    const bool fwd = m["direction"] == "forward";
    const auto& ss = m["samples"];
    ASSERT_GE(ss.size(), 2u);
    EXPECT_EQ(ss.front()["v"].get<double>(), 0.0);
    EXPECT_EQ(ss.back()["v"].get<double>(), 0.0);
    EXPECT_GE(ss.front()["t"].get<double>(), t_prev);
    double vmax = 0.0;
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const double v = ss[i]["v"], t = ss[i]["t"];
      if (i > 0) {
        EXPECT_GT(t, ss[i - 1]["t"].get<double>()) << "sample " << i;
      }
      if (fwd) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 2.78 + 1e-9);
      } else {
        EXPECT_LE(v, 0.0);
        EXPECT_GE(v, -1.39 - 1e-9);
      }
      vmax = std::max(vmax, std::abs(v));
    }
    // Maneuvers shorter than a few metres cannot reach a high cruise speed; any real one moves.
    EXPECT_GT(vmax, 0.1) << "maneuver of " << ss.back()["s"] << " m";
    t_prev = ss.back()["t"];
  }
  EXPECT_GT(t_prev, 0.0);
}

}  // namespace dockpilot::server::test

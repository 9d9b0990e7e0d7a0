// Runs the real `dockpilot bench control --only cases` (a few seconds) and checks that its JSON
// follows api/schemas/bench_control.schema.json and that every kinematic thesis row is judged
// by the issue's definitions: MO_lat is the largest |e_lat| after the first crossing, or of the
// whole run when the start is on the path (the circle), never the after-rise figure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "../io/SchemaTestUtil.hpp"
#include "CliRun.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Target {
  double t_max = -1.0, mo_max = -1.0, ess_max = -1.0;
};

TEST(BenchControlCli, CasesAreJudgedByTheIssueDefinitions) {
  char tmpl[] = "/tmp/dockpilot_benchctl_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const fs::path out = dir / "bench.json";
  const auto run = dockpilot::test::run_cli("bench control --only cases --json " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  const json doc = dockpilot::test::load_json(out.string());
  fs::remove_all(dir);
  const dockpilot::test::SchemaChecker schema(std::string(DOCKPILOT_SOURCE_DIR) +
                                              "/api/schemas/bench_control.schema.json");
  EXPECT_EQ(schema.errors(doc), "");

  // Table 6.8 as the issue states it.
  const std::map<std::string, Target> targets = {{"straight_reverse_rate20", {-1.0, 0.09, 0.004}},
                                                 {"straight_reverse_rate15", {-1.0, 0.09, 0.004}},
                                                 {"straight_reverse_rate10", {-1.0, 0.09, 0.004}},
                                                 {"circle_reverse", {80.0, 9.9, 0.12}},
                                                 {"figure8_reverse_a", {11.8, -1.0, 0.04}},
                                                 {"figure8_reverse_b", {8.2, -1.0, 0.04}},
                                                 {"figure8_forward", {8.6, -1.0, -1.0}}};
  std::size_t judged = 0;
  for (const json& c : doc.at("cases")) {
    const std::string id = c.at("id");
    const std::string plant = c.at("plant");
    if (plant == "lagged" && id.rfind("straight_reverse", 0) == 0) {
      // The stabiliser told the plant's steering delay does not jackknife the small rig.
      EXPECT_EQ(c.at("status"), "converged") << id;
    }
    const auto t = targets.find(id);
    if (plant != "kinematic" || t == targets.end()) continue;
    ++judged;
    const Target& g = t->second;
    bool meets = c.at("converged").get<bool>();
    if (g.t_max >= 0.0) meets = meets && c.at("t_converge_s").get<double>() <= g.t_max;
    if (g.mo_max >= 0.0) meets = meets && c.at("mo_lat_m").get<double>() <= g.mo_max;
    if (g.ess_max >= 0.0) meets = meets && c.at("ess_lat_m").get<double>() <= g.ess_max;
    EXPECT_EQ(c.at("meets_thesis").get<bool>(), meets) << id;
    if (id == "circle_reverse") {
      // The on-path start: MO_lat includes the turn-round and is at least the after-rise MO.
      EXPECT_GE(c.at("mo_lat_m").get<double>(), c.at("mo_lat_after_rise_m").get<double>());
      EXPECT_TRUE(meets) << c.dump();
    }
  }
  EXPECT_EQ(judged, targets.size());
}

// The open-loop bound finds a sequence for every _b start, no faster than the trailer can move
// sideways, and never ranks worse than its seed (the cascade's own steering replayed) when the
// seed itself ends at the equilibrium.
TEST(BenchControlCli, OpenLoopBoundIsNoWorseThanTheCascadeSeed) {
  char tmpl[] = "/tmp/dockpilot_benchbound_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const fs::path out = dir / "bench.json";
  const auto run =
      dockpilot::test::run_cli("bench control --only bounds --quick --json " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  const json doc = dockpilot::test::load_json(out.string());
  fs::remove_all(dir);
  const dockpilot::test::SchemaChecker schema(std::string(DOCKPILOT_SOURCE_DIR) +
                                              "/api/schemas/bench_control.schema.json");
  EXPECT_EQ(schema.errors(doc), "");
  ASSERT_GE(doc.at("bounds").size(), 4u);
  for (const json& b : doc.at("bounds")) {
    const std::string id = b.at("id");
    ASSERT_EQ(id.rfind("figure8_reverse_b", 0), 0u) << id;
    ASSERT_FALSE(b.at("open_loop_t_converge_s").is_null()) << id;
    // The trailer axle moves at |v| = 1 m/s at most: 0.9 m to the 0.1 m band take >= 0.9 s.
    EXPECT_GE(b.at("open_loop_t_converge_s").get<double>(), 0.9) << id;
    EXPECT_GE(b.at("horizon_s").get<double>(), b.at("cascade_t_converge_s").get<double>()) << id;
    if (!b.at("seed_t_converge_s").is_null()) {
      EXPECT_LE(b.at("open_loop_t_converge_s").get<double>(),
                b.at("seed_t_converge_s").get<double>())
          << id;
    }
  }
}

}  // namespace

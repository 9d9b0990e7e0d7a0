// The Figure 6.26 picture of a whole run, parsed with a real XML parser.
#include "io/RunSvg.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "XmlTestUtil.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/ScenarioJson.hpp"
#include "dockpilot/planning/IamPlanner.hpp"
#include "dockpilot/trajectory/BetaSplineSmoother.hpp"
#include "dockpilot/trajectory/ClosedLoopConnection.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

using test::XmlNode;

const XmlNode* group(const XmlNode& root, const std::string& id) {
  for (const XmlNode* g : root.all("g"))
    if (g->attrs.count("id") && g->attrs.at("id") == id) return g;
  return nullptr;
}

std::vector<const XmlNode*> with_stroke(const XmlNode& n, const std::string& el,
                                        const std::string& colour) {
  std::vector<const XmlNode*> out;
  for (const XmlNode* p : n.all(el))
    if (p->attrs.count("stroke") && p->attrs.at("stroke") == colour) out.push_back(p);
  return out;
}

std::size_t point_count(const XmlNode& polyline) {
  std::istringstream in(polyline.attrs.at("points"));
  std::size_t n = 0;
  for (std::string tok; in >> tok;) ++n;
  return n;
}

struct RunFixture {
  Scenario sc;
  Plan plan;
  ExecutionResult run;
  double connection_length = 0.0;
};

// An IAM plan of a standard case, driven from a start 0.6 m to the left of the planned one and
// yawed by 0.08 rad, so that the connection (4.5) has something to do.
RunFixture make_run() {
  RunFixture f;
  f.sc = load_scenario_file(std::filesystem::path(DOCKPILOT_SOURCE_DIR) /
                            "tests/data/scenarios/standard/docking_s1_p1_e07_c2.json");
  TwoLevelCollisionChecker chk(f.sc);
  PlanningRequest req(f.sc, chk);
  const Plan raw = IamPlanner(f.sc.vehicle).plan(req);
  EXPECT_TRUE(raw.solved());
  TruckAxleState t = to_truck_axle(f.sc.initial, f.sc.vehicle);
  t.x -= 0.6 * std::sin(t.beta);
  t.y += 0.6 * std::cos(t.beta);
  t.beta += 0.08;
  t.delta += 0.08;
  const TrailerAxleState actual = to_trailer_axle(t, f.sc.vehicle);
  const ConnectionResult c = ClosedLoopConnection(f.sc.vehicle).connect(raw, actual, &chk);
  EXPECT_EQ(c.status, ConnectionStatus::Connected);
  f.connection_length = c.plan.maneuvers.front().samples[c.simulated_samples - 1].s;
  f.plan = BetaSplineSmoother(f.sc.vehicle).smooth(c.plan, &chk).plan;
  apply_speed_profile(f.plan, SpeedLimits{});
  f.run = PlanExecutor(f.sc.vehicle).run(f.plan, actual);
  EXPECT_EQ(f.run.status, ExecutionStatus::Completed);
  return f;
}

TEST(RunSvg, DrawsPlannedPathsByDirectionDrivenPathsAndTimePlots) {
  const RunFixture f = make_run();
  ASSERT_EQ(f.plan.maneuvers.size(), 2u);
  ASSERT_EQ(f.plan.maneuvers[0].direction, Direction::Forward);
  const std::string doc = io::run_svg(f.sc, f.plan, f.run, f.connection_length);
  const auto parsed = test::parse_xml(doc);
  ASSERT_TRUE(parsed.ok) << parsed.error;
  const XmlNode& root = *parsed.root;
  namespace c = io::run_colours;

  // (a) planned forward path black with one point per sample of the forward maneuver, the
  // reverse one red, the driven truck and trailer paths with one point per driven sample.
  const XmlNode* path = group(root, "panel-path");
  ASSERT_NE(path, nullptr);
  const auto black = with_stroke(*path, "polyline", c::kPlannedForward);
  const auto red = with_stroke(*path, "polyline", c::kPlannedReverse);
  ASSERT_EQ(black.size(), 1u);
  ASSERT_EQ(red.size(), 1u);
  EXPECT_EQ(point_count(*black[0]), f.plan.maneuvers[0].samples.size());
  EXPECT_EQ(point_count(*red[0]), f.plan.maneuvers[1].samples.size());
  const auto truck = with_stroke(*path, "polyline", c::kDrivenTruck);
  const auto trailer = with_stroke(*path, "polyline", c::kDrivenTrailer);
  ASSERT_EQ(truck.size(), 1u);
  ASSERT_EQ(trailer.size(), 1u);
  EXPECT_EQ(point_count(*truck[0]), f.run.driven.size());
  EXPECT_EQ(point_count(*trailer[0]), f.run.driven.size());
  const auto conn = with_stroke(*path, "polyline", c::kConnection);
  ASSERT_EQ(conn.size(), 1u);
  EXPECT_GT(point_count(*conn[0]), 10u);
  EXPECT_LT(point_count(*conn[0]), f.plan.maneuvers[0].samples.size());
  // The scene is drawn under the data: the target slot and the obstacles are polygons there.
  EXPECT_GT(path->all("polygon").size(), f.sc.slots.size());

  // (b) lateral error: forward black, reverse red, the forward maneuver shaded grey.
  const XmlNode* elat = group(root, "panel-lateral-error");
  ASSERT_NE(elat, nullptr);
  EXPECT_EQ(with_stroke(*elat, "polyline", c::kPlannedForward).size(), 1u);
  EXPECT_EQ(with_stroke(*elat, "polyline", c::kPlannedReverse).size(), 1u);
  std::size_t bands = 0;
  for (const XmlNode* r : elat->all("rect"))
    bands += r->attrs.count("fill") && r->attrs.at("fill") == c::kForwardBand;
  EXPECT_EQ(bands, 1u);

  // (c) steering, (d) beta, delta and the final desired heading.
  const XmlNode* steer = group(root, "panel-steering");
  ASSERT_NE(steer, nullptr);
  ASSERT_EQ(with_stroke(*steer, "polyline", c::kSteering).size(), 1u);
  EXPECT_EQ(point_count(*with_stroke(*steer, "polyline", c::kSteering)[0]), f.run.driven.size());
  const XmlNode* yaw = group(root, "panel-yaw");
  ASSERT_NE(yaw, nullptr);
  EXPECT_EQ(with_stroke(*yaw, "polyline", c::kBeta).size(), 1u);
  EXPECT_EQ(with_stroke(*yaw, "polyline", c::kDelta).size(), 1u);
  EXPECT_EQ(with_stroke(*yaw, "line", c::kFinalHeading).size(), 1u);
  // The metrics are in the header.
  EXPECT_NE(doc.find("ef_lat"), std::string::npos);
  EXPECT_NE(doc.find("MO_lat"), std::string::npos);
}

TEST(RunSvg, AnUndrivenPlanStillGivesAWellFormedPicture) {
  const RunFixture f = make_run();
  const std::string doc = io::run_svg(f.sc, f.plan, ExecutionResult{});
  const auto parsed = test::parse_xml(doc);
  ASSERT_TRUE(parsed.ok) << parsed.error;
  const XmlNode* path = group(*parsed.root, "panel-path");
  ASSERT_NE(path, nullptr);
  EXPECT_EQ(with_stroke(*path, "polyline", io::run_colours::kPlannedForward).size(), 1u);
  EXPECT_TRUE(with_stroke(*path, "polyline", io::run_colours::kConnection).empty());
}

}  // namespace
}  // namespace dockpilot

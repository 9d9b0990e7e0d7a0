// The committed hard set (tests/data/scenarios/hard): every feasible scene's certificate passes
// the exact check, and every infeasible scene is blocked by an argument checked here on its own
// geometry, independently of the generator and of any planner.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <sstream>
#include <string>

#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "io/ScenarioCertificate.hpp"
#include "io/ScenarioJson.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace {

using namespace dockpilot;
namespace fs = std::filesystem;
const fs::path kHard = fs::path(DOCKPILOT_SOURCE_DIR) / "tests/data/scenarios/hard";

std::map<std::string, Scenario> hard_scenes() {
  std::map<std::string, Scenario> out;
  for (const auto& e : fs::directory_iterator(kHard))
    if (e.path().extension() == ".json")
      out.emplace(e.path().stem().string(), load_scenario_file(e.path()));
  return out;
}

bool exact_collides(const Scenario& s, const TrailerAxleState& P) {
  return ExactCollisionReference(s).exact_collides(to_truck_axle(P, s.vehicle));
}

TrailerAxleState parked(const ParkingSlot& sl) {
  return {sl.pose.yaw, sl.pose.yaw, sl.pose.x, sl.pose.y};
}

/// The trailer axle lies inside the trailer footprint, which may not touch an occupied cell
/// (closed squares) nor leave the workspace the grid covers; so along any collision-free motion
/// the axle point stays in free cells, crossing between two of them only through a shared edge
/// (at a shared corner all four cells must be free). Two points in different 4-connected free
/// components cannot be joined.
bool grid_separates(const OccupancyGrid& g, double ax, double ay, double bx, double by) {
  auto cell = [&](double x, double y) {
    return std::pair{static_cast<int>(std::floor((x - g.origin_x) / g.resolution)),
                     static_cast<int>(std::floor((y - g.origin_y) / g.resolution))};
  };
  const auto [c0, r0] = cell(ax, ay);
  const auto [c1, r1] = cell(bx, by);
  if (g.occupied(c0, r0) || g.occupied(c1, r1)) return true;
  std::vector<std::uint8_t> seen(g.cells.size(), 0);
  std::queue<std::pair<int, int>> q;
  q.push({c0, r0});
  seen[static_cast<std::size_t>(r0) * g.width + c0] = 1;
  while (!q.empty()) {
    const auto [c, r] = q.front();
    q.pop();
    if (c == c1 && r == r1) return false;
    for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nc = c + dc, nr = r + dr;
      if (nc < 0 || nr < 0 || nc >= g.width || nr >= g.height || g.occupied(nc, nr)) continue;
      auto& v = seen[static_cast<std::size_t>(nr) * g.width + nc];
      if (v) continue;
      v = 1;
      q.push({nc, nr});
    }
  }
  return true;
}

TEST(HardSet, HasEveryKindAndEverySceneSaysWhetherItIsFeasible) {
  const auto scenes = hard_scenes();
  EXPECT_GE(scenes.size(), 30u);
  EXPECT_LE(scenes.size(), 40u);
  std::map<std::string, int> kinds;
  for (const auto& [name, s] : scenes) {
    ASSERT_TRUE(s.expected) << name;
    EXPECT_FALSE(s.expected->why.empty()) << name;
    EXPECT_EQ(s.expected->certified.has_value(), s.expected->feasible) << name;
    ++kinds[s.expected->kind];
  }
  for (const char* k :
       {"funnel", "narrow_slot", "far_start", "hitch_behind", "long_trailer", "parallel",
        "kinked_corridor", "bug_trap", "walled_slot", "too_narrow", "enclosed_start", "slot_taken"})
    EXPECT_GE(kinds[k], 1) << k;
}

TEST(HardSet, EveryCertifiedSceneHasACertificateThatPassesTheExactCheck) {
  int certified = 0;
  for (const auto& [name, s] : hard_scenes()) {
    const fs::path file = kHard / "certificates" / (name + ".json");
    if (!s.expected || !s.expected->feasible) {
      EXPECT_FALSE(fs::exists(file)) << name << ": infeasible scenes have no certificate";
      continue;
    }
    // Feasible but uncertified: no certificate claimed (README lists them).
    if (!*s.expected->certified) {
      EXPECT_FALSE(fs::exists(file)) << name;
      continue;
    }
    ASSERT_TRUE(fs::exists(file)) << name;
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    const io::Certificate c = io::certificate_from_json(nlohmann::json::parse(ss.str()));
    const io::CertificateCheck chk = io::check_certificate(s, c);
    EXPECT_TRUE(chk.ok) << name << ": " << chk.reason;
    EXPECT_LE(chk.start_error, 0.05) << name;
    EXPECT_LE(chk.end_error, 0.05) << name;
    ++certified;
  }
  EXPECT_GE(certified, 20);
}

TEST(HardSet, EveryInfeasibleSceneIsGeometricallyBlocked) {
  int infeasible = 0;
  for (const auto& [name, s] : hard_scenes()) {
    if (!s.expected || s.expected->feasible) continue;
    ++infeasible;
    const ParkingSlot* sl = find_slot(s, s.target_slot);
    ASSERT_NE(sl, nullptr) << name;
    ASSERT_TRUE(s.grid) << name;
    const std::string& kind = s.expected->kind;
    // The start is never the trivial reason: the rig stands free.
    EXPECT_FALSE(exact_collides(s, s.initial)) << name;
    if (kind == "walled_slot" || kind == "enclosed_start") {
      EXPECT_TRUE(grid_separates(*s.grid, s.initial.x, s.initial.y, sl->pose.x, sl->pose.y))
          << name << ": the start's free cells reach the slot pose";
    } else if (kind == "too_narrow") {
      EXPECT_LT(sl->width, s.vehicle.trailer.width) << name;
      EXPECT_TRUE(exact_collides(s, parked(*sl))) << name << ": the parked rig fits";
    } else if (kind == "slot_taken") {
      EXPECT_TRUE(exact_collides(s, parked(*sl))) << name << ": the slot is free";
    } else {
      ADD_FAILURE() << name << ": no argument for infeasible kind '" << kind << "'";
    }
  }
  EXPECT_GE(infeasible, 5);
}

TEST(HardSet, FeasibleScenesStartAndEndFree) {
  for (const auto& [name, s] : hard_scenes()) {
    if (!s.expected || !s.expected->feasible) continue;
    const ParkingSlot* sl = find_slot(s, s.target_slot);
    ASSERT_NE(sl, nullptr) << name;
    EXPECT_FALSE(exact_collides(s, s.initial)) << name;
    EXPECT_FALSE(exact_collides(s, parked(*sl))) << name;
  }
}

}  // namespace

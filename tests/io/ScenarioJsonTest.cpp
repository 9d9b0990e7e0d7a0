#include "io/ScenarioJson.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace dockpilot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = DOCKPILOT_SOURCE_DIR;

json example() {
  std::ifstream in(kSource / "api/schemas/examples/scenario.example.json");
  return json::parse(in);
}

/// Asserts that doc is rejected with exactly this pointer (and a reason containing `why`).
void expect_error(const json& doc, const std::string& pointer, const std::string& why = "") {
  try {
    (void)scenario_from_json(doc);
    ADD_FAILURE() << "accepted, expected error at " << pointer;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    if (!why.empty()) {
      EXPECT_NE(e.reason().find(why), std::string::npos) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(pointer.empty() ? "(document)" : pointer),
              std::string::npos);
  }
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("dockpilot_io_" + name + "_" +
                      std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ScenarioJson, ExampleParsesWithItsValues) {
  const Scenario s = scenario_from_json(example());
  EXPECT_EQ(s.layout, Layout::Docking);
  EXPECT_DOUBLE_EQ(s.workspace.x_max, 60.0);
  ASSERT_TRUE(s.grid.has_value());
  EXPECT_EQ(s.grid->width, 6);
  EXPECT_TRUE(s.grid->occupied(0, 0));
  EXPECT_TRUE(s.grid->occupied(1, 1));
  EXPECT_FALSE(s.grid->occupied(2, 0));
  EXPECT_FALSE(s.grid->occupied(0, 2));
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].type, ObstacleType::Truck);
  EXPECT_TRUE(std::holds_alternative<Polygon>(s.obstacles[2].shape));
  ASSERT_EQ(s.dynamic_obstacles.size(), 1u);
  EXPECT_EQ(s.dynamic_obstacles[0].prediction.size(), 3u);
  EXPECT_EQ(s.slots.size(), 3u);
  EXPECT_EQ(s.slots[1].neighbours, (std::vector<std::string>{"D1", "D3"}));
  EXPECT_EQ(s.target_slot, "D2");
  EXPECT_DOUBLE_EQ(s.initial.y, 14.0);
  // Partial sections keep the documented defaults for the fields not given.
  EXPECT_DOUBLE_EQ(s.safety.bicycle, SafetyZones{}.bicycle);
  EXPECT_DOUBLE_EQ(s.vehicle.trailer.length, 13.6);
  EXPECT_DOUBLE_EQ(s.vehicle.gamma_max, VehicleParams{}.gamma_max);
}

TEST(ScenarioJson, RoundTripIsExactAndTextIsStable) {
  Scenario s = scenario_from_json(example());
  // Values that do not print short: the text must still carry them exactly.
  s.initial.beta = 0.1 + 0.2;
  s.initial.delta = std::nextafter(0.3, 1.0);
  s.slots[0].pose.x = 26.0 + 1.0 / 3.0;
  s.obstacles[1].shape = OrientedBox{{50.123456789012345, 4.0, -2.9999999999999996}, 4.5, 1.8};
  const std::string text = scenario_to_string(s);
  const Scenario r = scenario_from_json(json::parse(text));
  EXPECT_EQ(r.initial.beta, s.initial.beta);
  EXPECT_EQ(r.initial.delta, s.initial.delta);
  EXPECT_EQ(r.slots[0].pose.x, 26.0 + 1.0 / 3.0);
  EXPECT_EQ(std::get<OrientedBox>(r.obstacles[1].shape).center.x, 50.123456789012345);
  EXPECT_EQ(std::get<OrientedBox>(r.obstacles[1].shape).center.yaw, -2.9999999999999996);
  EXPECT_EQ(r.grid->cells, s.grid->cells);
  EXPECT_EQ(scenario_to_string(r), text);  // byte-identical second generation
  EXPECT_EQ(text.back(), '\n');
  // Arrays of numbers stay on one line (readable diffs of run-length grids).
  EXPECT_NE(text.find("\"cells_rle\": [0,2,4,2,16]"), std::string::npos) << text;
}

TEST(ScenarioJson, RoundTripOfAGridWithOccupiedFirstAndLastCell) {
  Scenario s = scenario_from_json(example());
  s.grid->cells.assign(24, 0);
  s.grid->cells.front() = 1;
  s.grid->cells.back() = 1;
  const json j = scenario_to_json(s);
  EXPECT_EQ(j["occupancy"]["cells_rle"], json::parse("[0,1,22,1]"));
  EXPECT_EQ(scenario_from_json(j).grid->cells, s.grid->cells);
}

TEST(ScenarioJson, SaveAndLoadFileRoundTrip) {
  const fs::path d = temp_dir("save");
  const Scenario s = scenario_from_json(example());
  save_scenario_file(s, d / "a.json");
  const Scenario r = load_scenario_file(d / "a.json");
  save_scenario_file(r, d / "b.json");
  std::ifstream a(d / "a.json"), b(d / "b.json");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  EXPECT_FALSE(fs::exists(d / "a.json.tmp"));
  fs::remove_all(d);
}

// One test per kind of error, each asserting the JSON pointer it names.

TEST(ScenarioJsonErrors, MissingField) {
  json j = example();
  j["slots"][1].erase("depth");
  expect_error(j, "/slots/1/depth", "missing required field");
  j = example();
  j.erase("initial");
  expect_error(j, "/initial", "missing");
}

TEST(ScenarioJsonErrors, WrongType) {
  json j = example();
  j["workspace"]["x_max"] = "60";
  expect_error(j, "/workspace/x_max", "must be a number");
  j = example();
  j["occupancy"]["width"] = 6.5;
  expect_error(j, "/occupancy/width", "must be an integer");
  j = example();
  j["slots"] = json::object();
  expect_error(j, "/slots", "must be an array");
}

TEST(ScenarioJsonErrors, NonFiniteNumber) {
  json j = example();
  j["initial"]["x"] = std::numeric_limits<double>::infinity();
  expect_error(j, "/initial/x", "finite");
  j = example();
  j["static_obstacles"][1]["box"]["yaw"] = std::nan("");
  expect_error(j, "/static_obstacles/1/box/yaw", "finite");
}

TEST(ScenarioJsonErrors, HugeNumberInAFileIsRejected) {
  const fs::path d = temp_dir("huge");
  std::string text = example().dump();
  const std::string from = "\"x_max\":60.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"x_max\":1e400");
  std::ofstream(d / "huge.json") << text;
  try {
    (void)load_scenario_file(d / "huge.json");
    ADD_FAILURE() << "accepted 1e400";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "");
    EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(ScenarioJsonErrors, UnknownField) {
  json j = example();
  j["slots"][0]["widht"] = 4.0;
  expect_error(j, "/slots/0/widht", "unknown field");
}

TEST(ScenarioJsonErrors, ZeroSizeGrid) {
  json j = example();
  j["occupancy"]["width"] = 0;
  j["occupancy"]["cells"] = json::array();
  expect_error(j, "/occupancy/width", "zero-size grid");
  j = example();
  j["occupancy"]["resolution"] = 0.0;
  expect_error(j, "/occupancy/resolution", "must be > 0");
}

TEST(ScenarioJsonErrors, CellCountMismatch) {
  json j = example();
  j["occupancy"]["cells"].erase(0);
  expect_error(j, "/occupancy/cells", "width * height = 24");
  j = example();
  j["occupancy"].erase("cells");
  j["occupancy"]["cells_rle"] = json::parse("[10, 3]");
  expect_error(j, "/occupancy/cells_rle", "runs sum to 13");
  j["occupancy"]["cells_rle"] = json::parse("[10, 30]");
  expect_error(j, "/occupancy/cells_rle", "more than");
  j["occupancy"]["cells"] = json::array();
  expect_error(j, "/occupancy", "not both");
}

TEST(ScenarioJsonErrors, CellValueNotBinary) {
  json j = example();
  j["occupancy"]["cells"][5] = 2;
  expect_error(j, "/occupancy/cells/5", "0 (free) or 1");
}

TEST(ScenarioJsonErrors, SlotOutsideTheWorkspace) {
  json j = example();
  j["slots"][2]["pose"]["y"] = 38.0;  // closed edge at 41.6 > y_max 40
  expect_error(j, "/slots/2", "outside the workspace");
}

TEST(ScenarioJsonErrors, SelfIntersectingPolygon) {
  json j = example();
  // A bow tie: edges 0-1 and 2-3 cross.
  j["static_obstacles"][2]["polygon"] =
      json::parse(R"([{"x":54,"y":14},{"x":59,"y":22},{"x":59,"y":14},{"x":54,"y":22}])");
  expect_error(j, "/static_obstacles/2/polygon", "self-intersects");
}

TEST(ScenarioJsonErrors, ClockwisePolygon) {
  json j = example();
  auto& p = j["static_obstacles"][2]["polygon"];
  std::reverse(p.begin(), p.end());
  expect_error(j, "/static_obstacles/2/polygon", "counter-clockwise");
}

TEST(ScenarioJsonErrors, NonIncreasingPredictionTimes) {
  json j = example();
  j["dynamic_obstacles"][0]["prediction"][2]["t"] = 5.0;
  expect_error(j, "/dynamic_obstacles/0/prediction/2/t", "strictly increasing");
}

TEST(ScenarioJsonErrors, UnknownObstacleType) {
  json j = example();
  j["static_obstacles"][1]["type"] = "tractor";
  expect_error(j, "/static_obstacles/1/type", "unknown obstacle type 'tractor'");
}

TEST(ScenarioJsonErrors, UnknownTargetSlot) {
  json j = example();
  j["target_slot"] = "D9";
  expect_error(j, "/target_slot", "unknown slot id 'D9'");
}

TEST(ScenarioJsonErrors, UnknownNeighbour) {
  json j = example();
  j["slots"][0]["neighbours"][0] = "D7";
  expect_error(j, "/slots/0/neighbours/0", "unknown slot id 'D7'");
}

TEST(ScenarioJsonErrors, NegativeSizes) {
  json j = example();
  j["static_obstacles"][0]["box"]["width"] = -2.55;
  expect_error(j, "/static_obstacles/0/box/width", "must be > 0");
  j = example();
  j["slots"][0]["width"] = -4.0;
  expect_error(j, "/slots/0/width", "must be > 0");
  j = example();
  j["safety_zones"]["pedestrian"] = -0.1;
  expect_error(j, "/safety_zones/pedestrian", ">= 0");
  j = example();
  j["vehicle"]["L1"] = -9.0;
  expect_error(j, "/vehicle/L1", "must be > 0");
}

TEST(ScenarioJsonErrors, DuplicateIds) {
  json j = example();
  j["static_obstacles"][1]["id"] = "parked_trailer";
  expect_error(j, "/static_obstacles/1/id", "duplicate");
  j = example();
  j["slots"][2]["id"] = "D1";
  expect_error(j, "/slots/2/id", "duplicate");
}

TEST(ScenarioJsonErrors, ShapeMissingOrAmbiguous) {
  json j = example();
  j["static_obstacles"][1].erase("box");
  expect_error(j, "/static_obstacles/1", "missing shape");
  j = example();
  j["static_obstacles"][2]["box"] = j["static_obstacles"][1]["box"];
  expect_error(j, "/static_obstacles/2", "not both");
}

TEST(ScenarioJsonErrors, HitchAngleBeyondTheVehicleBound) {
  json j = example();
  j["initial"]["beta"] = 0.9;  // > 45 deg
  expect_error(j, "/initial/beta", "gamma_max");
}

TEST(ScenarioJsonErrors, WrongFormatVersion) {
  json j = example();
  j["format_version"] = 2;
  expect_error(j, "/format_version", "unsupported version");
}

TEST(ScenarioJsonErrors, DocumentNotAnObjectAndBadSyntax) {
  expect_error(json::array(), "", "must be an object");
  const fs::path d = temp_dir("syntax");
  std::ofstream(d / "bad.json") << "{\"format_version\": 1,";
  try {
    (void)load_scenario_file(d / "bad.json");
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "");
    EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos);
  }
  try {
    (void)load_scenario_file(d / "missing.json");
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
  fs::remove_all(d);
}

// PGM map references (ROS map_server convention).

json with_map(const std::string& image, double negate = 0) {
  json j = example();
  j["occupancy"] = {{"image", image},          {"resolution", 0.5},    {"origin", {1.0, 2.0, 0.0}},
                    {"occupied_thresh", 0.65}, {"free_thresh", 0.196}, {"negate", negate}};
  j["occupancy"]["negate"] = static_cast<int>(negate);
  return j;
}

TEST(ScenarioJsonMap, PgmReferenceIsReadRelativeToTheScenarioFile) {
  const fs::path d = temp_dir("map");
  fs::create_directories(d / "maps");
  // 3 x 2 image, top row first: black (occupied) at top-left, grey 128 (unknown) top-right.
  std::ofstream(d / "maps/site.pgm", std::ios::binary) << "P2\n3 2\n255\n0 255 128\n255 255 0\n";
  std::ofstream(d / "scene.json") << with_map("maps/site.pgm").dump();
  const Scenario s = load_scenario_file(d / "scene.json");
  ASSERT_TRUE(s.grid);
  EXPECT_EQ(s.grid->width, 3);
  EXPECT_EQ(s.grid->height, 2);
  EXPECT_DOUBLE_EQ(s.grid->origin_x, 1.0);
  EXPECT_DOUBLE_EQ(s.grid->resolution, 0.5);
  // Grid row 0 is the bottom = image row 1.
  EXPECT_FALSE(s.grid->occupied(0, 0));
  EXPECT_FALSE(s.grid->occupied(1, 0));
  EXPECT_TRUE(s.grid->occupied(2, 0));
  EXPECT_TRUE(s.grid->occupied(0, 1));
  EXPECT_FALSE(s.grid->occupied(1, 1));
  EXPECT_TRUE(s.grid->occupied(2, 1));  // unknown counts as occupied
  // Written back, the grid is inline.
  const json out = scenario_to_json(s);
  EXPECT_TRUE(out["occupancy"].contains("cells_rle"));
  EXPECT_FALSE(out["occupancy"].contains("image"));
  fs::remove_all(d);
}

TEST(ScenarioJsonMap, NegateInvertsTheImage) {
  const fs::path d = temp_dir("negate");
  std::ofstream(d / "m.pgm", std::ios::binary) << "P2\n2 1\n255\n0 255\n";
  std::ofstream(d / "scene.json") << with_map("m.pgm", 1).dump();
  const Scenario s = load_scenario_file(d / "scene.json");
  EXPECT_FALSE(s.grid->occupied(0, 0));
  EXPECT_TRUE(s.grid->occupied(1, 0));
  fs::remove_all(d);
}

TEST(ScenarioJsonMap, MissingImageAndRotatedMapAndForbiddenFiles) {
  const fs::path d = temp_dir("mapbad");
  ScenarioReadOptions opt;
  opt.base_dir = d;
  try {
    (void)scenario_from_json(with_map("nope.pgm"), opt);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/occupancy/image");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
  json j = with_map("nope.pgm");
  j["occupancy"]["origin"][2] = 0.3;
  try {
    (void)scenario_from_json(j, opt);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/occupancy/origin/2");
  }
  opt.allow_image_files = false;
  try {
    (void)scenario_from_json(with_map("nope.pgm"), opt);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/occupancy/image");
    EXPECT_NE(e.reason().find("not allowed"), std::string::npos);
  }
  fs::remove_all(d);
}

}  // namespace
}  // namespace dockpilot

// dockpilot render, run as a real process on real files.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "CliRun.hpp"

namespace {

using namespace dockpilot::test;
namespace fs = std::filesystem;
const fs::path kSource = DOCKPILOT_SOURCE_DIR;

TEST(RenderCli, DrawsEveryPartOfTheExample) {
  const fs::path out = fs::temp_directory_path() / "dockpilot_render_example.svg";
  fs::remove(out);
  const CliRun r =
      run_cli("render " + (kSource / "api/schemas/examples/scenario.example.json").string() +
              " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string svg = slurp(out);
  ASSERT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Slot ids and the target, the moving object's id and its prediction end time.
  for (const char* text : {">D1<", ">D2<", ">D3<", ">walker<", "t=10 s", "target D2"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
  // 3 slots + workspace + target ghost (2) + 3 static (halo + shape) + walker (3 ghosts + halo +
  // shape) + truck + trailer = 19 polygons at least.
  EXPECT_GE(count_of(svg, "<polygon"), 19u);
  // Two occupied runs in the example grid (rows 0 and 1 of 2 cells each).
  EXPECT_NE(svg.find("id=\"occupancy\""), std::string::npos);
  fs::remove(out);
}

TEST(RenderCli, BadScenarioNamesThePointerAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "dockpilot_render_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  nlohmann::json j =
      nlohmann::json::parse(slurp(kSource / "api/schemas/examples/scenario.example.json"));
  j["slots"][0]["width"] = -1.0;
  std::ofstream(dir / "bad.json") << j.dump();
  const CliRun r =
      run_cli("render " + (dir / "bad.json").string() + " --out " + (dir / "bad.svg").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/slots/0/width: must be > 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad.svg"));
  EXPECT_FALSE(fs::exists(dir / "bad.svg.tmp"));
  const CliRun u = run_cli("render --bogus");
  EXPECT_EQ(u.code, 2);
  fs::remove_all(dir);
}

}  // namespace

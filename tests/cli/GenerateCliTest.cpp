// dockpilot generate, run as a real process: same seed -> byte-identical files, and the committed
// standard set is exactly what its documented command regenerates.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "CliRun.hpp"
#include "io/ScenarioJson.hpp"

namespace {

using namespace dockpilot::test;
namespace fs = std::filesystem;
const fs::path kSource = DOCKPILOT_SOURCE_DIR;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dockpilot_generate_" + name);
  fs::remove_all(d);
  return d;
}

/// file name -> content of every .json in dir.
std::map<std::string, std::string> json_files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json") out[e.path().filename().string()] = slurp(e.path());
  }
  return out;
}

TEST(GenerateCli, SameSeedGivesByteIdenticalFiles) {
  for (const char* layout : {"docking", "construction", "maze"}) {
    const fs::path a = fresh_dir(std::string("a_") + layout),
                   b = fresh_dir(std::string("b_") + layout);
    const std::string args =
        std::string("generate --layout ") + layout + " --seed 11 --count 6 --out ";
    const CliRun ra = run_cli(args + a.string());
    const CliRun rb = run_cli(args + b.string());
    ASSERT_EQ(ra.code, 0) << ra.output;
    ASSERT_EQ(rb.code, 0) << rb.output;
    const auto fa = json_files(a), fb = json_files(b);
    EXPECT_EQ(fa.size(), 6u);
    EXPECT_EQ(fa, fb) << layout;
    // Every file loads and validates, and re-serialises to the same bytes.
    for (const auto& [name, text] : fa) {
      const dockpilot::Scenario s = dockpilot::load_scenario_file(a / name);
      EXPECT_EQ(dockpilot::scenario_to_string(s), text) << name;
    }
    // Another seed gives other scenes.
    const fs::path c = fresh_dir(std::string("c_") + layout);
    ASSERT_EQ(run_cli(std::string("generate --layout ") + layout + " --seed 12 --count 6 --out " +
                      c.string())
                  .code,
              0);
    EXPECT_NE(json_files(c), fa);
    fs::remove_all(a);
    fs::remove_all(b);
    fs::remove_all(c);
  }
}

TEST(GenerateCli, CommittedStandardSetIsWhatTheDocumentedCommandRegenerates) {
  const fs::path committed = kSource / "tests/data/scenarios/standard";
  const std::string readme = slurp(committed / "README.md");
  const std::string cmd =
      "dockpilot generate --layout standard --seed 1 --out tests/data/scenarios/standard";
  ASSERT_NE(readme.find(cmd), std::string::npos) << "README.md must carry the regenerate command";
  const fs::path d = fresh_dir("standard");
  const CliRun r = run_cli("generate --layout standard --seed 1 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("docking 120 construction_site 12 maze 9"), std::string::npos)
      << r.output;
  const auto fresh = json_files(d), kept = json_files(committed);
  EXPECT_EQ(fresh.size(), 141u);
  ASSERT_EQ(fresh.size(), kept.size());
  for (const auto& [name, text] : fresh) {
    const auto it = kept.find(name);
    ASSERT_NE(it, kept.end()) << name << " is not committed";
    EXPECT_TRUE(it->second == text) << name << " differs from the committed file";
  }
  fs::remove_all(d);
}

TEST(GenerateCli, CommittedHardSetIsWhatTheDocumentedCommandRegenerates) {
  // Certification plans without a time budget (iteration budgets only), so the scenes, their
  // `certified` flags and the certificates are byte-identical on every run.
  const fs::path committed = kSource / "tests/data/scenarios/hard";
  const std::string readme = slurp(committed / "README.md");
  const std::string cmd =
      "dockpilot generate --layout hard --seed 1 --out tests/data/scenarios/hard";
  ASSERT_NE(readme.find(cmd), std::string::npos) << "README.md must carry the regenerate command";
  const fs::path d = fresh_dir("hard");
  const CliRun r = run_cli("generate --layout hard --seed 1 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* sub : {"", "certificates"}) {
    const auto fresh = json_files(d / sub), kept = json_files(committed / sub);
    EXPECT_GE(fresh.size(), 20u) << sub;
    EXPECT_EQ(fresh.size(), kept.size()) << sub;
    for (const auto& [name, text] : fresh) {
      const auto it = kept.find(name);
      ASSERT_NE(it, kept.end()) << sub << "/" << name << " is not committed";
      EXPECT_TRUE(it->second == text) << sub << "/" << name << " differs from the committed file";
    }
  }
  fs::remove_all(d);
}

TEST(GenerateCli, BadArgumentsNameTheOption) {
  const fs::path d = fresh_dir("bad");
  CliRun r = run_cli("generate --layout moon --seed 1 --out " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--layout"), std::string::npos) << r.output;
  r = run_cli("generate --layout docking --out " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--seed"), std::string::npos) << r.output;
  r = run_cli("generate --layout docking --seed -3 --out " + d.string());
  EXPECT_EQ(r.code, 2);
  r = run_cli("generate --layout docking --seed 1 --count 0 --out " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--count"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d));  // nothing written
}

}  // namespace

// Runs the real `dockpilot simulate` binary on real files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../io/SchemaTestUtil.hpp"
#include "../io/XmlTestUtil.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kCli = DOCKPILOT_CLI;
const std::string kRoot = DOCKPILOT_SOURCE_DIR;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class SimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dockpilot_simcli_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun run(const std::vector<std::string>& args) {
    std::string cmd = quote(kCli) + " simulate";
    for (const auto& a : args) cmd += " " + quote(a);
    const fs::path o = dir_ / "stdout.txt", e = dir_ / "stderr.txt";
    cmd += " >" + quote(o.string()) + " 2>" + quote(e.string());
    const int st = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = read_file(o);
    r.err = read_file(e);
    fs::remove(o);
    fs::remove(e);
    return r;
  }

  fs::path write_input(const json& j, const std::string& name = "in.json") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << j.dump(2);
    return p;
  }

  /// Files in the temp dir other than the given inputs.
  std::vector<std::string> stray_files(const std::vector<fs::path>& keep) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) {
      bool k = false;
      for (const auto& p : keep) k |= fs::equivalent(e.path(), p);
      if (!k) out.push_back(e.path().filename().string());
    }
    return out;
  }

  fs::path dir_;
};

json straight_reverse() {
  return json::parse(R"({
    "vehicle": {"L1": 9.0, "L2": 3.6, "H": 0.6},
    "direction": "reverse",
    "path": {"type": "straight", "start": [0, 0], "heading": 3.141592653589793, "length": 60},
    "initial_state": {"errors": {"lateral": 1.0}},
    "controller": {"type": "reverse_pure_pursuit_lq"},
    "speed": -1.39,
    "stop": {"duration": 80},
    "output": {"sample_period": 0.01}
  })");
}

/// The vehicle was never commanded outside its limits, row by row (every plant step).
void expect_within_limits(const json& out) {
  const auto& v = out["vehicle"];
  const double a_max = v["alpha_max"], rate = v["alpha_rate_max"], g_max = v["gamma_max"];
  const auto& tr = out["trajectory"];
  const auto& t = tr["t"];
  const auto& cmd = tr["steering_cmd"];
  const auto& act = tr["steering"];
  const auto& gamma = tr["gamma"];
  ASSERT_GT(t.size(), 10u);
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_LE(std::abs(cmd[i].get<double>()), a_max + 1e-12) << "row " << i;
    ASSERT_LE(std::abs(act[i].get<double>()), a_max + 1e-12) << "row " << i;
    ASSERT_LE(std::abs(gamma[i].get<double>()), g_max) << "row " << i;
    if (i > 0) {
      const double dt = t[i].get<double>() - t[i - 1].get<double>();
      ASSERT_LE(std::abs(cmd[i].get<double>() - cmd[i - 1].get<double>()), rate * dt + 1e-9)
          << "row " << i;
      ASSERT_LE(std::abs(act[i].get<double>() - act[i - 1].get<double>()), rate * dt + 1e-9)
          << "row " << i;
    }
  }
  EXPECT_LE(out["metrics"]["max_abs_steering_rad"].get<double>(), a_max + 1e-12);
  EXPECT_LE(out["metrics"]["max_abs_steering_rate_rad_s"].get<double>(), rate + 1e-9);
}

TEST_F(SimulateCli, ReverseStraightConvergesWithinLimits) {
  const fs::path in = write_input(straight_reverse());
  const fs::path out = dir_ / "out.json";
  const CliRun r = run({in.string(), "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("status: converged"), std::string::npos) << r.out;
  const json j = dockpilot::test::load_json(out.string());
  const dockpilot::test::SchemaChecker schema(kRoot + "/api/schemas/simulation_output.schema.json");
  EXPECT_EQ(schema.errors(j), "");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_LT(j["metrics"]["ef_lat_m"].get<double>(), 0.05);
  EXPECT_LT(std::abs(j["trajectory"]["e_lat"].back().get<double>()), 0.05);
  // Started 1 m off the line: the error must have come down from there.
  EXPECT_NEAR(std::abs(j["trajectory"]["e_lat"][0].get<double>()), 1.0, 1e-6);
  EXPECT_TRUE(j["metrics"]["converged"].get<bool>());
  expect_within_limits(j);
  // The speed stayed the commanded reverse speed (ideal speed plant).
  for (const auto& v : j["trajectory"]["v"]) ASSERT_DOUBLE_EQ(v.get<double>(), -1.39);
}

TEST_F(SimulateCli, ForwardArcConvergesWithinLimits) {
  json j = json::parse(R"({
    "direction": "forward",
    "path": {"type": "segments", "segments": [{"type": "straight", "length": 20},
             {"type": "arc", "radius": 30, "angle": 1.2}, {"type": "straight", "length": 30}]},
    "initial_state": {"errors": {"beta": 0.3, "lateral": -2.0}},
    "controller": {"type": "forward_pure_pursuit"},
    "speed": 2.78,
    "stop": {"duration": 60},
    "output": {"sample_period": 0.01}
  })");
  const fs::path in = write_input(j);
  const fs::path out = dir_ / "out.json";
  const CliRun r = run({in.string(), "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const json o = dockpilot::test::load_json(out.string());
  EXPECT_LT(o["metrics"]["ef_lat_m"].get<double>(), 0.1) << r.out;
  expect_within_limits(o);
}

TEST_F(SimulateCli, JsonGoesToStdoutWithoutOut) {
  json j = straight_reverse();
  j["stop"]["duration"] = 2.0;
  const fs::path in = write_input(j);
  const CliRun r = run({in.string()});
  EXPECT_EQ(r.code, 3) << r.err;  // 2 s cannot reach the end of 60 m: timeout
  const json o = json::parse(r.out);
  EXPECT_EQ(o["status"], "timeout");
  EXPECT_NE(r.err.find("status: timeout"), std::string::npos);
  EXPECT_TRUE(stray_files({in}).empty());
}

struct Bad {
  const char* what;
  std::string text;  // raw input file content
  const char* field;
};

TEST_F(SimulateCli, BadInputFailsNamingTheFieldAndWritesNothing) {
  const json good = straight_reverse();
  auto edit = [&](const char* ptr, const json& v) {
    json j = good;
    j[json::json_pointer(ptr)] = v;
    return j.dump();
  };
  auto drop = [&](const char* key) {
    json j = good;
    j.erase(key);
    return j.dump();
  };
  std::string nan_text = good.dump();
  nan_text.replace(nan_text.find("\"L1\":9.0"), 8, "\"L1\":NaN");
  const std::vector<Bad> cases = {
      {"negative wheelbase", edit("/vehicle/L1", -9.0), "/vehicle/L1"},
      {"zero wheelbase", edit("/vehicle/L2", 0.0), "/vehicle/L2"},
      {"NaN literal", nan_text, "/vehicle/L1"},
      {"huge number", edit("/vehicle/H", 1e200), "/vehicle/H"},
      {"missing field", drop("speed"), "/speed"},
      {"wrong type", edit("/stop/duration", "80"), "/stop/duration"},
      {"unknown controller", edit("/controller/type", "stanley"), "/controller/type"},
      {"speed sign", edit("/speed", 1.39), "/speed"},
      {"unknown field", edit("/vehicle/wheelbase", 3.0), "/vehicle/wheelbase"},
      {"truncated file", good.dump().substr(0, 40), "invalid JSON"},
  };
  const fs::path out = dir_ / "out.json", svg = dir_ / "out.svg";
  for (const auto& c : cases) {
    const fs::path in = dir_ / "bad.json";
    std::ofstream(in) << c.text;
    const CliRun r = run({in.string(), "--out", out.string(), "--svg", svg.string()});
    EXPECT_EQ(r.code, 2) << c.what;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << c.what << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.what;
    EXPECT_FALSE(fs::exists(out)) << c.what;
    EXPECT_FALSE(fs::exists(svg)) << c.what;
    EXPECT_TRUE(stray_files({in}).empty()) << c.what;
  }
  // An existing output is left as it was.
  std::ofstream(out) << "previous";
  const fs::path in = write_input(json::parse(edit("/vehicle/L1", -1.0)));
  EXPECT_EQ(run({in.string(), "--out", out.string()}).code, 2);
  EXPECT_EQ(read_file(out), "previous");
}

TEST_F(SimulateCli, UsageErrorsAndUnwritableOutputs) {
  EXPECT_EQ(run({}).code, 2);
  EXPECT_EQ(run({"a.json", "b.json"}).code, 2);
  EXPECT_EQ(run({"a.json", "--bogus"}).code, 2);
  const CliRun missing = run({(dir_ / "missing.json").string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("cannot read"), std::string::npos) << missing.err;

  json j = straight_reverse();
  j["stop"]["duration"] = 1.0;
  const fs::path in = write_input(j);
  // The JSON target's directory does not exist: nothing at all is written, not even the SVG.
  const fs::path svg = dir_ / "ok.svg";
  const CliRun r =
      run({in.string(), "--out", (dir_ / "no/such/dir/out.json").string(), "--svg", svg.string()});
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("no/such/dir/out.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(svg));
  EXPECT_TRUE(stray_files({in}).empty());
}

TEST_F(SimulateCli, DemoExampleParksAndPlots) {
  const fs::path out = dir_ / "demo.json", svg = dir_ / "demo.svg";
  const CliRun r = run(
      {kRoot + "/tools/examples/reverse_demo.json", "--out", out.string(), "--svg", svg.string()});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json j = dockpilot::test::load_json(out.string());
  EXPECT_EQ(j["status"], "converged") << r.out;
  EXPECT_EQ(j["input"]["direction"], "reverse");
  // The final-pose criteria of (5.1). MAE_lat depends on the start offset and the arc tracking
  // of the controller; it is printed (parking success) but not asserted here.
  const auto& m = j["metrics"];
  constexpr double k3deg = 3.0 * 3.14159265358979 / 180.0;
  EXPECT_LT(m["ef_lat_m"].get<double>(), 0.1) << r.out;
  EXPECT_LT(m["ef_beta_rad"].get<double>(), k3deg) << r.out;
  EXPECT_LT(m["ef_delta_rad"].get<double>(), k3deg) << r.out;
  EXPECT_LT(m["mo_lat_m"].get<double>(), 0.4) << r.out;
  EXPECT_NE(r.out.find("parking success"), std::string::npos);

  const auto doc = dockpilot::test::parse_xml(read_file(svg));
  ASSERT_TRUE(doc.ok) << doc.error;
  EXPECT_EQ(doc.root->name, "svg");
  std::vector<std::string> texts;
  for (const auto* t : doc.root->all("text")) texts.push_back(t->text);
  for (const char* want : {"Steering angle", "Hitch angle", "truck rear axle", "trailer axle",
                           "reference path", "+gamma_max", "-alpha_max"}) {
    EXPECT_NE(std::find(texts.begin(), texts.end(), want), texts.end()) << want;
  }
  // Footprints: one truck and one trailer polygon per snapshot (7 in the example).
  const dockpilot::test::XmlNode* fp = nullptr;
  for (const auto* g : doc.root->all("g")) {
    if (g->attrs.count("id") && g->attrs.at("id") == "footprints") fp = g;
  }
  ASSERT_NE(fp, nullptr);
  EXPECT_EQ(fp->all("polygon").size(), 14u);
  // Four panels: world plot and three time series, each with its own clip path for the data.
  EXPECT_GE(doc.root->all("clipPath").size(), 4u);
}

}  // namespace

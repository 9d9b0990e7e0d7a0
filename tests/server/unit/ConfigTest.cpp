#include <gtest/gtest.h>

#include "TestConfig.hpp"

using namespace dockpilot::server;
using namespace dockpilot::server::test;

static std::string error_of(const std::vector<std::string>& args) {
  try {
    load_config(args);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

static std::string error_of(const std::filesystem::path& dir, const nlohmann::json& j) {
  return error_of({"--config", write_config(dir, j)});
}

TEST(Config, ValidFileAndFlagOverrides) {
  TempDir d;
  Config c = load_config({"--config", write_config(d.path, config_json(d.path)), "--listen",
                          "0.0.0.0:9001", "--db", "/tmp/x.db"});
  EXPECT_EQ(c.listen_host, "0.0.0.0");
  EXPECT_EQ(c.listen_port, 9001);
  EXPECT_EQ(c.db_path, "/tmp/x.db");
  EXPECT_EQ(c.tokens.size(), 2u);
  EXPECT_EQ(c.planner_threads, 2);
  EXPECT_DOUBLE_EQ(c.vehicle.L1, 9.0);
  EXPECT_DOUBLE_EQ(c.telemetry_rate_hz, 20.0);
}

TEST(Config, DefaultListenIsLoopback8080) {
  TempDir d;
  Config c = load(d.path, config_json(d.path));
  EXPECT_EQ(c.listen_host, "127.0.0.1");
  EXPECT_EQ(c.listen_port, 8080);
}

TEST(Config, MissingOrInvalidSettingsAreNamed) {
  TempDir d;
  auto j = config_json(d.path);
  EXPECT_NE(error_of({}).find("--config"), std::string::npos);
  EXPECT_NE(error_of({"--config", "/nonexistent/x.json"}).find("cannot read"), std::string::npos);

  auto no_tokens = j;
  no_tokens.erase("tokens");
  EXPECT_NE(error_of(d.path, no_tokens).find("/tokens: is required"), std::string::npos);

  auto bad_role = j;
  bad_role["tokens"][1]["role"] = "admin";
  EXPECT_NE(error_of(d.path, bad_role).find("/tokens/1/role"), std::string::npos);

  auto short_token = j;
  short_token["tokens"][0]["token"] = "short";
  EXPECT_NE(error_of(d.path, short_token).find("/tokens/0/token"), std::string::npos);

  auto bad_l1 = j;
  bad_l1["vehicle"]["L1"] = -1.0;
  EXPECT_NE(error_of(d.path, bad_l1).find("/vehicle/L1: must be > 0"), std::string::npos);

  auto no_l2 = j;
  no_l2["vehicle"].erase("L2");
  EXPECT_NE(error_of(d.path, no_l2).find("/vehicle/L2: required field is missing"),
            std::string::npos);

  auto bad_can = j;
  bad_can["can"]["transport"] = "carrier-pigeon";
  EXPECT_NE(error_of(d.path, bad_can).find("/can/transport"), std::string::npos);

  auto unknown = j;
  unknown["http"] = {{"body_limit", 5}};
  EXPECT_NE(error_of(d.path, unknown).find("/http/body_limit: unknown setting"), std::string::npos);

  auto rate = j;
  rate["telemetry"]["rate_hz"] = 0;
  EXPECT_NE(error_of(d.path, rate).find("/telemetry/rate_hz"), std::string::npos);

  EXPECT_NE(
      error_of({"--config", write_config(d.path, j), "--listen", "nohostport"}).find("--listen"),
      std::string::npos);
  EXPECT_NE(error_of({"--config", write_config(d.path, j), "--bogus"}).find("unknown argument"),
            std::string::npos);

  // Overflowing numbers are named too.
  std::ofstream(d.path / "over.json") << R"({"vehicle": {"L1": 1e999}})";
  EXPECT_NE(error_of({"--config", (d.path / "over.json").string()}).find("/vehicle/L1"),
            std::string::npos);
}

TEST(Config, CanTruckSettingsAreValidatedAndNamed) {
  TempDir d;
  auto j = config_json(d.path);
  j["can"] = {{"transport", "unix"},
              {"local", "bus/daemon.sock"},
              {"remote", "/tmp/truck.sock"},
              {"feedback_timeout_s", 0.08}};
  const Config c = load(d.path, j);
  EXPECT_EQ(c.can.transport, "unix");
  EXPECT_EQ(c.can.local, (d.path / "bus/daemon.sock").lexically_normal().string());  // relative
  EXPECT_EQ(c.can.remote, "/tmp/truck.sock");
  EXPECT_EQ(c.can.interface, "dpbus0");
  EXPECT_DOUBLE_EQ(c.can.feedback_timeout_s, 0.08);
  EXPECT_TRUE(c.can.candump);

  auto no_remote = j;
  no_remote["can"].erase("remote");
  EXPECT_NE(error_of(d.path, no_remote).find("/can/remote: is required"), std::string::npos);
  auto same = j;
  same["can"]["remote"] = (d.path / "bus/daemon.sock").string();
  EXPECT_NE(error_of(d.path, same).find("/can/remote: must differ"), std::string::npos);
  auto slow = j;
  slow["can"]["feedback_timeout_s"] = 2.0;
  EXPECT_NE(error_of(d.path, slow).find("/can/feedback_timeout_s"), std::string::npos);
  auto not_bool = j;
  not_bool["can"]["candump"] = "yes";
  EXPECT_NE(error_of(d.path, not_bool).find("/can/candump"), std::string::npos);
  auto no_if = j;
  no_if["can"] = {{"transport", "socketcan"}};
  EXPECT_NE(error_of(d.path, no_if).find("/can/interface: is required"), std::string::npos);
  auto wide = j;
  wide["vehicle"]["alpha_max"] = 1.2;  // beyond SteeringCommand.TargetAngle's range
  EXPECT_NE(error_of(d.path, wide).find("/vehicle/alpha_max"), std::string::npos);
  auto brake = j;
  brake["control"] = {{"safety_decel", 0.0}};
  EXPECT_NE(error_of(d.path, brake).find("/control/safety_decel"), std::string::npos);
}

TEST(Config, ShippedExampleConfigurationsLoad) {
  for (const char* name : {"dockpilotd.example.json", "dockpilotd.trucksim.example.json"}) {
    const std::string path = std::string(DOCKPILOT_SOURCE_DIR) + "/config/" + name;
    Config c;
    EXPECT_NO_THROW(c = load_config({"--config", path})) << name;
    EXPECT_FALSE(c.can.transport.empty()) << name;
  }
}

TEST(Config, BoundsHaveDefaultsAndBadValuesNameTheSetting) {
  TempDir d;
  const Config defaults = load(d.path, config_json(d.path));
  EXPECT_EQ(defaults.max_connections, 128u);
  EXPECT_EQ(defaults.ws_max_clients, 32u);
  EXPECT_EQ(defaults.planner_max_queued, 64u);
  EXPECT_EQ(defaults.max_dynamic_objects, 256u);
  auto j = config_json(d.path);
  j["http"] = {{"max_connections", 5}};
  j["telemetry"] = {{"max_clients", 2}};
  j["planner"] = {{"max_queued", 3}};
  j["dynamic_objects"] = {{"max_objects", 4}};
  const Config c = load(d.path, j);
  EXPECT_EQ(c.max_connections, 5u);
  EXPECT_EQ(c.ws_max_clients, 2u);
  EXPECT_EQ(c.planner_max_queued, 3u);
  EXPECT_EQ(c.max_dynamic_objects, 4u);
  for (const char* ptr : {"/http/max_connections", "/telemetry/max_clients", "/planner/max_queued",
                          "/dynamic_objects/max_objects"}) {
    auto bad = j;
    bad[nlohmann::json::json_pointer(ptr)] = 0;
    EXPECT_NE(error_of(d.path, bad).find(std::string(ptr) + ": must be an integer >= 1"),
              std::string::npos)
        << ptr << ": " << error_of(d.path, bad);
  }
  auto unknown = j;
  unknown["dynamic_objects"]["max"] = 1;
  EXPECT_NE(error_of(d.path, unknown).find("/dynamic_objects/max: unknown setting"),
            std::string::npos);
  EXPECT_NE(usage().find("planner/max_queued"), std::string::npos);
}

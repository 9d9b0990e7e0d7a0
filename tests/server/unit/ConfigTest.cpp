#include <gtest/gtest.h>

#include <fstream>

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
                          "0.0.0.0:9001", "--db", "/tmp/x.db", "--allow-insecure"});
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

// Issue 15: the simulated truck starts inside the yard of the first seed scene (its start pose)
// unless sim/initial says where; the example configuration relies on it.
TEST(Config, SimTruckStartsAtTheFirstSeedSceneUnlessSimInitialIsGiven) {
  TempDir d;
  const std::string scene = std::string(DOCKPILOT_SOURCE_DIR) + "/data/scenes/docking_station.json";
  nlohmann::json j = config_json(d.path);
  j["seed_scenarios"] = {scene};
  j.erase("sim");
  Config c = load(d.path, j);
  EXPECT_DOUBLE_EQ(c.sim_initial.x, 27.0);
  EXPECT_DOUBLE_EQ(c.sim_initial.y, 22.0);
  EXPECT_DOUBLE_EQ(c.sim_initial.beta, -1.4);
  j["sim"] = {{"initial", {{"beta", 0.0}, {"delta", 0.0}, {"x", 5.0}, {"y", 6.0}}}};
  c = load(d.path, j);
  EXPECT_DOUBLE_EQ(c.sim_initial.x, 5.0);
  EXPECT_DOUBLE_EQ(c.sim_initial.y, 6.0);
  const Config shipped =
      load_config({"--config", std::string(DOCKPILOT_SOURCE_DIR) + "/config/dockpilotd.example.json"});
  EXPECT_DOUBLE_EQ(shipped.sim_initial.x, 27.0);
  EXPECT_DOUBLE_EQ(shipped.sim_initial.y, 22.0);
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

// Issue 14 item 8: plain HTTP only on loopback unless the configuration says otherwise.
TEST(Config, NonLoopbackListenNeedsTlsOrAnExplicitAllowInsecure) {
  TempDir d;
  const auto j = config_json(d.path);
  const std::string file = write_config(d.path, j);
  for (const char* listen : {"0.0.0.0:8080", "192.168.10.4:80", "[::]:8080", "::0:8080"}) {
    const std::string e = error_of({"--config", file, "--listen", listen});
    EXPECT_NE(e.find("not a loopback address"), std::string::npos) << listen << ": " << e;
    EXPECT_NE(e.find("/http/tls"), std::string::npos) << e;
    EXPECT_NE(e.find("/http/allow_insecure"), std::string::npos) << e;
  }
  auto in_file = j;
  in_file["listen"] = "10.0.0.1:8080";
  EXPECT_NE(error_of(d.path, in_file).find("10.0.0.1:8080 is not a loopback address"),
            std::string::npos);
  // Loopback addresses need nothing.
  for (const char* listen : {"127.0.0.1:0", "127.1.2.3:8080", "localhost:8080", "::1:8080"})
    EXPECT_EQ(error_of({"--config", file, "--listen", listen}), "") << listen;
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_FALSE(is_loopback_host("dockpilot.example"));
  // Said explicitly: in the file, or by the flag.
  auto allowed = j;
  allowed["http"] = {{"allow_insecure", true}};
  Config c = load_config({"--config", write_config(d.path, allowed), "--listen", "0.0.0.0:8080"});
  EXPECT_TRUE(c.allow_insecure);
  EXPECT_EQ(c.listen_host, "0.0.0.0");
  EXPECT_EQ(error_of({"--config", file, "--listen", "0.0.0.0:8080", "--allow-insecure"}), "");
  auto denied = j;
  denied["http"] = {{"allow_insecure", false}};
  EXPECT_NE(error_of({"--config", write_config(d.path, denied), "--listen", "0.0.0.0:1"})
                .find("not a loopback address"),
            std::string::npos);
}

TEST(Config, TlsSettingsAreResolvedAndErrorsNameTheField) {
  TempDir d;
  std::ofstream(d.path / "cert.pem") << "-----BEGIN CERTIFICATE-----\n";
  std::ofstream(d.path / "key.pem") << "-----BEGIN PRIVATE KEY-----\n";
  auto j = config_json(d.path);
  j["http"] = {
      {"tls", {{"certificate", "cert.pem"}, {"private_key", (d.path / "key.pem").string()}}}};
  Config c = load_config({"--config", write_config(d.path, j), "--listen", "0.0.0.0:8443"});
  EXPECT_TRUE(c.tls.enabled());
  EXPECT_EQ(c.tls.certificate, (d.path / "cert.pem").string());  // relative to the file
  EXPECT_EQ(c.tls.private_key, (d.path / "key.pem").string());
  EXPECT_FALSE(c.allow_insecure);
  EXPECT_FALSE(load(d.path, config_json(d.path)).tls.enabled());

  auto no_key = j;
  no_key["http"]["tls"].erase("private_key");
  EXPECT_NE(error_of(d.path, no_key).find("/http/tls/private_key: is required"), std::string::npos)
      << error_of(d.path, no_key);
  auto no_cert = j;
  no_cert["http"]["tls"].erase("certificate");
  EXPECT_NE(error_of(d.path, no_cert).find("/http/tls/certificate: is required"),
            std::string::npos);
  auto missing = j;
  missing["http"]["tls"]["certificate"] = "nope.pem";
  EXPECT_NE(error_of(d.path, missing).find("/http/tls/certificate: no such file"),
            std::string::npos)
      << error_of(d.path, missing);
  auto a_dir = j;
  a_dir["http"]["tls"]["private_key"] = d.path.string();
  EXPECT_NE(error_of(d.path, a_dir).find("/http/tls/private_key: no such file"), std::string::npos);
  auto not_string = j;
  not_string["http"]["tls"]["certificate"] = 3;
  EXPECT_NE(error_of(d.path, not_string).find("/http/tls/certificate"), std::string::npos);
  auto unknown = j;
  unknown["http"]["tls"]["ciphers"] = "ALL";
  EXPECT_NE(error_of(d.path, unknown).find("/http/tls/ciphers: unknown setting"),
            std::string::npos);
  auto not_object = j;
  not_object["http"]["tls"] = true;
  EXPECT_NE(error_of(d.path, not_object).find("/http/tls"), std::string::npos);
  auto bad_bool = j;
  bad_bool["http"]["allow_insecure"] = "yes";
  EXPECT_NE(error_of(d.path, bad_bool).find("/http/allow_insecure: must be true or false"),
            std::string::npos);
}

TEST(Config, HashedTokensAreReadAndMalformedOnesNamed) {
  TempDir d;
  auto j = config_json(d.path);
  const std::string hashed = std::string(kSha256Prefix) + to_hex(sha256(kOperatorToken));
  j["tokens"][0]["token"] = hashed;
  Config c = load(d.path, j);
  EXPECT_EQ(c.tokens[0].token, hashed);

  auto short_hash = j;
  short_hash["tokens"][1]["token"] = "sha256:abcdef";
  const std::string e = error_of(d.path, short_hash);
  EXPECT_NE(e.find("/tokens/1/token"), std::string::npos) << e;
  EXPECT_NE(e.find("64 hex digits"), std::string::npos) << e;
  EXPECT_NE(e.find("got 6 characters"), std::string::npos) << e;
  auto not_hex = j;
  not_hex["tokens"][1]["token"] = "sha256:" + std::string(64, 'z');
  EXPECT_NE(error_of(d.path, not_hex).find("/tokens/1/token"), std::string::npos);
  // The hash of a token configured in plain as well is the same token twice.
  auto twice = j;
  twice["tokens"][1]["token"] = kOperatorToken;
  EXPECT_NE(error_of(d.path, twice).find("/tokens/1/token: duplicate token"), std::string::npos)
      << error_of(d.path, twice);
}

static std::string read_source_file(const std::string& relative) {
  std::ifstream in(std::string(DOCKPILOT_SOURCE_DIR) + "/" + relative);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Issue 16 item 3: the settings are declared once (daemon_settings()); the example file and the
// docs table are generated from that declaration, so neither can drift from what is read.
TEST(Config, ExampleFileIsTheOneTheSettingsTableGenerates) {
  const std::string generated = daemon_settings().example().dump(2) + "\n";
  EXPECT_EQ(read_source_file("config/dockpilotd.example.json"), generated)
      << "regenerate: dockpilotd --example-config > config/dockpilotd.example.json";
}

TEST(Config, DocsSettingsTableIsTheOneTheSettingsTableGenerates) {
  const std::string doc = read_source_file("docs/daemon.md");
  const std::string begin = "<!-- settings table: dockpilotd --settings-markdown -->\n";
  const auto at = doc.find(begin);
  ASSERT_NE(at, std::string::npos) << "docs/daemon.md lacks the marker line " << begin;
  const std::string table = daemon_settings().markdown();
  EXPECT_EQ(doc.substr(at + begin.size(), table.size()), table)
      << "regenerate the table after the marker with dockpilotd --settings-markdown";
}

TEST(Config, EverySettingIsInTheHelpAndEveryDefaultIsTheOneRead) {
  TempDir d;
  const std::string help = usage();
  // A file that names only what is required reads every other setting's default.
  const Config c = load(d.path, config_json(d.path));
  for (const auto& row : daemon_settings().rows()) {
    EXPECT_NE(help.find("  " + row.pointer.substr(1) + " "), std::string::npos) << row.pointer;
    const nlohmann::json def = daemon_settings().default_of(row);
    if (def.is_null() || !row.get || row.pointer == "/planner/threads" ||
        row.pointer == "/telemetry/store_flush_interval_s")
      continue;  // the test config sets these two
    Config copy = c;
    EXPECT_EQ(row.get(copy), def) << row.pointer;
  }
  EXPECT_EQ(c.control.realtime_priority, 20);
  EXPECT_DOUBLE_EQ(c.forward_speed(), 1.0);
  EXPECT_DOUBLE_EQ(c.reverse_speed(), 0.6);
  EXPECT_DOUBLE_EQ(c.control.online.online.switch_after, 10.0);
}

TEST(Config, RangeErrorsNameTheSettingAndTheRange) {
  TempDir d;
  const auto j = config_json(d.path);
  const std::vector<std::pair<std::string, nlohmann::json>> cases{
      {"/control/period_s: must be in (0, 0.1] s", 0.2},
      {"/control/realtime_priority: must be an integer in [0, 99]", 100},
      {"/control/realtime_priority: must be an integer in [0, 99]", 1.5},
      {"/control/switch_after_s: must be >= 0 s", -1},
      {"/sim/time_scale: must be in [1, 50]", 0.5},
      {"/planner/search_threads: must be an integer in [1, 2]", 3},
      {"/telemetry/rate_hz: must be in (0, 100] Hz", 200},
      {"/can/feedback_timeout_s: must be in (0, 0.5] s (a stale truck must stop)", 0.6},
      {"/log_level: must be \"trace\", \"debug\", \"info\", \"warn\" or \"error\"", "loud"},
      {"/http/timeout_s: must be a number", "30"},
  };
  for (const auto& [expected, value] : cases) {
    auto bad = j;
    const std::string ptr = expected.substr(0, expected.find(':'));
    bad[nlohmann::json::json_pointer(ptr)] = value;
    const std::string e = error_of(d.path, bad);
    EXPECT_NE(e.find(expected), std::string::npos) << expected << " <- " << e;
  }
}

// Issue 14 item 8 through the real binary: HTTPS only on a TLS daemon, the refusal to listen in
// plain text off loopback, bad certificate files at start-up, hashed tokens and the audit trail
// over the socket. (The API itself over HTTPS/WSS: the DaemonApi tests, run over both transports.)
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>

#include "../TestTls.hpp"
#include "Harness.hpp"

using namespace dockpilot::it;
using nlohmann::json;
using namespace std::chrono_literals;

TEST(Security, ATlsDaemonAnswersPlainHttpWith400AndActsOnNothing) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path, Transport::Tls));
  const auto port = dm.port();
  // An operator's request in plain text: refused before it is read, nothing stored.
  auto plain = http_plain(port, "POST", "/api/v1/scenarios", dock_scenario(24).dump());
  EXPECT_EQ(plain.status, 400) << plain.body;
  EXPECT_EQ(plain.json()["error"], "https_required");
  EXPECT_EQ(http_plain(port, "GET", "/api/v1/health", "", "").status, 400);
  // The same daemon over HTTPS.
  EXPECT_EQ(http(port, "GET", "/api/v1/scenarios").json()["scenarios"].size(), 0u);
  const std::string m = http(port, "GET", "/metrics", "", kViewer).body;
  EXPECT_NE(m.find("dockpilot_tls_plain_refused_total 2"), std::string::npos) << m;
  EXPECT_NE(dm.log().find("listening on https://"), std::string::npos) << dm.log();
}

TEST(Security, NonLoopbackWithoutTlsIsAStartupErrorNamingTheKeys) {
  TempDir d;
  const std::string cfg = dockpilot::server::test::write_config(d.path, test_config(d.path));
  auto [code, out] = run_daemon_once({"--config", cfg, "--listen", "0.0.0.0:0"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("not a loopback address"), std::string::npos) << out;
  EXPECT_NE(out.find("/http/tls"), std::string::npos) << out;
  EXPECT_NE(out.find("/http/allow_insecure"), std::string::npos) << out;
}

TEST(Security, UnusableCertificateFilesStopTheStartNamingTheSetting) {
  TempDir d;
  const auto good = dockpilot::server::test::make_self_signed(d.path, "good");
  const auto other = dockpilot::server::test::make_self_signed(d.path, "other");
  std::ofstream(d.path / "garbage.pem") << "not a certificate\n";
  struct Case {
    std::string certificate, private_key, names;
  };
  for (const Case& c :
       {Case{(d.path / "garbage.pem").string(), good.private_key, "/http/tls/certificate"},
        Case{good.certificate, (d.path / "garbage.pem").string(), "/http/tls/private_key"},
        Case{good.certificate, other.private_key, "is not the key of"}}) {
    json j = test_config(d.path);
    j["http"]["tls"] = {{"certificate", c.certificate}, {"private_key", c.private_key}};
    const std::string cfg = dockpilot::server::test::write_config(d.path, j);
    auto [code, out] = run_daemon_once({"--config", cfg, "--listen", "127.0.0.1:0"});
    EXPECT_EQ(code, 1) << out;
    EXPECT_NE(out.find(c.names), std::string::npos) << out;
  }
}

TEST(Security, HashedTokensOverHttpsAndTheAuditTrailForOperatorsOnly) {
  using dockpilot::server::test::sha256_hex;
  const std::string kSha256Prefix = "sha256:";
  TempDir d;
  json cfg = test_config(d.path, Transport::Tls);
  const std::string op_hash = std::string(kSha256Prefix) + sha256_hex(kOperator);
  cfg["tokens"][0]["token"] = op_hash;
  cfg["tokens"][1]["token"] = std::string(kSha256Prefix) + sha256_hex(kViewer);
  Daemon dm(d.path, cfg);
  const auto port = dm.port();
  EXPECT_EQ(http(port, "GET", "/api/v1/whoami").json()["name"], "op");
  EXPECT_EQ(http(port, "GET", "/api/v1/whoami", "", kViewer).json()["role"], "viewer");
  EXPECT_EQ(http(port, "GET", "/api/v1/whoami", "", op_hash).status, 401);  // not a credential
  EXPECT_EQ(http(port, "GET", "/api/v1/whoami", "", sha256_hex(kOperator)).status, 401);
  EXPECT_EQ(http(port, "GET", "/api/v1/whoami", "", std::string(kOperator) + "x").status, 401);
  EXPECT_EQ(ws_handshake_status(port, std::string("/api/v1/telemetry?token=") + op_hash), 401);
  {
    WsClient ws(port, std::string("/api/v1/telemetry?token=") + kViewer);
    ASSERT_TRUE(ws.read(2s));
  }

  auto sc = http(port, "POST", "/api/v1/scenarios", dock_scenario(24).dump());
  ASSERT_EQ(sc.status, 201);
  ASSERT_EQ(http(port, "POST", "/api/v1/emergency-stop", "", kViewer).status, 202);
  EXPECT_EQ(http(port, "GET", "/api/v1/audit", "", kViewer).status, 403);
  EXPECT_EQ(http(port, "GET", "/api/v1/audit", "", "").status, 401);
  auto audit = http(port, "GET", "/api/v1/audit");
  ASSERT_EQ(audit.status, 200) << audit.body;
  const json e = audit.json()["entries"];
  ASSERT_EQ(e.size(), 2u) << e.dump();
  EXPECT_EQ(e[0]["action"], "emergency_stop");
  EXPECT_EQ(e[0]["actor"], "view");
  EXPECT_EQ(e[1]["action"], "scenario_created");
  EXPECT_EQ(e[1]["actor"], "op");
  EXPECT_EQ(e[1]["target"], sc.json()["id"]);
  EXPECT_EQ(e[1]["remote"].get<std::string>().rfind("127.0.0.1:", 0), 0u) << e.dump();
  // Stored: a restart on the same database reads the same trail.
  dm.signal(SIGTERM);
  ASSERT_EQ(dm.wait(20s), 0) << dm.log();
  Daemon again(d.path, cfg);
  EXPECT_EQ(http(again.port(), "GET", "/api/v1/audit").json()["entries"], e);
}

// Issue 14 item 8 without a socket: hashed tokens (Auth) and the audit trail (App routes, Store).
#include <gtest/gtest.h>

#include <thread>

#include <nlohmann/json.hpp>

#include "Eventually.hpp"
#include "TestConfig.hpp"
#include "daemon/App.hpp"
#include "daemon/Auth.hpp"

using namespace dockpilot::server;
using namespace dockpilot::server::test;
using nlohmann::json;

TEST(Auth, Sha256OfAKnownVector) {
  EXPECT_EQ(to_hex(sha256("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(to_hex(sha256("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Auth, HashedTokensAreAcceptedAndTheHashIsNoCredential) {
  const std::string op = "operator-secret-000001", view = "viewer-secret-0000001";
  std::string upper = to_hex(sha256(view));
  for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  Auth auth{{{"op", std::string(kSha256Prefix) + to_hex(sha256(op)), Role::Operator},
             {"view", std::string(kSha256Prefix) + upper, Role::Viewer},
             {"plain", "plain-secret-00000001", Role::Viewer}}};
  auto who = auth.authenticate_token(op);
  ASSERT_TRUE(who);
  EXPECT_EQ(who->name, "op");
  EXPECT_EQ(who->role, Role::Operator);
  ASSERT_TRUE(auth.authenticate_token(view));  // upper-case hex digits work as well
  EXPECT_EQ(auth.authenticate_token(view)->name, "view");
  ASSERT_TRUE(auth.authenticate_header("Bearer " + op));
  ASSERT_TRUE(auth.authenticate_token("plain-secret-00000001"));  // plain ones still do
  // Wrong tokens, a prefix of the right one, and the configured hash itself are refused.
  EXPECT_FALSE(auth.authenticate_token("operator-secret-000002"));
  EXPECT_FALSE(auth.authenticate_token(op.substr(0, op.size() - 1)));
  EXPECT_FALSE(auth.authenticate_token(op + "x"));
  EXPECT_FALSE(auth.authenticate_token(std::string(kSha256Prefix) + to_hex(sha256(op))));
  EXPECT_FALSE(auth.authenticate_token(to_hex(sha256(op))));
  EXPECT_FALSE(auth.authenticate_token(""));
  EXPECT_FALSE(auth.authenticate_header("Bearer sha256:" + to_hex(sha256(op))));
}

TEST(Auth, MalformedHashedTokensAreRefused) {
  EXPECT_FALSE(configured_token_digest("sha256:abc"));
  EXPECT_FALSE(configured_token_digest("sha256:" + std::string(64, 'g')));
  EXPECT_FALSE(configured_token_digest("sha256:" + std::string(65, 'a')));
  EXPECT_TRUE(configured_token_digest("sha256:" + std::string(64, 'a')));
  EXPECT_THROW(Auth({{"x", "sha256:12", Role::Viewer}}), std::invalid_argument);
}

namespace {

struct AuditFixture : ::testing::Test {
  TempDir dir;
  std::unique_ptr<App> app;
  void SetUp() override {
    json cfg = config_json(dir.path);
    // The operator's token as its SHA-256: the daemon works the same with either form.
    cfg["tokens"][0]["token"] = std::string(kSha256Prefix) + to_hex(sha256(kOperatorToken));
    app = std::make_unique<App>(load(dir.path, cfg));
  }
  void TearDown() override { app.reset(); }

  Response call(const std::string& method, const std::string& target, const std::string& body = "",
                const std::string& token = kOperatorToken) {
    Request r;
    r.method = method;
    r.target = target;
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    r.body = body;
    r.remote = "192.0.2.7:50000";
    if (!token.empty()) r.authorization = "Bearer " + token;
    return app->router().handle(r);
  }
  json call_json(const std::string& method, const std::string& target, int expect,
                 const json& body = nullptr, const std::string& token = kOperatorToken) {
    Response r = call(method, target, body.is_null() ? "" : body.dump(), token);
    EXPECT_EQ(r.status, expect) << method << " " << target << ": " << r.body;
    return r.body.empty() ? json() : json::parse(r.body);
  }
  /// Polls `target` until pred(document) (the planner and the control loop work on their own
  /// threads), at most 10 s.
  json await(const std::string& target, const std::function<bool(const json&)>& pred) {
    json j = dockpilot::test::eventually_value(
        [&] {
          app->writer().flush();
          return call_json("GET", target, 200);
        },
        pred, std::chrono::seconds(10));
    if (!pred(j))
      ADD_FAILURE() << "condition not met on " << target << ": " << j.dump().substr(0, 500);
    return j;
  }
  json entries(const std::string& query = "") {
    return call_json("GET", "/api/v1/audit" + query, 200)["entries"];
  }
};

}  // namespace

TEST_F(AuditFixture, EveryActionIsAuditedWithWhoAndOnlyOperatorsReadIt) {
  app->start();
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(40.0))["id"];
  call_json("PUT", "/api/v1/scenarios/" + sid, 200, dock_scenario(40.0));
  const std::string spare = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(30.0))["id"];
  call("DELETE", "/api/v1/scenarios/" + spare);
  const std::string pid =
      call_json("POST", "/api/v1/plans", 202, {{"scenario_id", sid}, {"planner", "direct"}})["id"];
  await("/api/v1/plans/" + pid, [](const json& p) { return p["status"] == "succeeded"; });
  const std::string rid = call_json("POST", "/api/v1/runs", 201, {{"plan_id", pid}})["id"];
  call_json("POST", "/api/v1/runs/" + rid + "/stop", 202);
  await("/api/v1/runs/" + rid, [](const json& r) { return r["status"] != "active"; });
  call_json("POST", "/api/v1/emergency-stop", 202, nullptr, kViewerToken);
  call_json("POST", "/api/v1/emergency-stop/reset", 200);
  json v = call_json("GET", "/api/v1/vehicle", 200);
  v["L1"] = 9.5;
  call_json("PUT", "/api/v1/vehicle", 200, v);

  // Refused requests leave no row: a viewer's write, an invalid body, a run of an unknown plan.
  EXPECT_EQ(call("POST", "/api/v1/scenarios", dock_scenario(24).dump(), kViewerToken).status, 403);
  EXPECT_EQ(call("POST", "/api/v1/scenarios", "{\"name\": [").status, 400);
  EXPECT_EQ(call("POST", "/api/v1/runs", json{{"plan_id", "pl-none"}}.dump()).status, 404);

  // Readable by operators only.
  EXPECT_EQ(call("GET", "/api/v1/audit", "", kViewerToken).status, 403);
  EXPECT_EQ(call("GET", "/api/v1/audit", "", "").status, 401);
  const json all = entries();
  struct Want {
    const char* action;
    std::string target;
    const char* actor;
    const char* role;
  };
  // Newest first.
  const std::vector<Want> want{
      {"vehicle_changed", "", "op", "operator"},     {"emergency_stop_reset", "", "op", "operator"},
      {"emergency_stop", "", "view", "viewer"},      {"run_stopped", rid, "op", "operator"},
      {"run_started", rid, "op", "operator"},        {"plan_submitted", pid, "op", "operator"},
      {"scenario_deleted", spare, "op", "operator"}, {"scenario_created", spare, "op", "operator"},
      {"scenario_replaced", sid, "op", "operator"},  {"scenario_created", sid, "op", "operator"}};
  ASSERT_EQ(all.size(), want.size()) << all.dump(1);
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE(all[i].dump());
    EXPECT_EQ(all[i]["action"], want[i].action);
    EXPECT_EQ(all[i]["actor"], want[i].actor);
    EXPECT_EQ(all[i]["role"], want[i].role);
    EXPECT_EQ(all[i]["target"], want[i].target.empty() ? json(nullptr) : json(want[i].target));
    EXPECT_EQ(all[i]["remote"], "192.0.2.7:50000");
    EXPECT_TRUE(all[i]["at"].is_string());
    EXPECT_TRUE(all[i]["detail"].is_string());
    if (i > 0) {
      EXPECT_GT(all[i - 1]["id"].get<int>(), all[i]["id"].get<int>());
    }
  }
  EXPECT_EQ(all[0]["detail"], "changed L1");
  EXPECT_EQ(all[4]["detail"], "plan " + pid);
  EXPECT_NE(all[5]["detail"].get<std::string>().find("planner direct"), std::string::npos);
  EXPECT_EQ(all[9]["detail"], "'dock-a'");
  EXPECT_NE(all[1]["detail"].get<std::string>().find("latched by api"), std::string::npos);

  // limit and since.
  EXPECT_EQ(entries("?limit=2").size(), 2u);
  EXPECT_EQ(entries("?limit=2")[0]["action"], "vehicle_changed");
  EXPECT_EQ(call_json("GET", "/api/v1/audit?limit=0", 422)["pointer"], "/query/limit");
  EXPECT_EQ(call_json("GET", "/api/v1/audit?since=yesterday", 422)["pointer"], "/query/since");
  EXPECT_TRUE(entries("?since=2999-01-01T00:00:00Z").empty());
  EXPECT_EQ(entries("?since=2000-01-01T00:00:00Z").size(), want.size());
  const std::string at = all[3]["at"];  // run_stopped: it and everything after
  const json later = entries("?since=" + at);
  ASSERT_GE(later.size(), 4u);
  for (const auto& e : later) EXPECT_GE(e["at"].get<std::string>(), at);
  // Without milliseconds, the same second on.
  const json same_second = entries("?since=" + at.substr(0, 19) + "Z");
  EXPECT_GE(same_second.size(), later.size());
}

TEST_F(AuditFixture, CancelledPlansAreAudited) {
  // One planner thread busy with cascade plans of about 100 ms: the last one submitted is still
  // queued when it is cancelled.
  app.reset();
  json cfg = config_json(dir.path);
  cfg["planner"] = {{"threads", 1}};
  app = std::make_unique<App>(load(dir.path, cfg));
  const std::string sid = call_json("POST", "/api/v1/scenarios", 201, dock_scenario(45.0))["id"];
  const json request{{"scenario_id", sid},
                     {"planner", "cascade"},
                     {"start", {{"beta", 0.1}, {"delta", 0.1}, {"x", 45.0}, {"y", 12.0}}}};
  std::string pid;
  for (int i = 0; i < 3; ++i) pid = call_json("POST", "/api/v1/plans", 202, request)["id"];
  const Response r = call("DELETE", "/api/v1/plans/" + pid);
  if (r.status == 409) GTEST_SKIP() << "the plan finished before it could be cancelled";
  ASSERT_EQ(r.status, 202) << r.body;
  const json all = entries();
  ASSERT_EQ(all.size(), 5u) << all.dump(1);  // scenario, 3 plans, the cancel
  EXPECT_EQ(all[0]["action"], "plan_cancelled");
  EXPECT_EQ(all[0]["target"], pid);
  EXPECT_EQ(all[0]["actor"], "op");
  EXPECT_EQ(all[1]["action"], "plan_submitted");
}

TEST(Store, AuditDetailIsCutAtACharacterBoundary) {
  TempDir d;
  Store store((d.path / "a.db").string(),
              load_migrations(std::string(DOCKPILOT_SOURCE_DIR) + "/migrations"));
  AuditRow row;
  row.actor = "op";
  row.role = "operator";
  row.action = "scenario_created";
  row.detail = std::string(kAuditDetailMax - 1, 'a') + "\xC3\xA9" + "tail";  // é across the cut
  store.add_audit(row);
  auto rows = store.list_audit(10, "");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].detail, std::string(kAuditDetailMax - 1, 'a'));
  EXPECT_EQ(rows[0].target, "");
  EXPECT_EQ(rows[0].remote, "");
  EXPECT_FALSE(rows[0].at.empty());
}

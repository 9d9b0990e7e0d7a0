#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "daemon/Router.hpp"

using namespace dockpilot::server;
using nlohmann::json;

namespace {
struct RouterFixture : ::testing::Test {
  Auth auth{{{"op", "operator-secret-000001", Role::Operator},
             {"view", "viewer-secret-0000001", Role::Viewer}}};
  Router router{auth};
  void SetUp() override {
    router.add("GET", "/open", Role::None, [](const Request&, const PathParams&, const Principal&) {
      return json_response(200, {{"ok", true}});
    });
    router.add("GET", "/things/{id}", Role::Viewer,
               [](const Request&, const PathParams& p, const Principal& who) {
                 return json_response(200, {{"id", p.at("id")}, {"who", who.name}});
               });
    router.add("POST", "/things", Role::Operator,
               [](const Request&, const PathParams&, const Principal&) {
                 return json_response(201, json::object());
               });
    router.add("GET", "/fail", Role::None,
               [](const Request&, const PathParams&, const Principal&) -> Response {
                 throw ApiError{422, "invalid", "must be > 0", "/a/b"};
               });
    router.add("GET", "/crash", Role::None,
               [](const Request&, const PathParams&, const Principal&) -> Response {
                 throw std::runtime_error("boom");
               });
  }
  Response call(const std::string& method, const std::string& target,
                const std::string& token = "") {
    Request r;
    r.method = method;
    r.target = target;
    EXPECT_TRUE(parse_target(target, r.path, r.query));
    if (!token.empty()) r.authorization = "Bearer " + token;
    return router.handle(r);
  }
};
}  // namespace

TEST_F(RouterFixture, PublicAndCapturedParams) {
  EXPECT_EQ(call("GET", "/open").status, 200);
  auto r = call("GET", "/things/a%20b", "viewer-secret-0000001");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(json::parse(r.body)["id"], "a b");
  EXPECT_EQ(json::parse(r.body)["who"], "view");
}

TEST_F(RouterFixture, AuthStatuses) {
  EXPECT_EQ(call("GET", "/things/1").status, 401);
  EXPECT_EQ(call("GET", "/things/1", "wrong-token-wrong-token").status, 401);
  EXPECT_EQ(call("POST", "/things", "viewer-secret-0000001").status, 403);
  EXPECT_EQ(call("POST", "/things", "operator-secret-000001").status, 201);
  // Lower-case scheme is accepted; a different scheme is not.
  Request r;
  r.method = "GET";
  r.path = "/things/1";
  r.authorization = "bearer viewer-secret-0000001";
  EXPECT_EQ(router.handle(r).status, 200);
  r.authorization = "Basic viewer-secret-0000001";
  EXPECT_EQ(router.handle(r).status, 401);
}

TEST_F(RouterFixture, NotFoundMethodNotAllowedAndErrors) {
  EXPECT_EQ(call("GET", "/nothing").status, 404);
  EXPECT_EQ(call("GET", "/things/1/extra", "viewer-secret-0000001").status, 404);
  auto r = call("DELETE", "/things", "operator-secret-000001");
  EXPECT_EQ(r.status, 405);
  auto e = json::parse(call("GET", "/fail").body);
  EXPECT_EQ(e["status"], 422);
  EXPECT_EQ(e["pointer"], "/a/b");
  EXPECT_EQ(e["message"], "must be > 0");
  EXPECT_EQ(call("GET", "/crash").status, 500);
}

TEST(HttpTypes, ParseTarget) {
  std::string path;
  std::map<std::string, std::string> q;
  ASSERT_TRUE(parse_target("/a/b?x=1&y=hello+world&z=%2F", path, q));
  EXPECT_EQ(path, "/a/b");
  EXPECT_EQ(q["x"], "1");
  EXPECT_EQ(q["y"], "hello world");
  EXPECT_EQ(q["z"], "/");
  EXPECT_FALSE(parse_target("a/b", path, q));
  EXPECT_FALSE(parse_target("/a%zz", path, q));
  EXPECT_FALSE(parse_target("/a%2", path, q));
}

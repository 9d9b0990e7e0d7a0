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

TEST_F(RouterFixture, KnownPathsAnswer405WithAllowHeadServesGetOptionsLists) {
  router.add("PUT", "/things/{id}", Role::Operator,
             [](const Request&, const PathParams&, const Principal&) {
               return json_response(200, json::object());
             });
  auto allow_of = [](const Response& r) {
    for (const auto& [k, v] : r.headers)
      if (k == "Allow") return v;
    return std::string("<none>");
  };
  // Methods of every pattern that matches, once each, HEAD beside GET; no token needed to learn
  // them, and nothing is called.
  auto r = call("DELETE", "/things/7");
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(allow_of(r), "GET, HEAD, PUT");
  const json e = json::parse(r.body);
  EXPECT_EQ(e["error"], "method_not_allowed");
  EXPECT_NE(e["message"].get<std::string>().find("DELETE"), std::string::npos);
  EXPECT_EQ(allow_of(call("PATCH", "/things")), "POST");
  EXPECT_EQ(call("PATCH", "/things").status, 405);
  EXPECT_EQ(allow_of(call("POST", "/open")), "GET, HEAD");
  // HEAD is GET (the session drops the body), with GET's authentication.
  EXPECT_EQ(call("HEAD", "/open").status, 200);
  EXPECT_EQ(call("HEAD", "/things/1").status, 401);
  EXPECT_EQ(call("HEAD", "/things/1", "viewer-secret-0000001").status, 200);
  auto o = call("OPTIONS", "/things/1");
  EXPECT_EQ(o.status, 204);
  EXPECT_EQ(allow_of(o), "GET, HEAD, PUT, OPTIONS");
  // Unknown paths stay 404 whatever the method.
  EXPECT_EQ(call("DELETE", "/nothing").status, 404);
  EXPECT_EQ(call("OPTIONS", "/nothing").status, 404);
}

TEST_F(RouterFixture, StaticFilesAreKnownPathsForGetAndHeadOnly) {
  router.set_fallback([](const Request& req) -> std::optional<Response> {
    if (req.path != "/index.html") return std::nullopt;
    Response r;
    r.content_type = "text/html";
    r.body = req.method;
    return r;
  });
  EXPECT_EQ(call("GET", "/index.html").status, 200);
  auto post = call("POST", "/index.html");
  EXPECT_EQ(post.status, 405);
  ASSERT_EQ(post.headers.size(), 1u);
  EXPECT_EQ(post.headers[0].second, "GET, HEAD");
  EXPECT_EQ(call("POST", "/other.html").status, 404);
}

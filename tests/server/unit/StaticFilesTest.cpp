// StaticFiles: the HMI's files as a request -> response function, on a real temporary web root.
#include <gtest/gtest.h>

#include <fstream>

#include "TestConfig.hpp"
#include "daemon/App.hpp"
#include "daemon/StaticFiles.hpp"

using namespace dockpilot::server;
using namespace dockpilot::server::test;
namespace fs = std::filesystem;

namespace {

std::string header(const Response& r, const std::string& name) {
  for (const auto& [k, v] : r.headers)
    if (k == name) return v;
  return "";
}

struct StaticFixture : ::testing::Test {
  TempDir dir;
  fs::path root;
  void SetUp() override {
    root = dir.path / "dist";
    fs::create_directories(root / "assets");
    fs::create_directories(root / "docs");
    std::ofstream(root / "index.html") << "<!doctype html><title>hmi</title>";
    std::ofstream(root / "assets" / "index-3f2a9c.js") << "console.log(1)";
    std::ofstream(root / "assets" / "index-3f2a9c.css") << "body{}";
    std::ofstream(root / "docs" / "index.html") << "docs";
    std::ofstream(root / "logo.svg") << "<svg/>";
    std::ofstream(dir.path / "secret.txt") << "outside the web root";
    fs::create_symlink(dir.path / "secret.txt", root / "leak.txt");
  }
  Request get(const std::string& target) {
    Request r;
    r.method = "GET";
    r.target = target;
    EXPECT_TRUE(parse_target(target, r.path, r.query)) << target;
    return r;
  }
};

TEST_F(StaticFixture, ServesIndexAndAssetsWithContentTypesAndCaching) {
  StaticFiles files(root);
  auto index = files.serve(get("/"));
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(index->body, "<!doctype html><title>hmi</title>");
  // index.html names the hashed assets: it must be revalidated so a rebuild is picked up.
  EXPECT_EQ(header(*index, "Cache-Control"), "no-cache");
  EXPECT_FALSE(header(*index, "ETag").empty());

  auto js = files.serve(get("/assets/index-3f2a9c.js?v=1"));
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(js->body, "console.log(1)");
  EXPECT_EQ(header(*js, "Cache-Control"), "public, max-age=31536000, immutable");
  EXPECT_EQ(header(*js, "X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(files.serve(get("/assets/index-3f2a9c.css"))->content_type, "text/css; charset=utf-8");
  EXPECT_EQ(files.serve(get("/logo.svg"))->content_type, "image/svg+xml");
  EXPECT_EQ(files.serve(get("/docs/"))->body, "docs");

  Request head = get("/index.html");
  head.method = "HEAD";
  EXPECT_EQ(files.serve(head)->status, 200);
}

TEST_F(StaticFixture, ConditionalRequestGets304UntilTheFileChanges) {
  StaticFiles files(root);
  const std::string tag = header(*files.serve(get("/")), "ETag");
  Request again = get("/");
  again.if_none_match = tag;
  auto r = files.serve(again);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 304);
  EXPECT_TRUE(r->body.empty());
  std::ofstream(root / "index.html") << "<!doctype html><title>rebuilt hmi, longer</title>";
  r = files.serve(again);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(header(*r, "ETag"), tag);
}

TEST_F(StaticFixture, MissingFilesTraversalAndSymlinksOutOfTheRootAre404) {
  StaticFiles files(root);
  for (const char* target :
       {"/nope.js", "/assets/", "/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt",
        "/..%2fsecret.txt", "/leak.txt", "/assets%5c..%5c..%5csecret.txt", "/index.html%00.js"}) {
    auto r = files.serve(get(target));
    ASSERT_TRUE(r) << target;
    EXPECT_EQ(r->status, 404) << target;
    EXPECT_EQ(r->body.find("outside the web root"), std::string::npos) << target;
  }
}

TEST_F(StaticFixture, ApiPathsAndOtherMethodsAreNotStaticFiles) {
  StaticFiles files(root);
  EXPECT_FALSE(files.serve(get("/api/v1/nothing")));
  EXPECT_FALSE(files.serve(get("/api")));
  EXPECT_FALSE(files.serve(get("/metrics")));
  Request post = get("/index.html");
  post.method = "POST";
  EXPECT_FALSE(files.serve(post));
}

TEST_F(StaticFixture, UnbuiltHmiSaysHowToBuildIt) {
  StaticFiles files(dir.path / "not-built");
  auto r = files.serve(get("/"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_NE(r->body.find("./tools/build.sh"), std::string::npos);
}

TEST_F(StaticFixture, RouterServesTheHmiWithoutShadowingTheApi) {
  // Through the App: the configured web root is a fallback, not an API route (the OpenAPI test
  // compares the routes; these paths are not among them).
  auto cfg = config_json(dir.path);
  cfg["paths"]["web"] = root.string();
  App app(load(dir.path, cfg));
  auto index = app.router().handle(get("/"));
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  auto api = app.router().handle(get("/api/v1/nothing"));
  EXPECT_EQ(api.status, 404);
  EXPECT_EQ(api.content_type, "application/json");
  EXPECT_EQ(app.router().handle(get("/api/v1/scenarios")).status, 401);
  for (const auto& [method, pattern] : app.router().routes())
    EXPECT_EQ(pattern.rfind("/api/", 0) == 0 || pattern == "/metrics", true) << pattern;
}

}  // namespace

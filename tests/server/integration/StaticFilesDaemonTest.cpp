// The real dockpilotd serving the HMI's files from a configured web root on the API's origin.
#include <gtest/gtest.h>

#include <fstream>

#include "Harness.hpp"

using namespace dockpilot::it;
namespace fs = std::filesystem;

TEST(StaticFilesDaemon, ServesTheWebRootBesideTheApi) {
  TempDir dir;
  const fs::path root = dir.path / "web";
  fs::create_directories(root / "assets");
  std::ofstream(root / "index.html") << "<!doctype html><script src=\"/assets/app-1a2b.js\">";
  std::ofstream(root / "assets" / "app-1a2b.js") << "export const x = 1;";
  std::ofstream(dir.path / "secret.txt") << "not for the web";
  auto cfg = test_config(dir.path);
  cfg["paths"]["web"] = root.string();
  Daemon d(dir.path, cfg);

  auto index = http(d.port(), "GET", "/", "", "");  // the page itself needs no token
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.headers["Content-Type"], "text/html; charset=utf-8");
  EXPECT_EQ(index.headers["Cache-Control"], "no-cache");
  EXPECT_NE(index.body.find("/assets/app-1a2b.js"), std::string::npos);

  auto js = http(d.port(), "GET", "/assets/app-1a2b.js", "", "");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.headers["Content-Type"], "text/javascript; charset=utf-8");
  EXPECT_EQ(js.headers["Cache-Control"], "public, max-age=31536000, immutable");
  EXPECT_EQ(js.body, "export const x = 1;");

  // Raw targets straight onto the socket: no client-side normalisation of the dots.
  for (const char* target :
       {"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt", "/missing.css"}) {
    auto r = http(d.port(), "GET", target, "", "");
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_EQ(r.body.find("not for the web"), std::string::npos) << target;
  }
  // The API keeps its JSON answers and its auth.
  auto api = http(d.port(), "GET", "/api/v1/nothing-here", "", kViewer);
  EXPECT_EQ(api.status, 404);
  EXPECT_EQ(api.headers["Content-Type"], "application/json");
  EXPECT_EQ(http(d.port(), "GET", "/api/v1/runs", "", "").status, 401);
  // A file of the HMI is a known path: other methods than GET and HEAD get 405 with Allow.
  auto post = http(d.port(), "POST", "/index.html", "{}", kOperator);
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.headers["Allow"], "GET, HEAD");
  EXPECT_EQ(http(d.port(), "POST", "/missing.css", "{}", kOperator).status, 404);
}

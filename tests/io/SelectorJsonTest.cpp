#include "io/SelectorJson.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace dockpilot::io {
namespace {

TEST(SelectorJson, RepositoryFileLoadsAndRoundTrips) {
  const auto path = std::filesystem::path(DOCKPILOT_SOURCE_DIR) / "data" / "selector_v1.json";
  const SelectorModel m = load_selector_file(path);
  EXPECT_EQ(m.version, 1);
  EXPECT_GE(m.samples, 5);
  EXPECT_GT(m.start_cov.determinant(), 0.0);
  const SelectorModel n = selector_from_json(selector_to_json(m));
  EXPECT_EQ(n.start_mean, m.start_mean);
  EXPECT_EQ(n.box_cov, m.box_cov);
  EXPECT_EQ(n.mu_threshold, m.mu_threshold);
}

TEST(SelectorJson, BadFieldsAreNamed) {
  auto j = selector_to_json(SelectorModel{});
  j["start_cov"][0][0] = -1.0;
  j["start_cov"][1][1] = -1.0;
  try {
    selector_from_json(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "/start_cov: must be positive definite");
  }
  j = selector_to_json(SelectorModel{});
  j["version"] = 7;
  EXPECT_THROW(selector_from_json(j), std::invalid_argument);
  j = selector_to_json(SelectorModel{});
  j.erase("k_obs");
  try {
    selector_from_json(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "/k_obs: is required");
  }
}

}  // namespace
}  // namespace dockpilot::io

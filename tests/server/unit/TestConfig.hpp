#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon/Config.hpp"

namespace dockpilot::server::test {

inline const char* kOperatorToken = "operator-token-for-tests-0001";
inline const char* kViewerToken = "viewer-token-for-tests-00001";

/// A fresh temporary directory, removed by the destructor.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() /
           ("dockpilot-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// A complete, valid configuration document for tests (real schema and migration dirs).
inline nlohmann::json config_json(const std::filesystem::path& dir) {
  return {{"db", (dir / "test.db").string()},
          {"paths",
           {{"schemas", std::string(DOCKPILOT_SOURCE_DIR) + "/api/schemas"},
            {"migrations", std::string(DOCKPILOT_SOURCE_DIR) + "/migrations"}}},
          {"planner", {{"threads", 2}}},
          {"telemetry", {{"store_flush_interval_s", 0.05}}},
          {"vehicle",
           {{"L1", 9.0},
            {"L2", 3.6},
            {"H", 0.6},
            {"alpha_max", 0.68},
            {"alpha_rate_max", 0.6},
            {"gamma_max", 0.785},
            {"truck", {{"length", 6.0}, {"width", 2.55}, {"rear_overhang", 1.0}}},
            {"trailer", {{"length", 13.6}, {"width", 2.55}, {"rear_overhang", 3.1}}}}},
          {"tokens",
           {{{"name", "op"}, {"role", "operator"}, {"token", kOperatorToken}},
            {{"name", "view"}, {"role", "viewer"}, {"token", kViewerToken}}}},
          {"can", {{"transport", "sim"}}}};
}

inline std::string write_config(const std::filesystem::path& dir, const nlohmann::json& j) {
  auto p = dir / "config.json";
  std::ofstream(p) << j.dump(2);
  return p.string();
}

inline Config load(const std::filesystem::path& dir, const nlohmann::json& j) {
  return load_config({"--config", write_config(dir, j)});
}

}  // namespace dockpilot::server::test

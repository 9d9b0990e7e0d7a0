#pragma once
// The daemon's test configuration and scene, shared by daemon_tests (App without a socket) and
// daemon_integration_tests (the real binary): one place that knows a valid config document.
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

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
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

/// A complete, valid configuration document (real schema and migration dirs, the simulated
/// truck, an operator and a viewer token); `dir` holds the database.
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

/// Writes `j` to dir/config.json; returns its path.
inline std::string write_config(const std::filesystem::path& dir, const nlohmann::json& j) {
  auto p = dir / "config.json";
  std::ofstream(p) << j.dump(2);
  return p.string();
}

/// A docking scene: slot A at (20, 10) facing +x, the truck-trailer lined up at x = start_x.
inline nlohmann::json dock_scenario(double start_x = 24.0) {
  return {{"format_version", 1},
          {"name", "dock-a"},
          {"workspace", {{"x_min", -10.0}, {"y_min", -20.0}, {"x_max", 90.0}, {"y_max", 40.0}}},
          {"initial", {{"beta", 0.0}, {"delta", 0.0}, {"x", start_x}, {"y", 10.0}}},
          {"slots",
           {{{"id", "A"},
             {"pose", {{"x", 20.0}, {"y", 10.0}, {"yaw", 0.0}}},
             {"width", 3.5},
             {"depth", 18.0}}}},
          {"target_slot", "A"}};
}

}  // namespace dockpilot::server::test

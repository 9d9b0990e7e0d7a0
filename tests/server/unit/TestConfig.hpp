#pragma once

#include <nlohmann/json.hpp>

#include "../DaemonTestConfig.hpp"
#include "daemon/Config.hpp"

namespace dockpilot::server::test {

inline Config load(const std::filesystem::path& dir, const nlohmann::json& j) {
  return load_config({"--config", write_config(dir, j)});
}

}  // namespace dockpilot::server::test

// dockpilotd: the DockPilot service daemon (REST + WebSocket API, planner pool, control loop,
// SQLite store). See api/openapi.yaml and config/dockpilotd.example.json.
#include <iostream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "daemon/Config.hpp"
#include "daemon/Server.hpp"

int main(int argc, char** argv) {
  using namespace dockpilot::server;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << usage();
      return 0;
    }
  }
  Config config;
  try {
    config = load_config(args);
  } catch (const ConfigError& e) {
    std::cerr << "dockpilotd: configuration error: " << e.what() << "\n";
    return 2;
  }
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  try {
    return run_daemon(config);
  } catch (const std::exception& e) {
    spdlog::error("dockpilotd: {}", e.what());
    return 1;
  }
}

// dockpilotd: the DockPilot service daemon (REST + WebSocket API, planner pool, control loop,
// SQLite store). See api/openapi.yaml and config/dockpilotd.example.json.
#include <malloc.h>

#include <iostream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "can/RealtimeThread.hpp"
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
    // Generated from the settings table: config/dockpilotd.example.json and docs/daemon.md.
    if (a == "--example-config") {
      std::cout << daemon_settings().example().dump(2) << "\n";
      return 0;
    }
    if (a == "--settings-markdown") {
      std::cout << daemon_settings().markdown();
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
  // Blocks of 128 KiB and more (search trees, plan JSON, store rows) are mapped for themselves
  // and unmapped when freed. glibc's default raises this threshold after each such free (up to
  // 32 MiB), after which they come from the per-thread arenas, whose freed pages the locked
  // memory below never gives back (madvise cannot drop locked pages): RSS then grew with every
  // flood of plans (75 -> 159 MiB over 1000 plans and 5 floods of 50; 69 MiB flat with the fixed
  // threshold; docs/daemon.md "Memory"). Setting it also fixes it (no dynamic adjustment).
  if (mallopt(M_MMAP_THRESHOLD, 128 * 1024) != 1)
    spdlog::warn("mallopt(M_MMAP_THRESHOLD) failed: memory may grow under planning load");
  if (config.control.realtime_priority > 0) {
    // Before any thread exists: the 100 Hz threads' stacks and everything the daemon maps later
    // are resident, so a period never includes a page fault, which can wait for the memory-map
    // lock held by a normally scheduled thread (mmap/munmap in the planners, SQLite, malloc).
    if (auto why = dockpilot::can::lock_memory(); !why.empty())
      spdlog::warn("memory not locked ({}): page faults may delay the control loop", why);
  }
  try {
    return run_daemon(config);
  } catch (const std::exception& e) {
    spdlog::error("dockpilotd: {}", e.what());
    return 1;
  }
}

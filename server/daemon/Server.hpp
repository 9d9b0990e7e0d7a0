#pragma once

#include "daemon/Config.hpp"

namespace dockpilot::server {

/// Runs dockpilotd until SIGINT or SIGTERM: builds the App, listens, broadcasts telemetry at the
/// configured rate, and on a signal stops the truck, cancels planning, flushes the store and
/// returns 0. Throws std::runtime_error on start-up failures.
int run_daemon(const Config& config);

}  // namespace dockpilot::server

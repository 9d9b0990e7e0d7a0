#pragma once

#include <atomic>
#include <cstddef>
#include <string>

#include "daemon/Auth.hpp"
#include "daemon/Metrics.hpp"
#include "daemon/Router.hpp"
#include "daemon/TelemetryHub.hpp"

namespace dockpilot::server {

/// What the network sessions need from the rest of the daemon (no network types here).
struct ServerContext {
  const Router* router = nullptr;
  const Auth* auth = nullptr;
  Metrics* metrics = nullptr;
  TelemetryHub* hub = nullptr;
  std::size_t body_limit = 1 << 20;  ///< [bytes]
  double timeout_s = 30.0;           ///< [s]
  std::size_t ws_queue_limit = 64;   ///< messages per client
  std::size_t ws_send_buffer = 0;    ///< [bytes] SO_SNDBUF of telemetry sockets, 0 = OS default
  std::string foxglove_advertise;    ///< prebuilt advertise message
  std::atomic<std::uint64_t> next_session{1};
};

/// The request target with the value of a `token` query parameter replaced by "***", for logs.
std::string redact_target(const std::string& target);

/// Token offered in Sec-WebSocket-Protocol as "bearer.<token>", or empty.
std::string token_from_subprotocols(const std::string& header);
/// Whether `name` is one of the comma-separated subprotocols in `header`.
bool offers_subprotocol(const std::string& header, const std::string& name);

}  // namespace dockpilot::server

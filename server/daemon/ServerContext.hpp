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
  /// Bounds (issue 14 item 4): connections open at once (HTTP and WebSocket) and telemetry
  /// WebSocket clients; one more is answered 503 with Retry-After and closed.
  std::size_t max_connections = 128;
  std::size_t max_ws_clients = 32;
  std::atomic<std::size_t> open_connections{0};  ///< HttpSession + WebSocketSession objects
  std::atomic<std::size_t> ws_sessions{0};       ///< WebSocketSession objects
};

/// The request target with the value of a `token` query parameter replaced by "***", for logs.
std::string redact_target(const std::string& target);

/// Token offered in Sec-WebSocket-Protocol as "bearer.<token>", or empty.
std::string token_from_subprotocols(const std::string& header);
/// Whether `name` is one of the comma-separated subprotocols in `header`.
bool offers_subprotocol(const std::string& header, const std::string& name);

}  // namespace dockpilot::server

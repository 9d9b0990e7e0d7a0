#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "daemon/TelemetryHub.hpp"

namespace dockpilot::server {

/// The Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1"), server side, as
/// plain functions on strings so it is testable without a socket.
namespace foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

/// {"op":"serverInfo", ...}
std::string server_info(const std::string& session_id);
/// {"op":"advertise","channels":[...]} with the JSON schemas of the state and event channels.
std::string advertise(const std::string& state_schema, const std::string& event_schema);
/// {"op":"status","level":2,"message":...}
std::string status_error(const std::string& message);

/// Binary "Message Data": opcode 0x01, uint32 LE subscription id, uint64 LE timestamp [ns],
/// then the payload.
std::string message_data(std::uint32_t subscription_id, std::uint64_t stamp_ns,
                         const std::string& payload);

/// Subscriptions one client may hold: a client cannot grow the daemon's memory by subscribing.
inline constexpr std::size_t kMaxSubscriptions = 64;

/// Applies a client text message to a session's subscriptions (subscription id -> channel).
/// Returns an error message for malformed or unsupported ops, nullopt on success.
std::optional<std::string> apply_client_message(const std::string& text,
                                                std::map<std::uint32_t, Channel>& subscriptions);

}  // namespace foxglove
}  // namespace dockpilot::server

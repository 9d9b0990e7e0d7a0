#include "daemon/Foxglove.hpp"

#include <nlohmann/json.hpp>

#include "daemon/Utf8.hpp"

namespace dockpilot::server::foxglove {

using nlohmann::json;

std::string server_info(const std::string& session_id) {
  return dump_json(json{{"op", "serverInfo"},
                        {"name", "dockpilotd"},
                        {"capabilities", json::array()},
                        {"supportedEncodings", json::array()},
                        {"metadata", json::object()},
                        {"sessionId", session_id}});
}

std::string advertise(const std::string& state_schema, const std::string& event_schema) {
  json channels = json::array();
  channels.push_back({{"id", static_cast<std::uint32_t>(Channel::State)},
                      {"topic", "/dockpilot/state"},
                      {"encoding", "json"},
                      {"schemaName", "dockpilot.TelemetryState"},
                      {"schema", state_schema},
                      {"schemaEncoding", "jsonschema"}});
  channels.push_back({{"id", static_cast<std::uint32_t>(Channel::Events)},
                      {"topic", "/dockpilot/events"},
                      {"encoding", "json"},
                      {"schemaName", "dockpilot.TelemetryEvent"},
                      {"schema", event_schema},
                      {"schemaEncoding", "jsonschema"}});
  return dump_json(json{{"op", "advertise"}, {"channels", channels}});
}

std::string status_error(const std::string& message) {
  return dump_json(json{{"op", "status"}, {"level", 2}, {"message", message}});
}

std::string message_data(std::uint32_t sub, std::uint64_t stamp, const std::string& payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(0x01));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((sub >> (8 * i)) & 0xff));
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((stamp >> (8 * i)) & 0xff));
  out += payload;
  return out;
}

std::optional<std::string> apply_client_message(const std::string& text,
                                                std::map<std::uint32_t, Channel>& subs) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string())
    return "expected a JSON object with an \"op\"";
  const std::string op = j["op"];
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array())
      return "subscribe: missing subscriptions";
    for (const auto& s : j["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") ||
          !s["id"].is_number_unsigned() || !s["channelId"].is_number_unsigned())
        return "subscribe: each subscription needs unsigned id and channelId";
      const auto ch = s["channelId"].get<std::uint32_t>();
      if (ch != static_cast<std::uint32_t>(Channel::State) &&
          ch != static_cast<std::uint32_t>(Channel::Events))
        return "subscribe: unknown channel " + std::to_string(ch);
      const auto id = s["id"].get<std::uint32_t>();
      if (!subs.count(id) && subs.size() >= kMaxSubscriptions)
        return "subscribe: at most " + std::to_string(kMaxSubscriptions) +
               " subscriptions per client";
      subs[id] = static_cast<Channel>(ch);
    }
    return std::nullopt;
  }
  if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array())
      return "unsubscribe: missing subscriptionIds";
    for (const auto& id : j["subscriptionIds"]) {
      if (!id.is_number_unsigned()) return "unsubscribe: ids must be unsigned";
      subs.erase(id.get<std::uint32_t>());
    }
    return std::nullopt;
  }
  return "unsupported op \"" + op + "\"";
}

}  // namespace dockpilot::server::foxglove

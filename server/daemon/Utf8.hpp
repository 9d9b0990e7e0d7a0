#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace dockpilot::server {

/// Offset of the first byte that does not start a well-formed UTF-8 sequence (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or std::string_view::npos.
std::size_t invalid_utf8_offset(std::string_view s);
inline bool is_valid_utf8(std::string_view s) {
  return invalid_utf8_offset(s) == std::string_view::npos;
}

/// The text for a log line: bytes that are not UTF-8 and control characters become \xNN, so a
/// client cannot forge log lines or leave the log unreadable.
std::string log_safe(std::string_view s);

/// JSON text that never throws: bytes that are not UTF-8 become U+FFFD. Every JSON the daemon
/// writes (responses, events, telemetry, store rows) goes through this, because nlohmann's own
/// dump() throws type_error 316 on them (which once ended the daemon from an error message).
std::string dump_json(const nlohmann::json& j);

}  // namespace dockpilot::server

#pragma once

#include <cstddef>
#include <string_view>

namespace dockpilot::io {

/// Offset of the first byte that does not start a well-formed UTF-8 sequence (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or std::string_view::npos. JSON text
/// is UTF-8 by definition (RFC 8259 section 8.1): parse_json_text refuses the rest with it.
std::size_t invalid_utf8_offset(std::string_view s);
inline bool is_valid_utf8(std::string_view s) {
  return invalid_utf8_offset(s) == std::string_view::npos;
}

}  // namespace dockpilot::io

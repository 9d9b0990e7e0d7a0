#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon/HttpTypes.hpp"

namespace dockpilot::server {

/// Parses a request body. Throws ApiError 400 for malformed JSON, 422 naming the field (JSON
/// pointer) for a number that overflows a double (JSON itself has no NaN or infinity).
nlohmann::json parse_json_body(const std::string& body);

/// JSON pointer of the child `key` / `index` of `parent` (RFC 6901 escaping).
std::string pointer_child(const std::string& parent, const std::string& key);
std::string pointer_child(const std::string& parent, std::size_t index);

/// Typed field readers: throw ApiError 422 with the field's pointer and the reason.
double get_number(const nlohmann::json& obj, const std::string& key, const std::string& ptr);
double get_number_or(const nlohmann::json& obj, const std::string& key, const std::string& ptr,
                     double fallback);
std::string get_string(const nlohmann::json& obj, const std::string& key, const std::string& ptr);
std::string get_string_or(const nlohmann::json& obj, const std::string& key, const std::string& ptr,
                          const std::string& fallback);
const nlohmann::json& get_object(const nlohmann::json& obj, const std::string& key,
                                 const std::string& ptr);
bool get_bool_or(const nlohmann::json& obj, const std::string& key, const std::string& ptr,
                 bool fallback);

[[noreturn]] void throw_invalid(const std::string& pointer, const std::string& why);

}  // namespace dockpilot::server

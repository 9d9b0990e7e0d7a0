#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon/HttpTypes.hpp"
#include "io/ValidationError.hpp"

namespace dockpilot::server {

/// Parses a request body with the edge's one strict reader (io::parse_json_text) and maps its
/// ValidationError with api_error_of: 400 for malformed JSON, bytes that are not UTF-8 and
/// duplicate keys, 422 for a number that overflows a double (JSON itself has no NaN or
/// infinity); every one names the field (JSON pointer).
nlohmann::json parse_json_body(const std::string& body);

/// The HTTP error of invalid input, the route edge's one mapping: a JsonTextError by its kind
/// (400 malformed_json / invalid_utf8 / duplicate_key), any other ValidationError 422 invalid;
/// the pointer "/" for the document.
ApiError api_error_of(const ValidationError& e);

/// JSON pointer of the child `key` / `index` of `parent` (RFC 6901 escaping, io::pointer_join).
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

#include "daemon/JsonUtil.hpp"

#include <cmath>

#include "io/JsonReader.hpp"
#include "io/JsonTextError.hpp"

namespace dockpilot::server {

using nlohmann::json;

std::string pointer_child(const std::string& parent, const std::string& key) {
  return io::pointer_join(parent, key);
}

std::string pointer_child(const std::string& parent, std::size_t index) {
  return io::pointer_join(parent, index);
}

ApiError api_error_of(const ValidationError& e) {
  // The document itself is "/" in the daemon's error bodies, except for a syntax error, whose
  // pointer (where the parser stood) is omitted at the document level.
  const std::string ptr = e.pointer().empty() ? "/" : e.pointer();
  if (const auto* text = dynamic_cast<const io::JsonTextError*>(&e)) {
    switch (text->kind()) {
      case io::JsonTextError::Kind::Syntax:
        return ApiError{400, "malformed_json", e.reason(), e.pointer()};
      case io::JsonTextError::Kind::Encoding:
        return ApiError{400, "invalid_utf8", e.reason(), ptr};
      case io::JsonTextError::Kind::DuplicateKey:
        return ApiError{400, "duplicate_key", e.reason(), ptr};
      case io::JsonTextError::Kind::Overflow:
        break;  // a value, as any other that breaks a rule
    }
  }
  return ApiError{422, "invalid", e.reason(), ptr};
}

json parse_json_body(const std::string& body) {
  try {
    return io::parse_json_text(body);
  } catch (const ValidationError& e) {
    throw api_error_of(e);
  }
}

void throw_invalid(const std::string& pointer, const std::string& why) {
  throw ApiError{422, "invalid", why, pointer.empty() ? "/" : pointer};
}

static const json& field(const json& obj, const std::string& key, const std::string& ptr) {
  if (!obj.is_object()) throw_invalid(ptr, "must be an object");
  auto it = obj.find(key);
  if (it == obj.end()) throw_invalid(pointer_child(ptr, key), "is required");
  return *it;
}

double get_number(const json& obj, const std::string& key, const std::string& ptr) {
  const json& v = field(obj, key, ptr);
  if (!v.is_number()) throw_invalid(pointer_child(ptr, key), "must be a number");
  double d = v.get<double>();
  if (!std::isfinite(d)) throw_invalid(pointer_child(ptr, key), "must be finite");
  return d;
}

double get_number_or(const json& obj, const std::string& key, const std::string& ptr,
                     double fallback) {
  if (!obj.is_object() || !obj.contains(key)) return fallback;
  return get_number(obj, key, ptr);
}

std::string get_string(const json& obj, const std::string& key, const std::string& ptr) {
  const json& v = field(obj, key, ptr);
  if (!v.is_string()) throw_invalid(pointer_child(ptr, key), "must be a string");
  return v.get<std::string>();
}

std::string get_string_or(const json& obj, const std::string& key, const std::string& ptr,
                          const std::string& fallback) {
  if (!obj.is_object() || !obj.contains(key)) return fallback;
  return get_string(obj, key, ptr);
}

const json& get_object(const json& obj, const std::string& key, const std::string& ptr) {
  const json& v = field(obj, key, ptr);
  if (!v.is_object()) throw_invalid(pointer_child(ptr, key), "must be an object");
  return v;
}

bool get_bool_or(const json& obj, const std::string& key, const std::string& ptr, bool fallback) {
  if (!obj.is_object() || !obj.contains(key)) return fallback;
  const json& v = obj.at(key);
  if (!v.is_boolean()) throw_invalid(pointer_child(ptr, key), "must be true or false");
  return v.get<bool>();
}

}  // namespace dockpilot::server

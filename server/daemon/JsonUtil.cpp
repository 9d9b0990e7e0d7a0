#include "daemon/JsonUtil.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "daemon/Utf8.hpp"

namespace dockpilot::server {

using nlohmann::json;

std::string pointer_child(const std::string& parent, const std::string& key) {
  std::string k;
  for (char c : key) {
    if (c == '~')
      k += "~0";
    else if (c == '/')
      k += "~1";
    else
      k += c;
  }
  return parent + "/" + k;
}

std::string pointer_child(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

namespace {
// SAX handler that only tracks where the parser is, so an error nlohmann reports without a
// location (a number overflow, a byte that is not UTF-8) can be named by its JSON pointer.
struct PointerTracker : nlohmann::json_sax<json> {
  struct Level {
    bool array;
    std::size_t index;
    std::string key;
    bool expecting_key;  ///< objects: the next string read is a key, not a value
  };
  std::vector<Level> stack;
  std::string error_pointer;
  bool error_in_key = false;
  std::size_t error_offset = 0;

  std::string pointer() const {
    std::string p;
    for (const auto& l : stack) {
      if (!l.array && l.expecting_key) break;  // inside a key: the object is the location
      p = l.array ? pointer_child(p, l.index) : pointer_child(p, l.key);
    }
    return p;
  }
  bool value() {
    if (!stack.empty()) {
      if (stack.back().array)
        ++stack.back().index;
      else
        stack.back().expecting_key = true;
    }
    return true;
  }
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    stack.push_back({false, 0, "", true});
    return true;
  }
  bool key(string_t& k) override {
    stack.back().key = k;
    stack.back().expecting_key = false;
    return true;
  }
  bool end_object() override {
    stack.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    stack.push_back({true, 0, "", false});
    return true;
  }
  bool end_array() override {
    stack.pop_back();
    return value();
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception&) override {
    error_in_key = !stack.empty() && !stack.back().array && stack.back().expecting_key;
    error_pointer = pointer();
    error_offset = position;
    return false;
  }
};
}  // namespace

json parse_json_body(const std::string& body) {
  // Bytes that are not UTF-8 are refused before parsing: nlohmann's message would quote them,
  // and JSON (RFC 8259) is UTF-8 by definition.
  if (auto bad = invalid_utf8_offset(body); bad != std::string_view::npos) {
    PointerTracker t;
    json::sax_parse(body.substr(0, bad), &t);  // where the parser stands at that byte
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(body[bad]));
    const std::string where = t.error_in_key ? "a key of this object" : "this value";
    throw ApiError{400, "invalid_utf8",
                   std::string("byte ") + hex + " at offset " + std::to_string(bad) + " in " +
                       where + " is not UTF-8",
                   t.error_pointer.empty() ? "/" : t.error_pointer};
  }
  try {
    return json::parse(body);
  } catch (const json::out_of_range& e) {
    PointerTracker t;
    json::sax_parse(body, &t);
    throw ApiError{422, "invalid", "number is not finite (overflows a double)",
                   t.error_pointer.empty() ? "/" : t.error_pointer};
  } catch (const json::exception& e) {
    throw ApiError{400, "malformed_json", e.what(), ""};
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

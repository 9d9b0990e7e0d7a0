#include "daemon/JsonUtil.hpp"

#include <cmath>
#include <vector>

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
// SAX handler that only tracks where the parser is, so a number overflow (which nlohmann reports
// as out_of_range 406 without a location) can be named by its JSON pointer.
struct PointerTracker : nlohmann::json_sax<json> {
  struct Level {
    bool array;
    std::size_t index;
    std::string key;
  };
  std::vector<Level> stack;
  std::string error_pointer;
  std::string error_message;

  std::string pointer() const {
    std::string p;
    for (const auto& l : stack) {
      p = l.array ? pointer_child(p, l.index) : pointer_child(p, l.key);
    }
    return p;
  }
  bool value() {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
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
    stack.push_back({false, 0, ""});
    return true;
  }
  bool key(string_t& k) override {
    stack.back().key = k;
    return true;
  }
  bool end_object() override {
    stack.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    stack.push_back({true, 0, ""});
    return true;
  }
  bool end_array() override {
    stack.pop_back();
    return value();
  }
  bool parse_error(std::size_t, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    error_pointer = pointer();
    error_message = ex.what();
    return false;
  }
};
}  // namespace

json parse_json_body(const std::string& body) {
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

#include "io/JsonReader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/JsonTextError.hpp"
#include "io/Utf8.hpp"

namespace dockpilot::io {

using nlohmann::json;

namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

/// SAX handler that builds the DOM like nlohmann's own, while knowing the JSON pointer of the
/// value being read, so a syntax error can name the field it broke. An error inside an object
/// where a key is due names the object (error_in_key).
class TrackingSax {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  json root;
  JsonTextError::Kind error_kind = JsonTextError::Kind::Syntax;
  std::string error_pointer;
  std::string error_reason;
  bool error_in_key = false;
  /// Only locating a byte (parse_json_text's UTF-8 check): a duplicate key before it must not
  /// end the walk there.
  bool allow_duplicate_keys = false;

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(number_integer_t v) { return put(v); }
  bool number_unsigned(number_unsigned_t v) { return put(v); }
  bool number_float(number_float_t v, const string_t&) { return put(v); }
  bool string(string_t& v) { return put(v); }
  bool binary(binary_t& v) { return put(json::binary(v)); }

  bool start_object(std::size_t) {
    json* node = place(json::object());
    if (node == nullptr) return false;
    frames_.push_back({node, false, {}, false, {}});
    return true;
  }
  bool key(string_t& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second && !allow_duplicate_keys) {
      error_kind = JsonTextError::Kind::DuplicateKey;
      error_pointer = pointer_join(current_pointer_of_container(), k);
      error_reason = "duplicate key";
      return false;
    }
    f.key = k;
    f.has_key = true;
    return true;
  }
  bool end_object() {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t) {
    json* node = place(json::array());
    if (node == nullptr) return false;
    frames_.push_back({node, true, {}, false, {}});
    return true;
  }
  bool end_array() {
    frames_.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string& last_token,
                   const nlohmann::detail::exception& ex) {
    if (!error_reason.empty()) return false;  // our own error (duplicate key) came first
    error_pointer = value_pointer();
    error_in_key = !frames_.empty() && !frames_.back().is_array && !frames_.back().has_key;
    if (ex.id == 406) {
      // out_of_range 406: the lexer read a number that overflows a double. Valid JSON syntax,
      // a value no double holds.
      error_kind = JsonTextError::Kind::Overflow;
      error_reason = "number is not finite (overflows a double)";
      return false;
    }
    std::string what = ex.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix: the user needs the reason.
    if (const auto close = what.find("] "); what.rfind("[json.", 0) == 0 && close != what.npos) {
      what = what.substr(close + 2);
    }
    error_reason = "invalid JSON: " + what;
    // The lexer stops at the first character that cannot start a literal: "N" of NaN, "I" of
    // Infinity (also after a minus sign).
    const char last = last_token.empty() ? '\0' : last_token.back();
    if (last == 'N' || last == 'I' || last_token.find("nan") != std::string::npos ||
        last_token.find("inf") != std::string::npos) {
      error_reason += " (NaN and Infinity are not JSON numbers)";
    }
    return false;
  }

 private:
  struct Frame {
    json* node;
    bool is_array;
    std::string key;
    bool has_key;
    std::set<std::string> keys;
  };

  std::string pointer_of(std::size_t depth) const {
    // Pointer of frames_[depth]'s node itself.
    std::string p;
    for (std::size_t i = 0; i < depth; ++i) {
      const Frame& f = frames_[i];
      p = f.is_array ? pointer_join(p, f.node->size() - 1) : pointer_join(p, f.key);
    }
    return p;
  }
  std::string current_pointer_of_container() const {
    return frames_.empty() ? "" : pointer_of(frames_.size() - 1);
  }
  /// Pointer of the value about to be read.
  std::string value_pointer() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    const std::string base = current_pointer_of_container();
    if (f.is_array) return pointer_join(base, f.node->size());
    return f.has_key ? pointer_join(base, f.key) : base;
  }

  json* place(json v) {
    if (frames_.empty()) {
      root = std::move(v);
      return &root;
    }
    Frame& f = frames_.back();
    if (f.is_array) {
      f.node->push_back(std::move(v));
      return &f.node->back();
    }
    json& slot = (*f.node)[f.key];
    slot = std::move(v);
    f.has_key = false;  // the next string is a key
    return &slot;
  }
  bool put(json v) { return place(std::move(v)) != nullptr; }

  std::vector<Frame> frames_;
};

}  // namespace

std::string pointer_join(const std::string& base, const std::string& token) {
  std::string out = base + "/";
  for (const char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string pointer_join(const std::string& base, std::size_t index) {
  return base + "/" + std::to_string(index);
}

json parse_json_text(const std::string& text) {
  // Bytes that are not UTF-8 are refused before parsing: nlohmann's message would quote them,
  // and JSON (RFC 8259) is UTF-8 by definition. Where the parser stands at that byte names it.
  if (const auto bad = invalid_utf8_offset(text); bad != std::string_view::npos) {
    TrackingSax at;
    at.allow_duplicate_keys = true;
    (void)json::sax_parse(text.substr(0, bad), &at, json::input_format_t::json, true, false);
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
    throw JsonTextError(JsonTextError::Kind::Encoding, at.error_pointer,
                        std::string("byte ") + hex + " at offset " + std::to_string(bad) + " in " +
                            (at.error_in_key ? "a key of this object" : "this value") +
                            " is not UTF-8");
  }
  TrackingSax sax;
  const bool ok = json::sax_parse(text, &sax, json::input_format_t::json, true, false);
  if (!ok) {
    throw JsonTextError(sax.error_kind, sax.error_pointer,
                        sax.error_reason.empty() ? "invalid JSON" : sax.error_reason);
  }
  return std::move(sax.root);
}

json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ValidationError("", "cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ValidationError("", "cannot read '" + path + "'");
  return parse_json_text(buf.str());
}

std::string json_type_name(const json& j) {
  if (j.is_number()) return "number";
  if (j.is_boolean()) return "boolean";
  return j.type_name();
}

double check_number(const json& j, const std::string& ptr, const NumberRange& r) {
  if (!j.is_number()) throw ValidationError(ptr, "must be a number, got " + json_type_name(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw ValidationError(ptr, "must be finite");
  const bool below = r.min_exclusive ? !(v > r.min) : !(v >= r.min);
  const bool above = r.max_exclusive ? !(v < r.max) : !(v <= r.max);
  if (below || above) {
    std::string rule;
    if (below && r.min == 0.0) {
      rule = r.min_exclusive ? "must be > 0" : "must be >= 0";
    } else {
      rule = std::string("must be in ") + (r.min_exclusive ? "(" : "[") + fmt(r.min) + ", " +
             fmt(r.max) + (r.max_exclusive ? ")" : "]");
    }
    const std::string unit = r.unit[0] != '\0' ? std::string(" ") + r.unit : std::string();
    throw ValidationError(ptr, rule + unit + " (got " + fmt(v) + unit + ")");
  }
  return v;
}

ObjectReader::ObjectReader(const json& j, std::string pointer)
    : j_(j), pointer_(std::move(pointer)) {
  if (!j_.is_object()) throw ValidationError(pointer_, "must be an object, got " + json_type_name(j_));
}

bool ObjectReader::has(const std::string& key) const {
  return j_.contains(key);
}

const json& ObjectReader::required(const std::string& key) {
  used_.insert(key);
  const auto it = j_.find(key);
  if (it == j_.end()) throw ValidationError(pointer(key), "required field is missing");
  return *it;
}

const json* ObjectReader::optional(const std::string& key) {
  used_.insert(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

double ObjectReader::number(const std::string& key, const NumberRange& r) {
  return check_number(required(key), pointer(key), r);
}

double ObjectReader::number_or(const std::string& key, double fallback, const NumberRange& r) {
  const json* v = optional(key);
  return v == nullptr ? fallback : check_number(*v, pointer(key), r);
}

std::optional<double> ObjectReader::optional_number(const std::string& key, const NumberRange& r) {
  const json* v = optional(key);
  if (v == nullptr) return std::nullopt;
  return check_number(*v, pointer(key), r);
}

bool ObjectReader::boolean_or(const std::string& key, bool fallback) {
  const json* v = optional(key);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) {
    throw ValidationError(pointer(key), "must be a boolean, got " + json_type_name(*v));
  }
  return v->get<bool>();
}

std::string ObjectReader::string(const std::string& key) {
  const json& v = required(key);
  if (!v.is_string()) throw ValidationError(pointer(key), "must be a string, got " + json_type_name(v));
  return v.get<std::string>();
}

std::string ObjectReader::string_or(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return string(key);
}

std::uint64_t ObjectReader::uint_or(const std::string& key, std::uint64_t fallback,
                                    std::uint64_t max) {
  const json* v = optional(key);
  if (v == nullptr) return fallback;
  const std::string p = pointer(key);
  if (v->is_number_unsigned()) {
    const auto u = v->get<std::uint64_t>();
    if (u > max) throw ValidationError(p, "must be at most " + std::to_string(max));
    return u;
  }
  if (v->is_number_integer()) throw ValidationError(p, "must be >= 0");
  if (v->is_number_float()) {
    const double d = v->get<double>();
    if (!std::isfinite(d) || d != std::floor(d)) throw ValidationError(p, "must be an integer");
    if (d < 0.0) throw ValidationError(p, "must be >= 0");
    if (d > static_cast<double>(max)) {
      throw ValidationError(p, "must be at most " + std::to_string(max));
    }
    return static_cast<std::uint64_t>(d);
  }
  throw ValidationError(p, "must be a non-negative integer, got " + json_type_name(*v));
}

std::string ObjectReader::choice(const std::string& key, const std::vector<std::string>& allowed) {
  const std::string s = string(key);
  for (const auto& a : allowed) {
    if (s == a) return s;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  throw ValidationError(pointer(key), "unknown value \"" + s + "\" (expected one of " + list + ")");
}

std::string ObjectReader::choice_or(const std::string& key, const std::string& fallback,
                                    const std::vector<std::string>& allowed) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return choice(key, allowed);
}

std::vector<double> ObjectReader::number_array(const std::string& key, std::size_t size,
                                               const NumberRange& r) {
  const json& v = required(key);
  const std::string p = pointer(key);
  if (!v.is_array()) throw ValidationError(p, "must be an array, got " + json_type_name(v));
  if (v.size() != size) {
    throw ValidationError(p, "must have exactly " + std::to_string(size) + " numbers, got " +
                            std::to_string(v.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < size; ++i) out.push_back(check_number(v[i], pointer_join(p, i), r));
  return out;
}

ObjectReader ObjectReader::object(const std::string& key) {
  return ObjectReader(required(key), pointer(key));
}

void ObjectReader::finish() const {
  for (const auto& item : j_.items()) {
    if (used_.count(item.key()) == 0) throw ValidationError(pointer(item.key()), "unknown field");
  }
}

}  // namespace dockpilot::io

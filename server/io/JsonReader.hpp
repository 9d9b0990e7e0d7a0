#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/ValidationError.hpp"

namespace dockpilot::io {

/// Appends one reference token to a JSON pointer, escaping '~' and '/' (RFC 6901).
std::string pointer_join(const std::string& base, const std::string& token);
std::string pointer_join(const std::string& base, std::size_t index);

/// Parses JSON text strictly: syntax errors (including NaN / Infinity literals, which JSON does
/// not have), numbers that overflow a double and duplicate object keys throw ValidationError naming
/// the pointer of the value being read.
nlohmann::json parse_json_text(const std::string& text);

/// Reads a whole file and parses it with parse_json_text. An unreadable file throws ValidationError
/// with pointer "" and the OS reason.
nlohmann::json read_json_file(const std::string& path);

/// Allowed interval of a number field. Every number must also be finite.
struct NumberRange {
  double min = -1e6;
  double max = 1e6;
  bool min_exclusive = false;
  bool max_exclusive = false;
  const char* unit = "";  ///< appended to range messages, e.g. "rad", so unit slips are obvious

  static NumberRange any(double limit = 1e6, const char* unit = "") {
    return {-limit, limit, false, false, unit};
  }
  static NumberRange positive(double max = 1e6, const char* unit = "") {
    return {0.0, max, true, false, unit};
  }
  static NumberRange non_negative(double max = 1e6, const char* unit = "") {
    return {0.0, max, false, false, unit};
  }
  static NumberRange between(double lo, double hi, const char* unit = "") {
    return {lo, hi, false, false, unit};
  }
};

/// Checks a number at `pointer` and returns it; throws ValidationError naming the pointer otherwise.
double check_number(const nlohmann::json& j, const std::string& pointer, const NumberRange& r);

/// Typed, pointer-aware access to the members of one JSON object. Every member read is
/// remembered; finish() rejects members that were never read (a typo must not become a silent
/// default).
class ObjectReader {
 public:
  /// Throws ValidationError if `j` is not an object.
  ObjectReader(const nlohmann::json& j, std::string pointer);

  const std::string& pointer() const { return pointer_; }
  std::string pointer(const std::string& key) const { return pointer_join(pointer_, key); }
  bool has(const std::string& key) const;

  /// The member (marks it read); throws "required field is missing".
  const nlohmann::json& required(const std::string& key);
  /// The member or nullptr (marks it read).
  const nlohmann::json* optional(const std::string& key);

  double number(const std::string& key, const NumberRange& r);
  double number_or(const std::string& key, double fallback, const NumberRange& r);
  std::optional<double> optional_number(const std::string& key, const NumberRange& r);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  /// Non-negative integer (JSON integer or a double with an integral value) up to max.
  std::uint64_t uint_or(const std::string& key, std::uint64_t fallback,
                        std::uint64_t max = std::numeric_limits<std::uint64_t>::max());
  /// A string that must be one of `allowed`; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed);
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed);
  /// Fixed-length array of numbers, each checked against r.
  std::vector<double> number_array(const std::string& key, std::size_t size, const NumberRange& r);
  /// Object member; throws if present but not an object.
  ObjectReader object(const std::string& key);

  /// Throws ValidationError for the first member that was never read: "unknown field".
  void finish() const;

 private:
  const nlohmann::json& j_;
  std::string pointer_;
  std::set<std::string> used_;
};

/// "number", "string", "object", ... as used in error messages.
std::string json_type_name(const nlohmann::json& j);

}  // namespace dockpilot::io

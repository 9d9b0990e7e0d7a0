#include "daemon/SettingTable.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "daemon/Config.hpp"
#include "daemon/JsonUtil.hpp"

namespace dockpilot::server {

namespace fs = std::filesystem;
using nlohmann::json;

SettingTable::SettingTable(std::vector<Row> rows) : rows_(std::move(rows)) {}

// "/http/tls/certificate" -> "/http/tls"; "/db" -> "".
static std::string parent_of(const std::string& pointer) {
  return pointer.substr(0, pointer.rfind('/'));
}

static std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string SettingTable::range_text(const Row& row) {
  if (row.kind == Kind::Boolean) return "true or false";
  if (row.kind == Kind::String && !row.choices.empty()) {
    std::string text;
    for (std::size_t i = 0; i < row.choices.size(); ++i) {
      if (i > 0) text += i + 1 == row.choices.size() ? " or " : ", ";
      text += "\"" + row.choices[i] + "\"";
    }
    return text;
  }
  if (row.kind != Kind::Number && row.kind != Kind::Integer) return "";
  const std::string unit = row.kind == Kind::Number && !row.unit.empty() ? " " + row.unit : "";
  const std::string what = row.kind == Kind::Integer ? "an integer " : "";
  if (row.min && row.max)
    return what + "in " + (row.min_exclusive ? "(" : "[") + format_number(*row.min) + ", " +
           format_number(*row.max) + "]" + unit;
  if (row.min) return what + (row.min_exclusive ? "> " : ">= ") + format_number(*row.min) + unit;
  if (row.max) return what + "<= " + format_number(*row.max) + unit;
  return row.kind == Kind::Integer ? "an integer" : "a number";
}

json SettingTable::default_of(const Row& row) const {
  if (!row.fallback.is_null()) return row.fallback;
  if (!row.get) return nullptr;
  Config defaults;
  json value = row.get(defaults);
  // An empty string is no default (a path or name that is required or optional).
  if (value.is_string() && value.get<std::string>().empty()) return nullptr;
  return value;
}

// Every key of an object on the way to a row must itself be a row or lie on the way to one; a
// row's own value (an Object row's) is its setter's to check.
void SettingTable::check_keys(const json& obj, const std::string& pointer) const {
  if (!obj.is_object()) throw_invalid(pointer, "must be an object");
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string child = pointer_child(pointer, it.key());
    bool row = false, on_the_way = false;
    for (const Row& r : rows_) {
      if (r.pointer == child) row = true;
      if (r.pointer.rfind(child + "/", 0) == 0) on_the_way = true;
    }
    if (row) continue;
    if (!on_the_way) throw_invalid(child, "unknown setting");
    check_keys(it.value(), child);
  }
}

void SettingTable::read_row(const Row& row, const json& value, const fs::path& base_dir,
                            Config& config) const {
  const std::string& ptr = row.pointer;
  const std::string note = row.note.empty() ? "" : " (" + row.note + ")";
  switch (row.kind) {
    case Kind::Number:
    case Kind::Integer: {
      if (!value.is_number()) throw_invalid(ptr, "must be " + (row.kind == Kind::Integer
                                                                   ? std::string("an integer")
                                                                   : std::string("a number")));
      const double v = value.get<double>();
      // Counts without an upper bound still stop at 10^9 (a size_t, and a typo's guard).
      const double max = row.max ? *row.max : (row.kind == Kind::Integer ? 1e9 : INFINITY);
      const bool below = row.min && (row.min_exclusive ? !(v > *row.min) : !(v >= *row.min));
      if (!std::isfinite(v) || below || v > max ||
          (row.kind == Kind::Integer && v != std::floor(v)))
        throw_invalid(ptr, "must be " + range_text(row) + note);
      break;
    }
    case Kind::Boolean:
      if (!value.is_boolean()) throw_invalid(ptr, "must be true or false");
      break;
    case Kind::String:
    case Kind::Path:
      if (!value.is_string()) throw_invalid(ptr, "must be a string");
      if (!row.choices.empty()) {
        bool known = false;
        for (const auto& c : row.choices) known = known || value.get<std::string>() == c;
        if (!known) throw_invalid(ptr, "must be " + range_text(row));
      }
      break;
    case Kind::Object:
      break;
  }
  if (row.kind == Kind::Path) {
    fs::path path(value.get<std::string>());
    // "" stays "" (paths/web: serve none).
    if (!path.empty() && path.is_relative()) path = base_dir / path;
    row.set(config, path.empty() ? json("") : json(path.lexically_normal().string()), ptr);
  } else {
    row.set(config, value, ptr);
  }
}

void SettingTable::read(const json& file, const fs::path& base_dir, Config& config) const {
  if (!file.is_object()) throw_invalid("", "the configuration must be a JSON object");
  check_keys(file, "");
  for (const Row& row : rows_) {
    const json::json_pointer ptr(row.pointer);
    if (file.contains(ptr)) {
      read_row(row, file.at(ptr), base_dir, config);
    } else if (row.required) {
      throw_invalid(row.pointer,
                    "is required" + (row.required_note.empty() ? "" : " " + row.required_note));
    } else if (!row.fallback.is_null()) {
      // A fallback is the daemon's value as written in the file: it takes the same path.
      read_row(row, row.fallback, base_dir, config);
    }
  }
}

static std::string shown_default(const SettingTable& table, const SettingTable::Row& row) {
  if (!row.default_text.empty()) return row.default_text;
  const json d = table.default_of(row);
  if (d.is_null()) return row.required ? "required" : "none";
  return d.is_string() ? "\"" + d.get<std::string>() + "\"" : d.dump();
}

std::string SettingTable::help() const {
  std::string out;
  for (const Row& row : rows_) {
    std::string line = "  " + row.pointer.substr(1);
    line.resize(std::max<std::size_t>(line.size() + 1, 34), ' ');
    line += (row.unit.empty() ? "" : "[" + row.unit + "] ") + row.description + " (" +
            shown_default(*this, row);
    const std::string range = range_text(row);
    if (!range.empty() && row.kind != Kind::Boolean) line += "; " + range;
    out += line + ")\n";
  }
  return out;
}

nlohmann::ordered_json SettingTable::example() const {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const Row& row : rows_) {
    if (!row.in_example) continue;
    const json value = row.example.is_null() ? default_of(row) : row.example;
    if (value.is_null()) continue;
    out[nlohmann::ordered_json::json_pointer(row.pointer)] = nlohmann::ordered_json::parse(value.dump());
  }
  return out;
}

std::string SettingTable::markdown() const {
  std::string out =
      "| setting | unit | default | valid | description |\n|---|---|---|---|---|\n";
  for (const Row& row : rows_) {
    std::string range = range_text(row);
    if (!row.note.empty()) range += range.empty() ? row.note : " (" + row.note + ")";
    out += "| `" + row.pointer.substr(1) + "` | " + row.unit + " | " + shown_default(*this, row) +
           " | " + range + " | " + row.description + " |\n";
  }
  return out;
}

}  // namespace dockpilot::server

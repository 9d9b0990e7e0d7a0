#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dockpilot::server {

struct Config;

/// The settings of a configuration file declared once (issue 16 item 3). Each row names a
/// setting by its JSON pointer and carries its type, unit, range, description, default and where
/// it lands in Config; that one declaration drives reading (type and range checks, unknown keys,
/// defaults), `--help`, the example file and the settings table of docs/daemon.md, the way
/// ros2_controllers' generate_parameter_library drives a node's parameters from one YAML file.
///
/// Defaults live in one place each: a row's `fallback` when the daemon's value differs from the
/// struct it lands in (a core parameter struct whose default is the thesis's, not the daemon's),
/// otherwise the member initializer of that struct, read through the row's accessor from a
/// default-constructed Config.
class SettingTable {
 public:
  enum class Kind {
    Number,   ///< a finite JSON number
    Integer,  ///< a JSON number with no fractional part
    Boolean,  ///< true or false
    String,   ///< a string, optionally one of `choices`
    Path,     ///< a string naming a file or directory, relative ones resolved against the file's
              ///< directory before `set` sees them
    Object,   ///< a structured value (vehicle, tokens, ...) read by `set` itself, which checks its
              ///< own keys
  };

  /// Writes a (checked; for Path: resolved) value into the configuration. `pointer` is the
  /// row's, for errors the setter raises itself (cross checks, files that do not exist).
  using Setter =
      std::function<void(Config&, const nlohmann::json& value, const std::string& pointer)>;
  /// Reads the value a setting has in a default-constructed Config (its default when the row has
  /// no fallback).
  using Getter = std::function<nlohmann::json(Config&)>;

  struct Row {
    std::string pointer;      ///< "/http/timeout_s"
    Kind kind = Kind::Number;
    std::string unit;         ///< "s", "m/s^2", "bytes", "" (none)
    std::string description;  ///< one line, for --help and the docs table
    Setter set;
    Getter get;                        ///< null: no default shown (required or optional)
    nlohmann::json fallback;           ///< null: the default is get() of a default Config
    nlohmann::json example;            ///< the example file's value; null: the default
    bool in_example = true;            ///< false: documented only (e.g. TLS files)
    bool required = false;
    std::string required_note;         ///< appended to "is required"
    std::optional<double> min, max;    ///< range, inclusive unless min_exclusive
    bool min_exclusive = false;
    std::vector<std::string> choices;  ///< String: the accepted values
    std::string note;                  ///< why the range is what it is, appended to range errors
    std::string default_text;          ///< shown instead of the default (e.g. a build path)
  };

  explicit SettingTable(std::vector<Row> rows);

  const std::vector<Row>& rows() const { return rows_; }

  /// Reads `file` into `config`: every key must be a row or lie on the way to one; every row
  /// present is type and range checked and set; every row absent gets its fallback, or is an
  /// error when required. Throws ApiError naming the setting's JSON pointer.
  void read(const nlohmann::json& file, const std::filesystem::path& base_dir,
            Config& config) const;

  /// A row's default as JSON (null: none).
  nlohmann::json default_of(const Row& row) const;
  /// "an integer >= 1", "in (0, 0.1] s": what a valid value is, for errors and docs.
  static std::string range_text(const Row& row);

  /// One line per setting, for `--help`.
  std::string help() const;
  /// The example configuration: every setting with its example value or default, in table
  /// order (config/dockpilotd.example.json is this, dumped with 2 spaces and a newline).
  nlohmann::ordered_json example() const;
  /// The settings table of docs/daemon.md (Markdown).
  std::string markdown() const;

 private:
  void check_keys(const nlohmann::json& obj, const std::string& pointer) const;
  void read_row(const Row& row, const nlohmann::json& value,
                const std::filesystem::path& base_dir, Config& config) const;

  std::vector<Row> rows_;
};

}  // namespace dockpilot::server

#pragma once
// The argument walk every subcommand shares: options with values, flags and positionals, with
// every error naming the option it concerns (a bad `--runs x` says "--runs: ...", not "stoi").
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace dockpilot::cli {

/// A non-negative integer (at most 19 digits). Throws std::invalid_argument naming `option`.
std::uint64_t parse_unsigned_option(std::string_view option, const std::string& value);
/// A finite number. Throws std::invalid_argument naming `option`.
double parse_number_option(std::string_view option, const std::string& value);
/// A finite number > 0. Throws std::invalid_argument naming `option`.
double parse_positive_option(std::string_view option, const std::string& value);

/// Walks `args` one argument at a time. Misuse of the command line throws std::invalid_argument
/// with the option's name; run it inside parse_arguments(), which prints the error and the usage.
class ArgCursor {
 public:
  explicit ArgCursor(const std::vector<std::string>& args, std::size_t first = 0)
      : args_(args), next_(first) {}

  /// Moves to the next argument; false after the last one.
  bool next();
  const std::string& arg() const { return args_[current_]; }
  bool is(std::string_view option) const { return arg() == option; }
  bool is_help() const { return is("--help") || is("-h"); }
  /// "-x" or "--xyz" ("-" alone is a positional: stdin/stdout by convention).
  bool is_option() const { return arg().size() > 1 && arg()[0] == '-'; }

  /// The argument after the current option, consumed. Throws "OPTION: missing value".
  std::string value();
  /// An integer value in [min, max].
  int int_value(int min, int max = 1'000'000);
  std::uint64_t unsigned_value() { return parse_unsigned_option(arg(), value()); }
  /// A number > 0 (budgets [ms], durations [s]).
  double positive_value() { return parse_positive_option(arg(), value()); }
  /// A number in [min, max].
  double number_value(double min, double max);
  /// A comma-separated list without empty items; at least one item.
  std::vector<std::string> list_value();

  /// Stores the current positional argument in `slot` when it is still empty; otherwise (or for
  /// an unknown option) throws.
  void positional(std::string& slot);
  /// Throws for the current argument: "unknown option '--x'" or "unexpected argument 'y'".
  [[noreturn]] void reject() const;

 private:
  const std::vector<std::string>& args_;
  std::size_t next_;
  std::size_t current_ = 0;
};

/// Runs `parse`, which returns false when it printed the help. A std::exception from it is printed
/// as "dockpilot COMMAND: what" followed by `usage()`, on stderr. Returns -1 when the command
/// should go on, otherwise its exit code (0 after --help, 2 after an error).
int parse_arguments(const char* command, void (*usage)(), const std::function<bool()>& parse);

}  // namespace dockpilot::cli

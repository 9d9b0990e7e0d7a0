#include "ArgCursor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dockpilot::cli {

namespace {
std::invalid_argument bad(std::string_view option, const std::string& why) {
  return std::invalid_argument(std::string(option) + ": " + why);
}
std::string shortest(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::uint64_t parse_unsigned_option(std::string_view option, const std::string& v) {
  if (v.empty() || v.size() > 19 || v.find_first_not_of("0123456789") != std::string::npos)
    throw bad(option, "must be a non-negative integer, got '" + v + "'");
  return std::stoull(v);
}

double parse_number_option(std::string_view option, const std::string& v) {
  double x = 0.0;
  std::size_t used = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size() || !std::isfinite(x))
    throw bad(option, "must be a finite number, got '" + v + "'");
  return x;
}

double parse_positive_option(std::string_view option, const std::string& v) {
  const double x = parse_number_option(option, v);
  if (!(x > 0)) throw bad(option, "must be > 0, got '" + v + "'");
  return x;
}

bool ArgCursor::next() {
  if (next_ >= args_.size()) return false;
  current_ = next_++;
  return true;
}

std::string ArgCursor::value() {
  if (next_ >= args_.size()) throw bad(arg(), "missing value");
  return args_[next_++];
}

int ArgCursor::int_value(int min, int max) {
  const std::string option = arg();
  const std::string v = value();
  const bool digits = !v.empty() && v.size() <= 9 &&
                      v.find_first_not_of("0123456789", v[0] == '-' ? 1 : 0) == std::string::npos &&
                      v != "-";
  if (!digits) throw bad(option, "must be an integer, got '" + v + "'");
  const int x = std::stoi(v);
  if (x < min || x > max)
    throw bad(option,
              "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + v);
  return x;
}

double ArgCursor::number_value(double min, double max) {
  const std::string option = arg();
  const std::string v = value();
  const double x = parse_number_option(option, v);
  if (x < min || x > max)
    throw bad(option, "must be in [" + shortest(min) + ", " + shortest(max) + "], got " + v);
  return x;
}

std::vector<std::string> ArgCursor::list_value() {
  const std::string option = arg();
  const std::string v = value();
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= v.size()) {
    const std::size_t comma = std::min(v.find(',', start), v.size());
    if (comma == start) throw bad(option, "empty item in '" + v + "'");
    out.push_back(v.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

void ArgCursor::positional(std::string& slot) {
  if (is_option() || !slot.empty()) reject();
  slot = arg();
}

void ArgCursor::reject() const {
  if (is_option()) throw std::invalid_argument("unknown option '" + arg() + "'");
  throw std::invalid_argument("unexpected argument '" + arg() + "'");
}

int parse_arguments(const char* command, void (*usage)(), const std::function<bool()>& parse) {
  try {
    if (!parse()) return 0;
    return -1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot %s: %s\n", command, e.what());
    usage();
    return 2;
  }
}

}  // namespace dockpilot::cli

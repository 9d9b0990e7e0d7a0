#include "daemon/Auth.hpp"

#include <algorithm>
#include <cctype>

namespace dockpilot::server {

static bool constant_time_equal(const std::string& a, const std::string& b) {
  // Length leaks, content does not.
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    unsigned char ca = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    unsigned char cb = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(ca ^ cb);
  }
  return diff == 0;
}

std::optional<Principal> Auth::authenticate_token(const std::string& token) const {
  if (token.empty()) return std::nullopt;
  std::optional<Principal> found;
  for (const auto& t : tokens_) {
    if (constant_time_equal(t.token, token) && !found) found = Principal{t.name, t.role};
  }
  return found;
}

std::optional<Principal> Auth::authenticate_header(const std::string& authorization) const {
  static const std::string scheme = "bearer ";
  if (authorization.size() <= scheme.size()) return std::nullopt;
  for (std::size_t i = 0; i < scheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != scheme[i])
      return std::nullopt;
  }
  std::string token = authorization.substr(scheme.size());
  while (!token.empty() && token.front() == ' ') token.erase(token.begin());
  while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.pop_back();
  return authenticate_token(token);
}

const char* role_name(Role r) {
  switch (r) {
    case Role::Viewer:
      return "viewer";
    case Role::Operator:
      return "operator";
    case Role::None:
      break;
  }
  return "none";
}

std::optional<Role> parse_role(const std::string& s) {
  if (s == "viewer") return Role::Viewer;
  if (s == "operator") return Role::Operator;
  return std::nullopt;
}

}  // namespace dockpilot::server

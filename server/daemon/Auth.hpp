#pragma once

#include <optional>
#include <string>
#include <vector>

#include "daemon/HttpTypes.hpp"

namespace dockpilot::server {

/// One API token from the configuration file.
struct ApiToken {
  std::string name;   ///< who holds it (for logs; never the secret itself)
  std::string token;  ///< the bearer secret
  Role role = Role::Viewer;
};

/// Who made a request.
struct Principal {
  std::string name;
  Role role = Role::None;
};

/// Bearer-token authentication. Tokens come only from the configuration; none are built in.
class Auth {
 public:
  explicit Auth(std::vector<ApiToken> tokens) : tokens_(std::move(tokens)) {}

  /// Principal of a raw token, or nullopt when it is not a configured token. Compares in time
  /// independent of where the strings differ.
  std::optional<Principal> authenticate_token(const std::string& token) const;

  /// Principal of an "Authorization: Bearer <token>" header value (scheme case-insensitive).
  std::optional<Principal> authenticate_header(const std::string& authorization) const;

 private:
  std::vector<ApiToken> tokens_;
};

const char* role_name(Role r);
/// "viewer" / "operator"; nullopt otherwise.
std::optional<Role> parse_role(const std::string& s);

}  // namespace dockpilot::server

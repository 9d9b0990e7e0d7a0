#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "daemon/HttpTypes.hpp"

namespace dockpilot::server {

/// One API token from the configuration file.
struct ApiToken {
  std::string name;  ///< who holds it (for logs and the audit trail; never the secret itself)
  /// The bearer secret as configured: the plain text, or "sha256:" and the 64 hex digits of the
  /// SHA-256 of the plain text (so the file need not hold the secret).
  std::string token;
  Role role = Role::Viewer;
};

/// Who made a request.
struct Principal {
  std::string name;
  Role role = Role::None;
};

using Sha256Digest = std::array<unsigned char, 32>;

/// SHA-256 of `data` (OpenSSL libcrypto).
Sha256Digest sha256(const std::string& data);
/// Lower-case hex of a digest.
std::string to_hex(const Sha256Digest& d);
/// Prefix of a hashed token in the configuration.
inline constexpr const char* kSha256Prefix = "sha256:";
/// The digest a configured token stands for: SHA-256 of a plain token, the decoded hex of a
/// "sha256:<64 hex>" one; nullopt when a "sha256:" token is not 64 hex digits.
std::optional<Sha256Digest> configured_token_digest(const std::string& token);

/// Bearer-token authentication. Tokens come only from the configuration; none are built in.
/// Only the SHA-256 of each token is kept in memory.
class Auth {
 public:
  /// Throws std::invalid_argument for a "sha256:" token that is not 64 hex digits (the
  /// configuration reader refuses those first, naming the setting).
  explicit Auth(const std::vector<ApiToken>& tokens);

  /// Principal of a raw token, or nullopt when it is not a configured token. Compares the
  /// presented token's SHA-256 with every configured digest in constant time (CRYPTO_memcmp, no
  /// early exit): the time depends neither on the token nor on which one matches.
  std::optional<Principal> authenticate_token(const std::string& token) const;

  /// Principal of an "Authorization: Bearer <token>" header value (scheme case-insensitive).
  std::optional<Principal> authenticate_header(const std::string& authorization) const;

 private:
  struct Entry {
    std::string name;
    Role role = Role::None;
    Sha256Digest digest{};
  };
  std::vector<Entry> entries_;
};

const char* role_name(Role r);
/// "viewer" / "operator"; nullopt otherwise.
std::optional<Role> parse_role(const std::string& s);

}  // namespace dockpilot::server

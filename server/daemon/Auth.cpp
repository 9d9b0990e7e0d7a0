#include "daemon/Auth.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <openssl/crypto.h>
#include <openssl/evp.h>

namespace dockpilot::server {

Sha256Digest sha256(const std::string& data) {
  Sha256Digest d{};
  unsigned int n = 0;
  if (EVP_Digest(data.data(), data.size(), d.data(), &n, EVP_sha256(), nullptr) != 1 ||
      n != d.size())
    throw std::runtime_error("SHA-256 (OpenSSL EVP_Digest) failed");
  return d;
}

std::string to_hex(const Sha256Digest& d) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(2 * d.size());
  for (unsigned char b : d) {
    out += digits[b >> 4];
    out += digits[b & 0xf];
  }
  return out;
}

static int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<Sha256Digest> configured_token_digest(const std::string& token) {
  const std::string prefix = kSha256Prefix;
  if (token.compare(0, prefix.size(), prefix) != 0) return sha256(token);
  const std::string hex = token.substr(prefix.size());
  Sha256Digest d{};
  if (hex.size() != 2 * d.size()) return std::nullopt;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const int hi = hex_value(hex[2 * i]), lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    d[i] = static_cast<unsigned char>(hi << 4 | lo);
  }
  return d;
}

Auth::Auth(const std::vector<ApiToken>& tokens) {
  for (const auto& t : tokens) {
    auto d = configured_token_digest(t.token);
    if (!d) throw std::invalid_argument("token " + t.name + ": \"sha256:\" needs 64 hex digits");
    entries_.push_back(Entry{t.name, t.role, *d});
  }
}

std::optional<Principal> Auth::authenticate_token(const std::string& token) const {
  if (token.empty()) return std::nullopt;
  const Sha256Digest presented = sha256(token);
  std::optional<Principal> found;
  for (const auto& e : entries_) {
    const bool same = CRYPTO_memcmp(e.digest.data(), presented.data(), presented.size()) == 0;
    if (same && !found) found = Principal{e.name, e.role};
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

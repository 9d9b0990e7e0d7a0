#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace dockpilot::server {

/// Role of an API token. Order matters: a higher role may do everything a lower one may.
enum class Role { None = 0, Viewer = 1, Operator = 2 };

/// An HTTP request as the router sees it, independent of any network library, so request
/// handling is a plain function Request -> Response that tests call without a socket.
struct Request {
  std::string method;                        ///< "GET", "POST", ...
  std::string target;                        ///< raw request target, path plus query
  std::string path;                          ///< decoded path without the query
  std::map<std::string, std::string> query;  ///< decoded query parameters (last one wins)
  std::string authorization;                 ///< raw Authorization header, may be empty
  std::string content_type;
  std::string if_none_match;  ///< raw If-None-Match header (static files), may be empty
  std::string body;
  std::string remote;  ///< peer address for logs, may be empty

  /// Query parameter or `fallback` when absent.
  std::string query_or(const std::string& key, const std::string& fallback) const;
};

/// The response a handler produces.
struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  ///< extra headers
};

/// Splits a request target into path and query and percent-decodes both. Returns false when the
/// target is not an origin-form path (does not start with '/') or has a bad escape.
bool parse_target(const std::string& target, std::string& path,
                  std::map<std::string, std::string>& query);

/// Percent-decoding ('+' stays '+' in paths, becomes ' ' in queries when `plus_is_space`).
bool percent_decode(const std::string& in, std::string& out, bool plus_is_space);

Response json_response(int status, const nlohmann::json& body);

/// Error body: {"status": 422, "error": "<code>", "message": "...", "pointer": "/a/b"}; the
/// pointer is omitted when empty.
Response error_response(int status, const std::string& code, const std::string& message,
                        const std::string& pointer = "");

/// Thrown by handlers for expected failures; the router turns it into error_response().
struct ApiError {
  int status;
  std::string code;
  std::string message;
  std::string pointer;
  /// Object whose members are added to the error body (e.g. the latch of a refused run).
  nlohmann::json details = nullptr;
  /// Extra response headers (e.g. Retry-After of a 503).
  std::vector<std::pair<std::string, std::string>> headers = {};
};

/// error_response() of the error plus its details and headers.
Response api_error_response(const ApiError& e);

/// Reason phrase for the status codes the daemon uses.
const char* reason_phrase(int status);

}  // namespace dockpilot::server

#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "daemon/Auth.hpp"
#include "daemon/HttpTypes.hpp"

namespace dockpilot::server {

/// Path parameters captured from a route pattern, e.g. {"id": "sc-1"} for /scenarios/{id}.
using PathParams = std::map<std::string, std::string>;
using Handler = std::function<Response(const Request&, const PathParams&, const Principal&)>;

/// A Handler calling the member function `fn` of `self` (a route class: one named member
/// function per operation, e.g. RunRoutes::start). `self` must outlive the router.
template <class Routes>
Handler bind_handler(Routes* self,
                     Response (Routes::*fn)(const Request&, const PathParams&, const Principal&)) {
  return [self, fn](const Request& req, const PathParams& p, const Principal& who) {
    return (self->*fn)(req, p, who);
  };
}

/// One served route. `required` is the least role that may call it (Role::None: public).
struct Route {
  std::string method;
  std::string pattern;  ///< e.g. "/api/v1/scenarios/{id}"; segments in braces capture
  Role required = Role::Viewer;
  Handler handler;
};

/// Request -> Response, without any socket: route matching (404 / 405), bearer authentication
/// (401 / 403), and turning ApiError and unexpected exceptions into JSON errors.
class Router {
 public:
  explicit Router(const Auth& auth) : auth_(auth) {}

  void add(std::string method, std::string pattern, Role required, Handler handler);

  /// Handler for GET requests that match no route (static files); may be empty.
  void set_fallback(std::function<std::optional<Response>(const Request&)> fallback) {
    fallback_ = std::move(fallback);
  }

  Response handle(const Request& req) const;

  /// (method, pattern) of every route, for the spec-consistency test.
  std::vector<std::pair<std::string, std::string>> routes() const;

  /// Routes that are not plain request/response (the WebSocket upgrade) but belong to the API.
  void add_listed(std::string method, std::string pattern, Role required);

 private:
  static bool match(const std::string& pattern, const std::string& raw_path, PathParams& params);

  const Auth& auth_;
  std::vector<Route> routes_;
  std::function<std::optional<Response>(const Request&)> fallback_;
};

}  // namespace dockpilot::server

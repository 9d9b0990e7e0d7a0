#include "daemon/Router.hpp"

#include <algorithm>
#include <optional>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "daemon/JsonUtil.hpp"
#include "daemon/Utf8.hpp"
#include "io/Utf8.hpp"

namespace dockpilot::server {

void Router::add(std::string method, std::string pattern, Role required, Handler handler) {
  routes_.push_back(Route{std::move(method), std::move(pattern), required, std::move(handler)});
}

void Router::add_listed(std::string method, std::string pattern, Role required) {
  routes_.push_back(Route{std::move(method), std::move(pattern), required, nullptr});
}

static std::vector<std::string> split_path(const std::string& p) {
  std::vector<std::string> out;
  std::size_t pos = 1;
  while (pos <= p.size()) {
    auto next = p.find('/', pos);
    out.push_back(p.substr(pos, next == std::string::npos ? std::string::npos : next - pos));
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return out;
}

bool Router::match(const std::string& pattern, const std::string& raw_path, PathParams& params) {
  auto ps = split_path(pattern);
  auto xs = split_path(raw_path);
  if (ps.size() != xs.size()) return false;
  PathParams captured;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto& p = ps[i];
    // Segments are decoded one by one, after splitting: an id "a/b" arrives as a%2Fb.
    std::string x;
    if (!percent_decode(xs[i], x, false)) return false;
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      if (x.empty()) return false;
      captured[p.substr(1, p.size() - 2)] = std::move(x);
    } else if (p != x) {
      return false;
    }
  }
  params = std::move(captured);
  return true;
}

/// The first part of the request that is not UTF-8, or empty.
static std::string non_utf8_part(const Request& req) {
  if (!io::is_valid_utf8(req.path)) return "the path";
  for (const auto& [k, v] : req.query) {
    if (!io::is_valid_utf8(k)) return "a query parameter name";
    if (!io::is_valid_utf8(v)) return "query parameter '" + k + "'";
  }
  return "";
}

Response Router::handle(const Request& req) const {
  if (auto part = non_utf8_part(req); !part.empty())
    return error_response(400, "invalid_utf8", part + " is not UTF-8 after percent-decoding");
  // Routing works on the raw path (segments decoded after splitting); requests built without a
  // target (tests) route on the decoded path.
  const std::string raw_path =
      req.target.empty() ? req.path : req.target.substr(0, req.target.find('?'));
  // The methods served at this path, for a 405's (and OPTIONS') Allow header.
  std::vector<std::string> allowed;
  auto allow = [&allowed](const std::string& m) {
    if (std::find(allowed.begin(), allowed.end(), m) == allowed.end()) allowed.push_back(m);
  };
  for (const auto& r : routes_) {
    PathParams params;
    if (!match(r.pattern, raw_path, params)) continue;
    // HEAD is GET without the body (the session drops it), as RFC 9110 asks of every GET.
    const bool head_of_get = req.method == "HEAD" && r.method == "GET";
    if (r.method != req.method && !head_of_get) {
      allow(r.method);
      if (r.method == "GET") allow("HEAD");
      continue;
    }
    Principal who;
    if (r.required != Role::None) {
      if (req.authorization.empty()) {
        auto res = error_response(401, "unauthorized", "missing bearer token");
        res.headers.emplace_back("WWW-Authenticate", "Bearer");
        return res;
      }
      auto p = auth_.authenticate_header(req.authorization);
      if (!p) {
        auto res = error_response(401, "unauthorized", "invalid bearer token");
        res.headers.emplace_back("WWW-Authenticate", "Bearer error=\"invalid_token\"");
        return res;
      }
      if (static_cast<int>(p->role) < static_cast<int>(r.required)) {
        return error_response(403, "forbidden",
                              std::string("this needs the ") + role_name(r.required) +
                                  " role; the token has " + role_name(p->role));
      }
      who = *p;
    }
    if (!r.handler) {
      return error_response(400, "upgrade_required", "this endpoint needs a WebSocket upgrade");
    }
    try {
      return r.handler(req, params, who);
    } catch (const ApiError& e) {
      return api_error_response(e);
    } catch (const ValidationError& e) {
      // Invalid input a handler's reader refused: mapped to HTTP here, at the edge.
      return api_error_response(api_error_of(e));
    } catch (const std::exception& e) {
      spdlog::error("handler {} {} failed: {}", log_safe(req.method), log_safe(req.path),
                    log_safe(e.what()));
      return error_response(500, "internal", "internal error");
    } catch (...) {
      spdlog::error("handler {} {} failed with a non-standard exception", log_safe(req.method),
                    log_safe(req.path));
      return error_response(500, "internal", "internal error");
    }
  }
  if (allowed.empty() && fallback_ && req.method != "GET" && req.method != "HEAD") {
    // A file of the HMI exists at this path: known, but only for GET and HEAD.
    Request get = req;
    get.method = "GET";
    get.if_none_match.clear();
    if (auto r = fallback_(get); r && r->status < 400) allowed = {"GET", "HEAD"};
  }
  if (!allowed.empty()) {
    // One fixed order, whatever the order the routes were added in.
    static const std::vector<std::string> kOrder{"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE"};
    auto rank = [](const std::string& m) {
      return std::find(kOrder.begin(), kOrder.end(), m) - kOrder.begin();
    };
    std::stable_sort(allowed.begin(), allowed.end(),
                     [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    std::string list;
    for (const auto& m : allowed) list += (list.empty() ? "" : ", ") + m;
    if (req.method == "OPTIONS") {
      Response res;
      res.status = 204;
      res.headers.emplace_back("Allow", list + ", OPTIONS");
      return res;
    }
    auto res = error_response(405, "method_not_allowed",
                              req.method + " is not served at " + req.path + "; allowed: " + list);
    res.headers.emplace_back("Allow", list);
    return res;
  }
  if (fallback_ && (req.method == "GET" || req.method == "HEAD")) {
    if (auto r = fallback_(req)) return *r;
  }
  return error_response(404, "not_found", "no such resource: " + req.path);
}

std::vector<std::pair<std::string, std::string>> Router::routes() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& r : routes_) out.emplace_back(r.method, r.pattern);
  return out;
}

}  // namespace dockpilot::server

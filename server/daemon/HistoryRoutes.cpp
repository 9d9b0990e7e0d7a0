// What happened: the event log and the audit trail.
#include "daemon/HistoryRoutes.hpp"

#include <regex>

#include "daemon/App.hpp"

namespace dockpilot::server {

using nlohmann::json;

static int limit_param(const Request& req, int fallback, int max) {
  std::string s = req.query_or("limit", "");
  if (s.empty()) return fallback;
  try {
    std::size_t used = 0;
    int v = std::stoi(s, &used);
    if (used != s.size() || v < 1 || v > max) throw std::invalid_argument("range");
    return v;
  } catch (const std::exception&) {
    throw ApiError{422, "invalid", "must be an integer in [1, " + std::to_string(max) + "]",
                   "/query/limit"};
  }
}

// ?since= of GET /api/v1/audit: a UTC time YYYY-MM-DDTHH:MM:SS[.f]Z, returned in the store's
// form (milliseconds), so that comparing the text compares the times; "" when absent.
static std::string audit_since_param(const Request& req) {
  const std::string s = req.query_or("since", "");
  if (s.empty()) return s;
  static const std::regex re(
      "^([0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2})(\\.([0-9]{1,3}))?Z$");
  std::smatch m;
  if (!std::regex_match(s, m, re))
    throw ApiError{422, "invalid",
                   "must be a UTC time such as 2026-12-18T10:00:00Z or "
                   "2026-12-18T10:00:00.250Z",
                   "/query/since"};
  std::string ms = m[3].str();
  ms.resize(3, '0');
  return m[1].str() + "." + ms + "Z";
}

void HistoryRoutes::add_to(Router& router) {
  router.add("GET", "/api/v1/events", Role::Viewer, bind_handler(this, &HistoryRoutes::events));
  // The audit trail (migrations/0007_audit.sql): operators only, newest first.
  router.add("GET", "/api/v1/audit", Role::Operator, bind_handler(this, &HistoryRoutes::audit));
}

Response HistoryRoutes::events(const Request& req, const PathParams&, const Principal&) {
  json out = json::array();
  for (const auto& e : app_.store().list_events(limit_param(req, 100, 1000)))
    out.push_back({{"id", e.id},
                   {"at", e.at},
                   {"run_id", e.run_id.empty() ? json(nullptr) : json(e.run_id)},
                   {"kind", e.kind},
                   {"message", e.message}});
  return json_response(200, {{"events", out}});
}

Response HistoryRoutes::audit(const Request& req, const PathParams&, const Principal&) {
  const std::string since = audit_since_param(req);
  json out = json::array();
  for (const auto& a : app_.store().list_audit(limit_param(req, 100, 1000), since))
    out.push_back({{"id", a.id},
                   {"at", a.at},
                   {"actor", a.actor},
                   {"role", a.role},
                   {"action", a.action},
                   {"target", a.target.empty() ? json(nullptr) : json(a.target)},
                   {"detail", a.detail},
                   {"remote", a.remote.empty() ? json(nullptr) : json(a.remote)}});
  return json_response(200, {{"entries", out}});
}

}  // namespace dockpilot::server

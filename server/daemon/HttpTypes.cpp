#include "daemon/HttpTypes.hpp"
#include "daemon/Utf8.hpp"

#include <nlohmann/json.hpp>

namespace dockpilot::server {

std::string Request::query_or(const std::string& key, const std::string& fallback) const {
  auto it = query.find(key);
  return it == query.end() ? fallback : it->second;
}

static int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool percent_decode(const std::string& in, std::string& out, bool plus_is_space) {
  out.clear();
  out.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      int hi = hex_value(in[i + 1]);
      int lo = hex_value(in[i + 2]);
      if (hi < 0 || lo < 0) return false;
      out.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  return true;
}

bool parse_target(const std::string& target, std::string& path,
                  std::map<std::string, std::string>& query) {
  if (target.empty() || target[0] != '/') return false;
  auto q = target.find('?');
  if (!percent_decode(target.substr(0, q), path, false)) return false;
  query.clear();
  if (q == std::string::npos) return true;
  std::string rest = target.substr(q + 1);
  std::size_t pos = 0;
  while (pos <= rest.size()) {
    auto amp = rest.find('&', pos);
    std::string pair = rest.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
    if (!pair.empty()) {
      auto eq = pair.find('=');
      std::string k, v;
      if (!percent_decode(pair.substr(0, eq), k, true)) return false;
      if (eq != std::string::npos && !percent_decode(pair.substr(eq + 1), v, true)) return false;
      query[k] = v;
    }
    if (amp == std::string::npos) break;
    pos = amp + 1;
  }
  return true;
}

Response json_response(int status, const nlohmann::json& body) {
  Response r;
  r.status = status;
  r.body = dump_json(body);
  return r;
}

Response error_response(int status, const std::string& code, const std::string& message,
                        const std::string& pointer) {
  nlohmann::json j{{"status", status}, {"error", code}, {"message", message}};
  if (!pointer.empty()) j["pointer"] = pointer;
  return json_response(status, j);
}

Response api_error_response(const ApiError& e) {
  if (!e.details.is_object() && e.headers.empty())
    return error_response(e.status, e.code, e.message, e.pointer);
  nlohmann::json j{{"status", e.status}, {"error", e.code}, {"message", e.message}};
  if (!e.pointer.empty()) j["pointer"] = e.pointer;
  if (e.details.is_object())
    for (const auto& [k, v] : e.details.items())
      if (!j.contains(k)) j[k] = v;  // the standard members are never overwritten
  Response r = json_response(e.status, j);
  r.headers.insert(r.headers.end(), e.headers.begin(), e.headers.end());
  return r;
}

const char* reason_phrase(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 201:
      return "Created";
    case 202:
      return "Accepted";
    case 204:
      return "No Content";
    case 304:
      return "Not Modified";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 409:
      return "Conflict";
    case 413:
      return "Payload Too Large";
    case 415:
      return "Unsupported Media Type";
    case 422:
      return "Unprocessable Entity";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    default:
      return "";
  }
}

}  // namespace dockpilot::server

#include "daemon/ServerContext.hpp"

#include <vector>

namespace dockpilot::server {

std::string redact_target(const std::string& target) {
  auto q = target.find('?');
  if (q == std::string::npos) return target;
  std::string out = target.substr(0, q + 1);
  std::string rest = target.substr(q + 1);
  std::size_t pos = 0;
  bool first = true;
  while (pos <= rest.size()) {
    auto amp = rest.find('&', pos);
    std::string pair = rest.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
    if (!first) out += '&';
    first = false;
    if (pair.rfind("token=", 0) == 0)
      out += "token=***";
    else
      out += pair;
    if (amp == std::string::npos) break;
    pos = amp + 1;
  }
  return out;
}

static std::vector<std::string> split_protocols(const std::string& header) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos <= header.size()) {
    auto comma = header.find(',', pos);
    std::string p =
        header.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    while (!p.empty() && (p.front() == ' ' || p.front() == '\t')) p.erase(p.begin());
    while (!p.empty() && (p.back() == ' ' || p.back() == '\t')) p.pop_back();
    if (!p.empty()) out.push_back(p);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

std::string token_from_subprotocols(const std::string& header) {
  for (const auto& p : split_protocols(header))
    if (p.rfind("bearer.", 0) == 0) return p.substr(7);
  return "";
}

bool offers_subprotocol(const std::string& header, const std::string& name) {
  for (const auto& p : split_protocols(header))
    if (p == name) return true;
  return false;
}

}  // namespace dockpilot::server

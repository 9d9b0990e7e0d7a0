#include "daemon/IdGenerator.hpp"

#include <cstdio>

namespace dockpilot::server {

std::string IdGenerator::next(const std::string& prefix) {
  std::lock_guard lock(mutex_);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng_()));
  return prefix + buf;
}

}  // namespace dockpilot::server

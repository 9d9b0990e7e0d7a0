#pragma once

#include <cstdint>
#include <mutex>
#include <random>
#include <string>

namespace dockpilot::server {

/// Random resource ids ("sc-", "pl-", "run-" + 16 hex digits), safe from any thread. Random,
/// not counted: ids of a store that survived a restart never come back.
class IdGenerator {
 public:
  IdGenerator() : rng_(std::random_device{}()) {}

  std::string next(const std::string& prefix);

 private:
  std::mutex mutex_;
  std::mt19937_64 rng_;
};

}  // namespace dockpilot::server

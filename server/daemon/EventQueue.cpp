#include "daemon/EventQueue.hpp"

#include <mutex>

namespace dockpilot::server {

void EventQueue::push(nlohmann::json event) {
  std::lock_guard lock(mutex_);
  if (events_.size() < kMaxQueued) events_.push_back(std::move(event));
}

std::vector<nlohmann::json> EventQueue::take() {
  std::vector<nlohmann::json> out;
  std::lock_guard lock(mutex_);
  out.swap(events_);
  return out;
}

}  // namespace dockpilot::server

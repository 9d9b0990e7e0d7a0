#include "daemon/TelemetryHub.hpp"

namespace dockpilot::server {

void TelemetryHub::join(const std::shared_ptr<TelemetryClient>& c) {
  std::lock_guard lock(mutex_);
  clients_[c.get()] = c;
}

void TelemetryHub::leave(TelemetryClient* c) {
  std::lock_guard lock(mutex_);
  clients_.erase(c);
}

std::size_t TelemetryHub::size() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

void TelemetryHub::broadcast(const TelemetryItem& item) {
  std::vector<std::weak_ptr<TelemetryClient>> v;
  {
    std::lock_guard lock(mutex_);
    v.reserve(clients_.size());
    for (const auto& [p, w] : clients_) v.push_back(w);
  }
  for (const auto& w : v)
    if (auto c = w.lock()) c->deliver(item);
}

}  // namespace dockpilot::server

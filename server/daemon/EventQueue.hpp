#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "can/PiMutex.hpp"

namespace dockpilot::server {

/// The events waiting for the WebSocket broadcaster (run events of the control thread, API
/// events), bounded so that a stalled broadcaster cannot grow it without end.
class EventQueue {
 public:
  static constexpr std::size_t kMaxQueued = 1000;  ///< further events are dropped

  /// Called on the control thread too: quick, and the lock inherits priority.
  void push(nlohmann::json event);
  /// Every queued event, oldest first; the queue is empty after.
  std::vector<nlohmann::json> take();

 private:
  can::PiMutex mutex_;
  std::vector<nlohmann::json> events_;
};

}  // namespace dockpilot::server

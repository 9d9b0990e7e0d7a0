#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "can/PiMutex.hpp"

namespace dockpilot::server {

/// What latched the emergency stop.
struct EstopLatchState {
  bool latched = false;
  std::string source;  ///< "api", "fault", "bus" or "control_loop"
  std::string reason;
  std::string at;  ///< ISO 8601 UTC
  std::string by;  ///< token name for source "api", else empty
};

/// The latching emergency stop (ISO 13850): once latched, it stays latched until an operator's
/// deliberate reset, whatever happens in between. The first cause is kept: a later fault while
/// latched does not overwrite why the truck was stopped in the first place. Called from the
/// control thread, hence the priority-inheriting mutex and no I/O here (persistence is the
/// caller's).
class EstopLatch {
 public:
  /// Latches with this cause; false (and nothing changes) when already latched.
  bool latch(const EstopLatchState& cause) {
    std::lock_guard lock(mutex_);
    if (state_.latched) return false;
    state_ = cause;
    state_.latched = true;
    ++generation_;
    return true;
  }
  /// The state after start-up (read from the store).
  void restore(const EstopLatchState& s) {
    std::lock_guard lock(mutex_);
    state_ = s;
    ++generation_;
  }
  EstopLatchState state() const {
    std::lock_guard lock(mutex_);
    return state_;
  }
  /// Changes with every latch: a reset checked against one latch does not clear a newer one.
  std::uint64_t generation() const {
    std::lock_guard lock(mutex_);
    return generation_;
  }
  /// Releases the latch if it is still the one of `generation`; false otherwise.
  bool clear(std::uint64_t generation) {
    std::lock_guard lock(mutex_);
    if (!state_.latched || generation != generation_) return false;
    state_ = EstopLatchState{};
    return true;
  }

 private:
  mutable can::PiMutex mutex_;
  EstopLatchState state_;
  std::uint64_t generation_ = 0;
};

}  // namespace dockpilot::server

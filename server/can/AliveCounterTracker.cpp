#include "can/AliveCounterTracker.hpp"

#include <stdexcept>

namespace dockpilot::can {

CounterCheck AliveCounterTracker::observe(std::uint32_t id, std::uint8_t counter) {
  if (counter > 15) throw std::invalid_argument("alive counter must be 0..15");
  auto& t = totals_[id];
  ++t.frames;
  const auto it = last_.find(id);
  if (it == last_.end()) {
    last_.emplace(id, counter);
    return {CounterStatus::First, 0};
  }
  const unsigned step = (counter - it->second + 16u) % 16u;
  it->second = counter;
  if (step == 1) return {CounterStatus::Ok, 0};
  if (step == 0) {
    ++t.repeated;
    return {CounterStatus::Repeated, 0};
  }
  t.lost += step - 1;
  return {CounterStatus::Lost, step - 1};
}

AliveCounterTracker::Totals AliveCounterTracker::totals(std::uint32_t id) const {
  const auto it = totals_.find(id);
  return it == totals_.end() ? Totals{} : it->second;
}

}  // namespace dockpilot::can

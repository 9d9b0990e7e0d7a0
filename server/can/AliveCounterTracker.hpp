#pragma once

#include <cstdint>
#include <map>

namespace dockpilot::can {

/// Verdict on one received alive counter.
enum class CounterStatus {
  First,     ///< first frame of this id (or first after reset()): nothing to compare with
  Ok,        ///< previous + 1 (mod 16)
  Repeated,  ///< same as the previous frame: a stale or frozen transmitter
  Lost,      ///< jumped ahead: `lost` frames went missing (mod 16, so at most 14 are visible)
};

struct CounterCheck {
  CounterStatus status = CounterStatus::First;
  unsigned lost = 0;  ///< frames missing before this one (Lost only)
};

/// Per-identifier continuity check of the 4-bit alive counter: every transmission increments it by
/// one modulo 16. A receiver feeds every frame that passed decode_frame() into observe().
class AliveCounterTracker {
 public:
  struct Totals {
    std::uint64_t frames = 0;
    std::uint64_t lost = 0;      ///< sum of missing frames
    std::uint64_t repeated = 0;  ///< frames that repeated the previous counter
  };

  CounterCheck observe(std::uint32_t id, std::uint8_t counter);

  /// Forget the last counter of every id (e.g. after a deliberate pause).
  void reset() { last_.clear(); }

  Totals totals(std::uint32_t id) const;

 private:
  std::map<std::uint32_t, std::uint8_t> last_;
  std::map<std::uint32_t, Totals> totals_;
};

}  // namespace dockpilot::can

#include "io/SteadyDeadline.hpp"

namespace dockpilot::io {

StopCondition steady_deadline(std::chrono::steady_clock::time_point until) {
  return StopCondition::deadline([until] { return std::chrono::steady_clock::now() >= until; });
}

StopCondition steady_deadline(double budget_s, std::chrono::steady_clock::time_point from) {
  using clock = std::chrono::steady_clock;
  return steady_deadline(
      from + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(budget_s)));
}

}  // namespace dockpilot::io

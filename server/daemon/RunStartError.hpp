#pragma once

#include <string>

namespace dockpilot::server {

/// Why ControlLoop::start_run refused a run. The route edge maps the code to the HTTP error
/// (RunRoutes::start); callers tell refusals apart by `code`, never by the words of `message`.
struct RunStartError {
  enum class Code {
    RunActive,      ///< another run is active (message names it)
    NoManeuvers,    ///< the plan has no maneuver (or its first has no sample)
    TruckNotReady,  ///< no feedback yet, a fault, or the driver has taken over
    AwayFromStart,  ///< a real truck farther from the plan's start than max_start_offset/heading
  };

  Code code;
  std::string message;  ///< for people: the run's end reason and the API error message
};

}  // namespace dockpilot::server

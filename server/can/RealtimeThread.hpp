#pragma once

#include <string>

namespace dockpilot::can {

/// Asks for SCHED_FIFO at `priority` (1..99) for the calling thread: the 100 Hz bus-side threads
/// (the daemon's control loop and CAN reader, the simulated truck) keep their period on a loaded
/// machine, where normal scheduling lets builds or tests delay a period by tens of milliseconds.
/// priority 0 does nothing. Returns "" on success (or 0), else why not (e.g. "Operation not
/// permitted" without CAP_SYS_NICE) - callers log it and carry on with normal scheduling.
std::string set_realtime_priority(int priority);

}  // namespace dockpilot::can

#pragma once

#include <cstddef>
#include <string>

namespace dockpilot::can {

/// Asks for SCHED_FIFO at `priority` (1..99) for the calling thread: the 100 Hz bus-side threads
/// (the daemon's control loop and CAN reader, the simulated truck) keep their period on a loaded
/// machine, where normal scheduling lets builds or tests delay a period by tens of milliseconds.
/// priority 0 does nothing. Returns "" on success (or 0), else why not (e.g. "Operation not
/// permitted" without CAP_SYS_NICE) - callers log it and carry on with normal scheduling.
std::string set_realtime_priority(int priority);

/// For a process whose real-time thread must never wait for the kernel's memory management:
/// locks every page mapped now and later into RAM (mlockall MCL_CURRENT | MCL_FUTURE) and
/// touches `stack_bytes` of the calling thread's stack, so that its period never includes a page
/// fault (which can wait for the process's memory-map lock held by a normally scheduled thread).
/// Returns "" on success, else why not (callers log it and carry on).
std::string lock_memory(std::size_t stack_bytes = 256 * 1024);

}  // namespace dockpilot::can

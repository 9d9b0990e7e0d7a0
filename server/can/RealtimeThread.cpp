#include "can/RealtimeThread.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace dockpilot::can {

std::string set_realtime_priority(int priority) {
  if (priority <= 0) return "";
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0) return "SCHED_FIFO " + std::to_string(priority) + ": " + std::strerror(rc);
  return "";
}

}  // namespace dockpilot::can

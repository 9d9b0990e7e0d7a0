#include "can/RealtimeThread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>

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

namespace {
// Not inlined, so that the stack frame really is this large.
[[gnu::noinline]] void touch_stack(std::size_t bytes) {
  volatile char* frame = static_cast<volatile char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) frame[i] = 0;
}
}  // namespace

std::string lock_memory(std::size_t stack_bytes) {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    return std::string("mlockall: ") + std::strerror(errno);
  touch_stack(stack_bytes);
  return "";
}

}  // namespace dockpilot::can

#pragma once

#include <pthread.h>

namespace dockpilot::can {

/// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for state shared between the 100 Hz
/// SCHED_FIFO threads (the daemon's control loop and CAN reader, the trucksim's bus loop) and
/// threads with normal scheduling (log flushers, the telemetry writer, HTTP handlers).
///
/// With a plain std::mutex a real-time thread that finds the lock held waits until the holder is
/// scheduled again, and on a loaded machine a normal thread that was preempted inside its critical
/// section can wait for a CPU for tens or hundreds of milliseconds (priority inversion): the 100 Hz
/// thread then misses its periods and, in the trucksim, sends no feedback - the daemon's 100 ms
/// feedback timeout stops the run. With inheritance the holder runs at the waiter's priority
/// until it unlocks. Meets Lockable: use it with std::lock_guard / std::unique_lock and
/// std::condition_variable_any.
class PiMutex {
 public:
  PiMutex();
  ~PiMutex();
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;

  void lock();
  bool try_lock();
  void unlock();

  /// The protocol of the underlying pthread mutex (PTHREAD_PRIO_INHERIT unless the platform
  /// refused it, then PTHREAD_PRIO_NONE).
  int protocol() const { return protocol_; }

 private:
  pthread_mutex_t mutex_;
  int protocol_ = PTHREAD_PRIO_NONE;
};

}  // namespace dockpilot::can

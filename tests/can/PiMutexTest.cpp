// PiMutex: the priority inversion it prevents, reproduced on one CPU. A thread with normal
// scheduling (the log flusher, an HTTP handler) holds the lock, a SCHED_FIFO thread (the 100 Hz
// loop) waits for it, and a medium-priority SCHED_FIFO thread (or, on the loaded machine, the
// other real-time work) keeps the CPU busy. With a plain std::mutex the holder cannot run until
// the busy thread is done, so the 100 Hz thread waits as long; with priority inheritance the
// holder runs at the waiter's priority and the waiter gets the lock first. Needs CAP_SYS_NICE
// (skipped without it).
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "Eventually.hpp"
#include "can/PiMutex.hpp"

namespace dockpilot::can {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

void spin_for(Clock::duration d) {
  const auto end = Clock::now() + d;
  while (Clock::now() < end) {
  }
}

/// Starts `f` on CPU 0 with `policy`/`priority`; false when not permitted.
bool start_on_cpu0(pthread_t& t, int policy, int priority, void* (*f)(void*), void* arg) {
  pthread_attr_t a;
  pthread_attr_init(&a);
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(0, &one);
  pthread_attr_setaffinity_np(&a, sizeof one, &one);
  pthread_attr_setinheritsched(&a, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&a, policy);
  sched_param sp{};
  sp.sched_priority = priority;
  pthread_attr_setschedparam(&a, &sp);
  const int rc = pthread_create(&t, &a, f, arg);
  pthread_attr_destroy(&a);
  return rc == 0;
}

/// Low (normal scheduling) holds `m` for 100 ms of its own running; high (FIFO 30) then waits for
/// it; medium (FIFO 10) spins 300 ms on the same CPU. Returns whether high got the lock before
/// medium was done, or nullopt when real-time scheduling is not permitted.
template <class Mutex>
std::optional<bool> high_gets_the_lock_before_medium_is_done() {
  struct Shared {
    Mutex m;
    std::atomic<bool> low_locked{false}, high_waiting{false}, medium_done{false};
    bool high_first = false;
  } s;
  pthread_t low, high, medium;
  auto low_fn = [](void* p) -> void* {
    auto& s = *static_cast<Shared*>(p);
    std::lock_guard lock(s.m);
    s.low_locked = true;
    spin_for(100ms);
    return nullptr;
  };
  auto high_fn = [](void* p) -> void* {
    auto& s = *static_cast<Shared*>(p);
    s.high_waiting = true;
    std::lock_guard lock(s.m);
    s.high_first = !s.medium_done.load();
    return nullptr;
  };
  auto medium_fn = [](void* p) -> void* {
    auto& s = *static_cast<Shared*>(p);
    spin_for(300ms);
    s.medium_done = true;
    return nullptr;
  };
  if (!start_on_cpu0(low, SCHED_OTHER, 0, low_fn, &s)) return std::nullopt;
  // Polled every millisecond: the low thread holds the lock for only 100 ms.
  EXPECT_TRUE(dockpilot::test::eventually([&] { return s.low_locked.load(); }, 5s, 1ms));
  if (!start_on_cpu0(high, SCHED_FIFO, 30, high_fn, &s)) {
    pthread_join(low, nullptr);
    return std::nullopt;
  }
  EXPECT_TRUE(dockpilot::test::eventually([&] { return s.high_waiting.load(); }, 5s, 1ms));
  // Not a wait for something observable: high sets high_waiting just before lock(), and a thread
  // blocked in lock() shows nowhere; 2 ms lets it get there before medium takes the CPU.
  std::this_thread::sleep_for(2ms);
  const bool medium_started = start_on_cpu0(medium, SCHED_FIFO, 10, medium_fn, &s);
  pthread_join(high, nullptr);
  pthread_join(low, nullptr);
  if (medium_started) pthread_join(medium, nullptr);
  if (!medium_started) return std::nullopt;
  return s.high_first;
}

TEST(PiMutex, UsesPriorityInheritanceAndLocksLikeAMutex) {
  PiMutex m;
  EXPECT_EQ(m.protocol(), PTHREAD_PRIO_INHERIT);
  {
    std::unique_lock lock(m);
    std::thread other([&] { EXPECT_FALSE(m.try_lock()); });
    other.join();
  }
  EXPECT_TRUE(m.try_lock());
  m.unlock();
}

TEST(PiMutex, ARealTimeWaiterIsNotHeldUpByABusyThreadOfLowerPriority) {
  const auto plain = high_gets_the_lock_before_medium_is_done<std::mutex>();
  if (!plain) GTEST_SKIP() << "SCHED_FIFO not permitted here (needs CAP_SYS_NICE)";
  const auto pi = high_gets_the_lock_before_medium_is_done<PiMutex>();
  ASSERT_TRUE(pi.has_value());
  std::cout << "[figures] priority inversion on one CPU: std::mutex waiter first: " << *plain
            << ", PiMutex waiter first: " << *pi << "\n";
  EXPECT_FALSE(*plain) << "the inversion PiMutex exists for did not happen with std::mutex";
  EXPECT_TRUE(*pi);
}

}  // namespace
}  // namespace dockpilot::can

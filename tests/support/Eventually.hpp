#pragma once
// The one way the tests wait for something another thread or process does (issue 16 item 8):
// poll a predicate until it holds or a timeout passes, instead of a fixed sleep (too short on a
// loaded machine, too long everywhere else) or a loop of its own in each test file.
//
//   ASSERT_TRUE(eventually([&] { return truck.read(now()).ready; }, 2s));
//   EXPECT_TRUE(eventually_that("the truck reverses", [&] { return speed() < -0.3; }, 10s));
//   json r = eventually_value([&] { return get_run(id); },
//                             [](const json& r) { return r["status"] != "active"; }, 20s);
//
// A sleep that is itself the duration under test ("nothing happens for 300 ms", "it stands for
// 3 s") is no wait for a condition and stays a sleep, with a comment saying so.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <utility>

namespace dockpilot::test {

/// The default poll interval: short against the timeouts, long enough not to load the machine.
inline constexpr std::chrono::milliseconds kPollInterval{10};

/// Calls `pred` every `interval` until it returns true or `timeout` has passed; returns its last
/// result (it is always called once more at the deadline, so a condition that holds by then is
/// seen).
template <class Pred>
bool eventually(Pred&& pred, std::chrono::milliseconds timeout,
                std::chrono::milliseconds interval = kPollInterval) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(interval);
  }
  return static_cast<bool>(pred());
}

/// eventually() for gtest: the failure names what was awaited and for how long, e.g.
/// "not within 2000 ms: the truck is ready".
template <class Pred>
::testing::AssertionResult eventually_that(const char* what, Pred&& pred,
                                           std::chrono::milliseconds timeout,
                                           std::chrono::milliseconds interval = kPollInterval) {
  if (eventually(std::forward<Pred>(pred), timeout, interval)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not within " << timeout.count() << " ms: " << what;
}

/// Fetches a value every `interval` until done(value) or `timeout`; returns the last value
/// fetched (for the caller's assertion and its message).
template <class Fetch, class Done>
auto eventually_value(Fetch&& fetch, Done&& done, std::chrono::milliseconds timeout,
                      std::chrono::milliseconds interval = kPollInterval) {
  auto value = fetch();
  eventually(
      [&] {
        if (done(value)) return true;
        value = fetch();
        return static_cast<bool>(done(value));
      },
      timeout, interval);
  return value;
}

}  // namespace dockpilot::test

#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace dockpilot::server {

/// Cumulative histogram with fixed upper bounds (Prometheus semantics), lock-free to observe.
class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double v);
  /// Appends the _bucket/_sum/_count lines of `name` (with optional extra labels).
  void render(std::string& out, const std::string& name, const std::string& help) const;
  std::uint64_t count() const { return count_.load(); }

 private:
  std::vector<double> bounds_;
  std::vector<std::atomic<std::uint64_t>> buckets_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_micro_{0};  // sum in millionths, for an atomic add
};

/// The daemon's Prometheus metrics. Counters are atomics so every thread (HTTP, planner,
/// control loop) records without locks.
struct Metrics {
  Metrics();

  // HTTP
  std::array<std::atomic<std::uint64_t>, 6> http_by_class{};  ///< index status / 100 (0: other)
  Histogram http_seconds;

  // Planning
  std::atomic<std::uint64_t> plans_submitted{0}, plans_succeeded{0}, plans_failed{0},
      plans_cancelled{0};
  std::atomic<int> plans_running{0}, plans_queued{0};
  Histogram plan_seconds;

  // Control loop
  std::atomic<std::uint64_t> control_ticks{0}, control_deadline_misses{0};
  /// The misses split by what took the time: the thread woke up late (it was not given a CPU:
  /// the scheduler or the machine; its SCHED_FIFO priority is above every thread that serves the
  /// API) or the period's own work ran long (which includes waiting for a lock another thread
  /// holds). Each miss is counted in exactly one of them.
  std::atomic<std::uint64_t> control_misses_late_wakeup{0}, control_misses_overrun{0};
  /// Largest wake-up lateness of a period [ns] (start vs. its scheduled time).
  std::atomic<std::uint64_t> control_max_wakeup_late_ns{0};
  /// Periods whose tick threw (the truck was stopped by the last-resort guard).
  std::atomic<std::uint64_t> control_internal_errors{0};
  /// Unexpected exceptions caught by the last-resort guard of the other daemon threads.
  std::atomic<std::uint64_t> thread_internal_errors{0};
  Histogram control_period_seconds;  ///< measured start-to-start period
  std::atomic<std::uint64_t> control_max_period_ns{0};
  std::atomic<std::uint64_t> runs_started{0}, runs_finished{0};

  // Telemetry
  std::atomic<int> ws_clients{0};
  /// Requests refused at a configured bound (issue 14 item 4): connections, WebSocket clients,
  /// plans (queue full), dynamic-object pushes over the maximum.
  std::atomic<std::uint64_t> refused_connections{0}, refused_ws_clients{0}, refused_plans{0},
      refused_objects{0};
  std::atomic<std::uint64_t> ws_messages_sent{0}, ws_messages_dropped{0};

  // Security (issue 14 item 8)
  std::atomic<std::uint64_t> audit_failures{0};  ///< audit rows the store refused (logged)
  /// Connections refused before any request was routed: a failed TLS handshake, or plain HTTP
  /// to a TLS listener.
  std::atomic<std::uint64_t> tls_handshake_failures{0}, tls_plain_refused{0};

  /// Extra gauges rendered by whoever owns the value (e.g. store writer counters).
  std::vector<std::function<void(std::string&)>> extra;

  std::string render() const;
};

}  // namespace dockpilot::server

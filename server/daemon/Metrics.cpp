#include "daemon/Metrics.hpp"

#include <cstdio>

namespace dockpilot::server {

Histogram::Histogram(std::vector<double> bounds)
    : bounds_(std::move(bounds)), buckets_(bounds_.size()) {}

void Histogram::observe(double v) {
  for (std::size_t i = 0; i < bounds_.size(); ++i) {
    if (v <= bounds_[i]) {
      buckets_[i].fetch_add(1, std::memory_order_relaxed);
      break;
    }
  }
  count_.fetch_add(1, std::memory_order_relaxed);
  sum_micro_.fetch_add(static_cast<std::uint64_t>(v > 0 ? v * 1e6 : 0), std::memory_order_relaxed);
}

static std::string fmt_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void Histogram::render(std::string& out, const std::string& name, const std::string& help) const {
  out += "# HELP " + name + " " + help + "\n# TYPE " + name + " histogram\n";
  std::uint64_t cum = 0;
  for (std::size_t i = 0; i < bounds_.size(); ++i) {
    cum += buckets_[i].load(std::memory_order_relaxed);
    out += name + "_bucket{le=\"" + fmt_double(bounds_[i]) + "\"} " + std::to_string(cum) + "\n";
  }
  out += name + "_bucket{le=\"+Inf\"} " + std::to_string(count_.load()) + "\n";
  out += name + "_sum " + fmt_double(static_cast<double>(sum_micro_.load()) * 1e-6) + "\n";
  out += name + "_count " + std::to_string(count_.load()) + "\n";
}

Metrics::Metrics()
    : http_seconds({0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0}),
      plan_seconds({0.001, 0.005, 0.01, 0.05, 0.1, 0.5, 1, 2, 5, 10, 30, 60}),
      control_period_seconds({0.0095, 0.0099, 0.0101, 0.0105, 0.011, 0.0125, 0.015, 0.02, 0.05}) {}

static void counter(std::string& out, const std::string& name, const std::string& help,
                    std::uint64_t v, const char* type = "counter") {
  out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + type + "\n" + name + " " +
         std::to_string(v) + "\n";
}

std::string Metrics::render() const {
  std::string out;
  out +=
      "# HELP dockpilot_http_requests_total HTTP requests served, by status class\n"
      "# TYPE dockpilot_http_requests_total counter\n";
  static const char* classes[] = {"other", "1xx", "2xx", "3xx", "4xx", "5xx"};
  for (int i = 0; i < 6; ++i)
    out += std::string("dockpilot_http_requests_total{code=\"") + classes[i] + "\"} " +
           std::to_string(http_by_class[i].load()) + "\n";
  http_seconds.render(out, "dockpilot_http_request_duration_seconds", "time to handle a request");

  out +=
      "# HELP dockpilot_plans_total planning jobs by outcome\n# TYPE dockpilot_plans_total "
      "counter\n";
  out += "dockpilot_plans_total{outcome=\"submitted\"} " + std::to_string(plans_submitted.load()) +
         "\n";
  out += "dockpilot_plans_total{outcome=\"succeeded\"} " + std::to_string(plans_succeeded.load()) +
         "\n";
  out += "dockpilot_plans_total{outcome=\"failed\"} " + std::to_string(plans_failed.load()) + "\n";
  out += "dockpilot_plans_total{outcome=\"cancelled\"} " + std::to_string(plans_cancelled.load()) +
         "\n";
  counter(out, "dockpilot_plans_running", "planning jobs running now", plans_running.load(),
          "gauge");
  counter(out, "dockpilot_plans_queued", "planning jobs waiting for a planner thread",
          plans_queued.load(), "gauge");
  plan_seconds.render(out, "dockpilot_plan_duration_seconds", "wall time of a planning job");

  counter(out, "dockpilot_control_ticks_total", "control-loop periods executed",
          control_ticks.load());
  counter(out, "dockpilot_control_deadline_misses_total",
          "control-loop periods whose work ended after the next period started",
          control_deadline_misses.load());
  out +=
      "# HELP dockpilot_control_deadline_misses_by_cause_total deadline misses by what took the "
      "time: late_wakeup (the thread got no CPU in time), overrun (the period's work, lock waits "
      "included, ran long)\n# TYPE dockpilot_control_deadline_misses_by_cause_total counter\n";
  out += "dockpilot_control_deadline_misses_by_cause_total{cause=\"late_wakeup\"} " +
         std::to_string(control_misses_late_wakeup.load()) + "\n";
  out += "dockpilot_control_deadline_misses_by_cause_total{cause=\"overrun\"} " +
         std::to_string(control_misses_overrun.load()) + "\n";
  out +=
      "# HELP dockpilot_control_wakeup_late_max_seconds largest lateness of a control period's "
      "start against its schedule\n# TYPE dockpilot_control_wakeup_late_max_seconds gauge\n"
      "dockpilot_control_wakeup_late_max_seconds " +
      fmt_double(static_cast<double>(control_max_wakeup_late_ns.load()) * 1e-9) + "\n";
  counter(out, "dockpilot_control_internal_errors_total",
          "control-loop periods that threw and stopped the truck (last-resort guard)",
          control_internal_errors.load());
  counter(out, "dockpilot_thread_internal_errors_total",
          "unexpected exceptions caught by the last-resort guard of io, planner, replanner and "
          "writer threads",
          thread_internal_errors.load());
  control_period_seconds.render(out, "dockpilot_control_period_seconds",
                                "measured control-loop period (start to start)");
  out +=
      "# HELP dockpilot_control_period_max_seconds largest control-loop period seen\n"
      "# TYPE dockpilot_control_period_max_seconds gauge\ndockpilot_control_period_max_seconds " +
      fmt_double(static_cast<double>(control_max_period_ns.load()) * 1e-9) + "\n";
  counter(out, "dockpilot_runs_started_total", "runs started", runs_started.load());
  counter(out, "dockpilot_runs_finished_total", "runs ended (any outcome)", runs_finished.load());

  counter(out, "dockpilot_ws_clients", "connected telemetry WebSocket clients",
          static_cast<std::uint64_t>(ws_clients.load()), "gauge");
  counter(out, "dockpilot_ws_messages_sent_total", "WebSocket messages written",
          ws_messages_sent.load());
  counter(out, "dockpilot_telemetry_dropped_total",
          "telemetry WebSocket messages dropped because a client's queue was full",
          ws_messages_dropped.load());
  out +=
      "# HELP dockpilot_refused_total requests refused at a configured bound\n"
      "# TYPE dockpilot_refused_total counter\n";
  const std::pair<const char*, std::uint64_t> refused[] = {
      {"connection", refused_connections.load()},
      {"ws_client", refused_ws_clients.load()},
      {"plan", refused_plans.load()},
      {"dynamic_objects", refused_objects.load()}};
  for (const auto& [what, n] : refused)
    out +=
        std::string("dockpilot_refused_total{what=\"") + what + "\"} " + std::to_string(n) + "\n";
  counter(out, "dockpilot_audit_failures_total",
          "audit rows that could not be stored (each logged as an error with the whole row)",
          audit_failures.load());
  counter(out, "dockpilot_tls_handshake_failures_total", "TLS handshakes that failed",
          tls_handshake_failures.load());
  counter(out, "dockpilot_tls_plain_refused_total",
          "plain HTTP connections to the TLS listener, answered 400 and closed",
          tls_plain_refused.load());
  for (const auto& f : extra) f(out);
  return out;
}

}  // namespace dockpilot::server

// /api/v1/emergency-stop: the latching emergency stop and its deliberate reset.
#include "daemon/EmergencyStopRoutes.hpp"

#include <cmath>
#include <cstdio>

#include "daemon/App.hpp"

namespace dockpilot::server {

using nlohmann::json;

void EmergencyStopRoutes::add_to(Router& router) {
  // Any valid token may stop the truck. The stop latches: runs are refused until an operator
  // resets it.
  router.add("POST", "/api/v1/emergency-stop", Role::Viewer,
             bind_handler(this, &EmergencyStopRoutes::stop));
  // The deliberate reset of a latched emergency stop: only with the truck standing and the
  // fault gone. It does not start anything: the operator starts the next run.
  router.add("POST", "/api/v1/emergency-stop/reset", Role::Operator,
             bind_handler(this, &EmergencyStopRoutes::reset));
}

Response EmergencyStopRoutes::stop(const Request& req, const PathParams&, const Principal& who) {
  auto run = app_.control().active_run();
  app_.control().emergency_stop(who.name);  // the truck first, the bookkeeping after
  app_.latch_estop(
      EstopLatchState{true, "api",
                      "emergency stop by " + who.name + (run ? " during run " + *run : ""),
                      Store::now_iso(), who.name},
      true);
  app_.store().add_event(run ? *run : "", "emergency_stop", "by " + who.name);
  app_.audit(who, req, "emergency_stop", run ? *run : "",
             run ? "during run " + *run : "no run active");
  return json_response(202, {{"stopping", true},
                             {"run_id", run ? json(*run) : json(nullptr)},
                             {"emergency_stop", estop_json(app_.latch().state())}});
}

Response EmergencyStopRoutes::reset(const Request& req, const PathParams&, const Principal& who) {
  const std::uint64_t generation = app_.latch().generation();
  const EstopLatchState was = app_.latch().state();
  if (!was.latched) throw ApiError{409, "not_latched", "the emergency stop is not latched", ""};
  const json details{{"emergency_stop", estop_json(was)}};
  if (auto run = app_.control().active_run())
    throw ApiError{409, "run_active", "run " + *run + " is still stopping: reset once it has ended",
                   "", details};
  const TruckState st =
      app_.control().truck_state_after_clearing_faults(std::chrono::milliseconds(500));
  if (!st.ready)
    throw ApiError{409, "truck_not_ready",
                   "no feedback from the truck: its standstill cannot be confirmed", "", details};
  if (!st.fault.empty())
    throw ApiError{409, "fault_present", "the fault is still present: " + st.fault, "", details};
  if (std::abs(st.speed) >= app_.control().standstill_speed()) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "the truck is still moving (%.3f m/s)", st.speed);
    throw ApiError{409, "truck_moving", buf, "", details};
  }
  // Stored first: a reset that is not stored would come back latched after a restart.
  app_.store().reset_estop_latch(who.name, was);
  if (!app_.latch().clear(generation)) {
    app_.store().save_estop_latch(app_.latch().state());  // the newer latch, over the stored reset
    throw ApiError{
        409,
        "latched_again",
        "the emergency stop latched again while resetting: " + app_.latch().state().reason,
        "",
        {{"emergency_stop", estop_json(app_.latch().state())}}};
  }
  app_.queue_event({{"type", "event"}, {"kind", "emergency_stop_reset"}, {"by", who.name}});
  app_.audit(who, req, "emergency_stop_reset", "",
             "latched by " + was.source + " at " + was.at + ": " + was.reason);
  return json_response(200, {{"emergency_stop", estop_json(app_.latch().state())},
                             {"reset_by", who.name},
                             {"was", estop_json(was)}});
}

}  // namespace dockpilot::server

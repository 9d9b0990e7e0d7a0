#include "dockpilot/execution/PlanExecutor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace dockpilot {

PlanExecutor::PlanExecutor(const VehicleParams& vehicle, ExecutionParams params)
    : vehicle_(vehicle), params_(params) {}

ExecutionResult PlanExecutor::run(const Plan& plan, const TrailerAxleState& start,
                                  const StateValidityChecker* guard_checker) const {
  ExecutionResult res;
  if (!plan.solved() || plan.maneuvers.empty()) return res;
  const double dt = params_.plant.dt;
  PlantModel plant(vehicle_, params_.plant, to_truck_axle(start, vehicle_),
                   plan.maneuvers.front().samples.front().steering, 0.0);
  PlanFollower follower(vehicle_, params_, plan);
  const int rec_every = std::max(1, static_cast<int>(std::lround(params_.record_every / dt)));

  long step = 0;
  double arc = 0.0;  // [m] truck arc driven in the current maneuver
  int arc_maneuver = -1;
  auto record = [&](int k, double a, double e, DrivePhase ph) {
    if (step % rec_every != 0) return;
    DrivenSample d;
    d.sample = make_sample(plant.truth(), vehicle_, a, std::tan(plant.steering()) / vehicle_.L2);
    d.sample.t = plant.time();
    d.sample.v = plant.speed();
    d.e_lat = e;
    d.maneuver = k;
    d.phase = ph;
    res.driven.push_back(d);
  };

  std::optional<FootprintGuard> guard;
  if (guard_checker) guard.emplace(vehicle_, *guard_checker);
  const int guard_every = std::max(1, static_cast<int>(std::lround(kGuardPeriod / dt)));
  bool contact_stop = false;
  int stop_gear = 0;
  double stop_steering = 0.0;
  for (;;) {
    FollowerCommand c = follower.step({plant.measured(), plant.steering(), plant.speed()}, dt);
    if (follower.finished() && !contact_stop) break;
    if (guard && !contact_stop && step % guard_every == 0 &&
        c.phase != DrivePhase::SteeringAtStandstill) {
      const FollowerFeedback fb{plant.measured(), plant.steering(), plant.speed()};
      const auto poses = follower.predict(fb, kGuardHorizon, kGuardStep);
      if (auto hit = guard->check_path(fb.measured, poses, kGuardStep)) {
        contact_stop = true;
        stop_gear = plant.speed() > 0.0 ? 1 : -1;
        stop_steering = plant.steering();
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "predicted contact in %.2f s (%.2f m) at truck (%.2f, %.2f) in maneuver %d",
                      hit->time, hit->distance, hit->pose.x, hit->pose.y, c.maneuver + 1);
        res.stop_reason = buf;
      }
    }
    if (contact_stop) {
      if (std::abs(plant.speed()) < 0.01) break;
      c.steering = stop_steering;  // hold the wheels
      c.gear = stop_gear;
      c.accel = -stop_gear * kContactDecel;
      c.phase = DrivePhase::Braking;
    }
    PlantCommand pc;
    pc.steering = c.steering;
    pc.use_accel = true;
    pc.gear = c.gear;
    pc.accel = c.accel;
    const TruckAxleState before = plant.truth();
    plant.step(pc);
    if (c.phase == DrivePhase::SteeringAtStandstill || c.maneuver != arc_maneuver) arc = 0.0;
    arc_maneuver = c.maneuver;
    if (c.phase != DrivePhase::SteeringAtStandstill)
      arc += std::hypot(plant.truth().x - before.x, plant.truth().y - before.y);
    record(c.maneuver, arc, c.e_lat, c.phase);
    ++step;
  }
  res.status = contact_stop ? ExecutionStatus::StoppedForContact : follower.status();
  // Final record and metrics.
  step = 0;
  record(static_cast<int>(plan.maneuvers.size()) - 1, 0.0, follower.lateral_error(),
         DrivePhase::Braking);
  res.metrics = follower.metrics(plant.truth(), plant.time());
  if (contact_stop) res.metrics.success = false;
  return res;
}

}  // namespace dockpilot

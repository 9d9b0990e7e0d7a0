#include "dockpilot/simulation/OnlineParkingSimulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/model/PlantModel.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {
namespace {

// What perception hands the planner at time t: the actual pose, and either the true future or
// a constant-velocity prediction from the velocity seen over the last period.
std::vector<DynamicObstacle> perceive(const std::vector<DynamicObstacle>& truth, double t,
                                      const std::vector<double>& delay,
                                      const OnlineSimulationParams& p) {
  std::vector<DynamicObstacle> out;
  out.reserve(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    // The object's own clock runs `delay` behind (it has waited that long, yielding).
    const DynamicObstacle& o = truth[i];
    const double to = t - delay[i];
    DynamicObstacle seen = o;
    seen.pose = pose_at(o, to);
    seen.prediction.clear();
    if (o.prediction.empty()) {
      out.push_back(std::move(seen));
      continue;
    }
    if (p.perfect_prediction) {
      seen.prediction.push_back({t, seen.pose});
      for (const TimedPose& tp : o.prediction)
        if (tp.t > to + 1e-9) seen.prediction.push_back({tp.t + delay[i], tp.pose});
      if (seen.prediction.size() < 2) seen.prediction.push_back({t + 1.0, seen.pose});
    } else {
      const double h = p.planner_period;
      const Pose2 before = pose_at(o, to - h);
      const double vx = (seen.pose.x - before.x) / h, vy = (seen.pose.y - before.y) / h;
      const double wz = wrap_angle(seen.pose.yaw - before.yaw) / h;
      const int n =
          std::max(1, static_cast<int>(std::ceil(p.prediction_horizon / p.prediction_step)));
      for (int k = 0; k <= n; ++k) {
        const double dt = p.prediction_step * k;
        seen.prediction.push_back(
            {t + dt, {seen.pose.x + vx * dt, seen.pose.y + vy * dt, seen.pose.yaw + wz * dt}});
      }
    }
    out.push_back(std::move(seen));
  }
  return out;
}

}  // namespace

OnlineParkingSimulation::OnlineParkingSimulation(const OnlineSimulationParams& params)
    : params_(params) {
  if (!(params.planner_period > 0.0) || !(params.max_time > 0.0) ||
      !(params.prediction_step > 0.0) || !(params.record_every > 0.0))
    throw std::invalid_argument("OnlineSimulationParams: periods and max_time must be > 0");
}

OnlineSimulationResult OnlineParkingSimulation::run(const Scenario& scene,
                                                    std::uint64_t seed) const {
  OnlineSimulationResult res;
  const VehicleParams& vp = scene.vehicle;
  Scenario static_scene = scene;
  static_scene.dynamic_obstacles.clear();
  const TwoLevelCollisionChecker static_checker(static_scene);
  const ExactCollisionReference reference(scene);  // actual motion = the scenario's timed poses
  OnlineClRrt online(vp, params_.online, make_clrrt_problem(static_scene), static_checker,
                     scene.safety, seed);
  const ExecutionParams& ex = params_.execution;
  const double dt = ex.plant.dt;
  PlantModel plant(vp, ex.plant, to_truck_axle(scene.initial, vp), 0.0, 0.0);

  std::unique_ptr<PlanFollower> follower;
  int maneuver_offset = 0;  // index in online.current() of the follower's maneuver 0
  bool braking = false;
  double decel = 0.0;
  bool held = false;  // stood still under a stop verdict (the follower was paused)
  double mo = 0.0, iae = 0.0, drive_time = 0.0;
  auto absorb = [&](const PlanFollower& f) {
    const ExecutionMetrics m = f.metrics(plant.truth(), plant.time());
    mo = std::max(mo, m.mo_lat_m);
    iae += m.iae_lat;
    if (m.mae_lat_m > 0.0) drive_time += m.iae_lat / m.mae_lat_m;
  };

  const long planner_every = std::max(1L, std::lround(params_.planner_period / dt));
  const long record_every = std::max(1L, std::lround(params_.record_every / dt));
  const long max_steps = std::lround(params_.max_time / dt);
  OnlineAction last_action = OnlineAction::SmoothStop;
  OnlineReason last_reason = OnlineReason::None;
  res.min_zone_clearance = std::numeric_limits<double>::infinity();
  res.outcome = "timeout";

  // Actual motion: each object follows its timed poses on its own clock, which stops while it
  // yields to the truck standing in its way (a road user does not drive into a standing
  // vehicle); a moving truck gets no such courtesy.
  const std::size_t n_obj = scene.dynamic_obstacles.size();
  std::vector<double> delay(n_obj, 0.0);
  auto object_poses = [&](double t) {
    std::vector<Pose2> out;
    for (std::size_t i = 0; i < n_obj; ++i)
      out.push_back(pose_at(scene.dynamic_obstacles[i], t - delay[i]));
    return out;
  };
  auto zone_distance = [&](const TruckAxleState& s, std::size_t i, const Pose2& pose) {
    const DynamicObstacle& o = scene.dynamic_obstacles[i];
    const auto tc = reference.truck_corners(s), rc = reference.trailer_corners(s);
    const std::vector<Point2> tv(tc.begin(), tc.end()), rv(rc.begin(), rc.end());
    const std::vector<Point2> poly = shape_polygon(o.shape, pose);
    const double margin =
        scene.safety.margin(o.type) + (o.prediction.empty() ? scene.safety.unpredicted_extra : 0.0);
    return std::min(ExactCollisionReference::polygon_distance(tv, poly),
                    ExactCollisionReference::polygon_distance(rv, poly)) -
           margin;
  };

  for (long step = 0; step <= max_steps; ++step) {
    const double t = plant.time();
    const bool standing = std::abs(plant.speed()) <= params_.online.standstill_speed;
    if (step % planner_every == 0) {
      OnlineTruckState ts;
      ts.state = plant.measured();
      ts.speed = plant.speed();
      ts.maneuver = follower ? maneuver_offset + follower->maneuver() : -1;
      const OnlineVerdict v =
          online.update(t, ts, perceive(scene.dynamic_obstacles, t, delay, params_));
      ++res.updates;
      if (v.action != last_action || v.reason != last_reason) {
        res.events.push_back(
            {t, v.action, v.reason, plant.truth(), plant.speed(), v.conflict_object});
        if (static_cast<int>(res.snapshots.size()) < params_.max_snapshots) {
          OnlineSnapshot snap;
          snap.t = t;
          snap.action = v.action;
          snap.truck = plant.truth();
          snap.objects = object_poses(t);
          snap.tree = online.tree();
          snap.removed = online.last_removed();
          if (online.current())
            for (const Maneuver& m : online.current()->maneuvers)
              for (const PlanSample& s : m.samples)
                snap.trajectory.push_back({s.x_truck, s.y_truck});
          res.snapshots.push_back(std::move(snap));
        }
        if (v.action == OnlineAction::SmoothStop && v.reason == OnlineReason::PredictedCollision)
          ++res.smooth_stops;
        if (v.action == OnlineAction::EmergencyStop) ++res.emergency_stops;
        if (v.reason == OnlineReason::Resumed) ++res.resumes;
        last_action = v.action;
        last_reason = v.reason;
      }
      switch (v.action) {
        case OnlineAction::Switched:
          if (follower) absorb(*follower);
          if (follower) ++res.switches;
          follower = std::make_unique<PlanFollower>(vp, ex, *v.trajectory);
          maneuver_offset = 0;
          braking = held = false;
          break;
        case OnlineAction::Continue:
          if (braking && held && online.current()) {
            // Resume from standstill: the rest of the trajectory from where the truck stands.
            if (follower) absorb(*follower);
            const auto rest = online.rest_of_current();
            maneuver_offset = rest->first_maneuver;
            follower = std::make_unique<PlanFollower>(vp, ex, rest->plan);
          }
          braking = held = false;
          break;
        case OnlineAction::SmoothStop:
        case OnlineAction::EmergencyStop:
          braking = true;
          decel = v.decel;
          break;
      }
    }

    PlantCommand pc;
    pc.use_accel = true;
    pc.steering = plant.steering();
    const int gear = plant.speed() > 0.0 ? 1 : (plant.speed() < 0.0 ? -1 : 0);
    if (!follower) {
      pc.gear = 0;
    } else if (braking && !standing) {
      // Brake along the trajectory: steering from the follower, deceleration from the verdict.
      const FollowerCommand c =
          follower->step({plant.measured(), plant.steering(), plant.speed()}, dt);
      pc.steering = c.steering;
      pc.gear = gear;
      pc.accel = -static_cast<double>(gear) * decel;
    } else if (braking) {
      held = true;
      pc.gear = 0;
    } else {
      const FollowerCommand c =
          follower->step({plant.measured(), plant.steering(), plant.speed()}, dt);
      if (follower->finished()) {
        absorb(*follower);
        const ExecutionMetrics m = follower->metrics(plant.truth(), plant.time());
        res.parked = follower->status() == ExecutionStatus::Completed;
        res.outcome = res.parked ? "parked" : to_string(follower->status());
        res.metrics = m;
        break;
      }
      pc.steering = c.steering;
      pc.gear = c.gear;
      pc.accel = c.accel;
    }
    plant.step(pc);

    // The exact reference against the objects' actual motion: static environment, and each
    // object's shape within its safety zone of a body (ExactCollisionReference's definition).
    const TruckAxleState& s = plant.truth();
    const double tn = plant.time();
    if (step % 10 == 0 && reference.exact_collides(s)) {
      ++res.static_collision_steps;
      if (res.first_collision_t < 0.0) {
        res.first_collision_t = tn;
        res.first_collision_with = "static environment";
      }
    }
    const bool truck_stands = std::abs(plant.speed()) <= params_.online.standstill_speed;
    bool hit = false;
    for (std::size_t i = 0; i < n_obj; ++i) {
      double d = zone_distance(s, i, pose_at(scene.dynamic_obstacles[i], tn - delay[i]));
      if (truck_stands && d <= params_.yield_gap) {
        // Yield: the object holds where it was a step ago.
        delay[i] += dt;
        ++res.yield_steps;
        d = zone_distance(s, i, pose_at(scene.dynamic_obstacles[i], tn - delay[i]));
      }
      if (d < res.min_zone_clearance) res.min_zone_clearance = d;
      if (d <= 0.0) {
        hit = true;
        if (res.first_collision_t < 0.0 || res.first_collision_with == "static environment") {
          if (res.dynamic_collision_steps == 0) {
            res.first_collision_t = tn;
            res.first_collision_with = scene.dynamic_obstacles[i].id;
          }
        }
      }
    }
    if (hit) ++res.dynamic_collision_steps;
    if (step % record_every == 0) res.trace.push_back({tn, s, plant.speed(), object_poses(tn)});
    if (follower && follower->finished() && follower->status() != ExecutionStatus::Completed) {
      res.outcome = to_string(follower->status());
      break;
    }
  }
  if (!online.current()) res.outcome = "no_trajectory";
  res.duration = plant.time();
  res.metrics.mo_lat_m = mo;
  res.metrics.iae_lat = iae;
  res.metrics.mae_lat_m = drive_time > 0.0 ? iae / drive_time : 0.0;
  res.metrics.duration_s = plant.time();
  const ParkingSuccessCriteria& c = ex.criteria;
  constexpr double deg = 180.0 / 3.14159265358979323846;
  res.metrics.success = res.parked && res.metrics.ef_lat_m < c.ef_lat &&
                        res.metrics.ef_beta_deg < c.ef_beta * deg &&
                        res.metrics.ef_delta_deg < c.ef_delta * deg && mo < c.mo_lat &&
                        res.metrics.mae_lat_m < c.mae_lat;
  res.success = res.metrics.success;
  return res;
}

}  // namespace dockpilot

#pragma once

#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "can/PiMutex.hpp"
#include "daemon/Truck.hpp"
#include "dockpilot/execution/PlanFollower.hpp"
#include "dockpilot/planning/OnlineClRrt.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::server {

/// A moving object as pushed through POST /api/v1/dynamic-objects: pose when the daemon received
/// the push, prediction times [s] after that instant.
struct PushedObject {
  DynamicObstacle object;
  /// [s] after the push the object is forgotten (perception did not confirm it); inf = kept
  /// until the next push replaces the set or it is deleted.
  double expires_s = std::numeric_limits<double>::infinity();
};

/// The daemon's online replanner (thesis 4.3.3, issues 6 and 7): core's OnlineClRrt on its own
/// thread, seeded with the run's plan (OnlineClRrt::adopt) and its static scene, fed the truck's
/// state by the control loop and the moving objects by the API; the control loop reads its
/// verdict every period.
///
/// Threads: the control thread calls publish() and take() every period (a few words under a
/// short mutex; a verdict's follower is moved out, not built there). The API threads call
/// set_objects() (a shared vector swapped in). The tree update, the feasibility checks of the
/// current and stored trajectories, the tree growth and the followers of new trajectories run
/// on the replanner thread only, at `period_s`.
///
/// Clock: the run clock is seconds on the daemon's monotonic clock since the run started (the
/// control loop's run start); OnlineClRrt::update gets it as now_s. A pushed object's pose and
/// prediction are mapped onto it at each update: prediction t = 0 is the instant the daemon
/// received the push (objects pushed before the run started have negative run times).
class OnlineReplanner {
 public:
  struct Params {
    double period_s = 0.1;  ///< [s] between updates (a perception frame) [0.1]
    std::uint64_t seed = 1;
    OnlineClRrtParams online;  ///< speed limits: the daemon's cruise speeds
  };
  struct RunSetup {
    std::uint64_t generation = 0;  ///< set by begin_run
    VehicleParams vehicle;         ///< the run's vehicle
    Scenario scene;                ///< static environment; initial = the plan's start
    Plan plan;                     ///< the run's plan (solved, profiled)
    ExecutionParams execution;     ///< for the followers of new trajectories
  };
  /// The verdict of the latest update.
  struct Verdict {
    std::uint64_t seq = 0;  ///< increases with every update of the run; 0 = none yet
    OnlineAction action = OnlineAction::Continue;
    OnlineReason reason = OnlineReason::None;
    double decel = 0.0;          ///< [m/s^2] magnitude to brake at (stops)
    double stop_distance = 0.0;  ///< [m]
    double conflict_distance = std::numeric_limits<double>::infinity();  ///< [m] travel
    double conflict_time = std::numeric_limits<double>::infinity();      ///< [s] nominal
    std::string conflict_object;
    double now_s = 0.0;  ///< run clock of the update
    SteadyTime at{};     ///< when it was computed
    int objects = 0;     ///< moving objects considered
    double update_ms = 0.0;
    /// Non-empty: the replanner cannot check the run (the scene is refused, an update failed);
    /// the action is then SmoothStop.
    std::string error;
    OnlineStats stats;
    /// Switched, or Continue while the control loop holds the truck after a stop: the follower to
    /// drive from now on (built on the replanner thread), and the index in the replanner's
    /// current trajectory of its maneuver 0.
    std::unique_ptr<PlanFollower> follower;
    int maneuver_offset = 0;
  };

  explicit OnlineReplanner(Params params);
  ~OnlineReplanner();
  OnlineReplanner(const OnlineReplanner&) = delete;
  OnlineReplanner& operator=(const OnlineReplanner&) = delete;

  /// Any thread: the next run (replaces any); returns its generation for publish().
  std::uint64_t begin_run(RunSetup setup);
  /// Any thread: no run any more (the planner is dropped on the replanner thread).
  void end_run();
  /// Any thread: replaces the moving objects (times relative to `received`).
  void set_objects(std::vector<PushedObject> objects, SteadyTime received);
  /// Any thread: drops the object `id` (the others keep their push instant).
  void remove_object(const std::string& id);
  std::size_t object_count() const;

  /// Control thread, every period: the truck's state at run time `now_s` (steady time `at`);
  /// `truck.maneuver` in the index space of the replanner's current trajectory; `held`: the loop
  /// holds the truck after a stop verdict (a Continue then comes with the follower to resume on).
  /// Returns how many objects are pushed (expired ones included).
  std::size_t publish(std::uint64_t generation, const OnlineTruckState& truck, double now_s,
                      SteadyTime at, bool held);
  /// Control thread: moves the latest verdict of `generation` into `out` when it is newer than
  /// `out.seq`; false otherwise.
  bool take(std::uint64_t generation, Verdict& out);

 private:
  void thread_main();
  void thread_loop();
  void fail_run(const std::string& why);

  Params params_;

  // publish() and take() on the SCHED_FIFO control thread, the rest on normally scheduled
  // threads: priority inheritance (can::PiMutex)
  mutable can::PiMutex mutex_;
  std::condition_variable_any wake_;
  bool quit_ = false;
  std::uint64_t generation_ = 0;
  std::unique_ptr<RunSetup> pending_;  // picked up by the thread
  bool run_ended_ = false;
  std::shared_ptr<const std::vector<PushedObject>> objects_;
  SteadyTime objects_received_{};
  struct Published {
    std::uint64_t generation = 0;
    OnlineTruckState truck;
    double now_s = 0.0;
    SteadyTime at{};
    bool held = false;
    bool valid = false;
  } truck_;
  std::uint64_t verdict_generation_ = 0;
  Verdict verdict_;
  std::thread thread_;
};

}  // namespace dockpilot::server

#include "daemon/OnlineReplanner.hpp"

#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "daemon/Utf8.hpp"

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

namespace dockpilot::server {

using clock_type = std::chrono::steady_clock;

namespace {

double seconds(clock_type::duration d) {
  return std::chrono::duration<double>(d).count();
}

// The pushed objects on the run clock: at run time now_s (steady time at) the push received at
// `received` was seconds(at - received) ago.
std::vector<DynamicObstacle> on_run_clock(const std::vector<PushedObject>& pushed,
                                          SteadyTime received, double now_s, SteadyTime at) {
  const double t_push = now_s - seconds(at - received);
  std::vector<DynamicObstacle> out;
  out.reserve(pushed.size());
  for (const PushedObject& p : pushed) {
    if (now_s > t_push + p.expires_s) continue;  // not confirmed in time: forgotten
    DynamicObstacle o = p.object;
    for (TimedPose& tp : o.prediction) tp.t += t_push;
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace

OnlineReplanner::OnlineReplanner(Params params) : params_(std::move(params)) {
  objects_ = std::make_shared<const std::vector<PushedObject>>();
  thread_ = std::thread([this] { thread_main(); });
}

OnlineReplanner::~OnlineReplanner() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::uint64_t OnlineReplanner::begin_run(RunSetup setup) {
  std::uint64_t g;
  {
    std::lock_guard lock(mutex_);
    g = ++generation_;
    setup.generation = g;
    pending_ = std::make_unique<RunSetup>(std::move(setup));
    run_ended_ = false;
    truck_.valid = false;
  }
  wake_.notify_all();
  return g;
}

void OnlineReplanner::end_run() {
  {
    std::lock_guard lock(mutex_);
    ++generation_;
    pending_.reset();
    run_ended_ = true;
    truck_.valid = false;
  }
  wake_.notify_all();
}

void OnlineReplanner::set_objects(std::vector<PushedObject> objects, SteadyTime received) {
  auto shared = std::make_shared<const std::vector<PushedObject>>(std::move(objects));
  std::lock_guard lock(mutex_);
  objects_.swap(shared);
  objects_received_ = received;
  // The old set is released here, outside the control thread.
}

void OnlineReplanner::remove_object(const std::string& id) {
  std::shared_ptr<const std::vector<PushedObject>> now;
  {
    std::lock_guard lock(mutex_);
    now = objects_;
  }
  std::vector<PushedObject> kept;
  for (const PushedObject& o : *now)
    if (o.object.id != id) kept.push_back(o);
  auto shared = std::make_shared<const std::vector<PushedObject>>(std::move(kept));
  std::lock_guard lock(mutex_);
  // Pushes and deletions come from API threads under the App's lock: no push in between.
  objects_.swap(shared);
}

std::size_t OnlineReplanner::object_count() const {
  std::lock_guard lock(mutex_);
  return objects_->size();
}

std::size_t OnlineReplanner::publish(std::uint64_t generation, const OnlineTruckState& truck,
                                     double now_s, SteadyTime at, bool held) {
  std::lock_guard lock(mutex_);
  if (generation == generation_) truck_ = {generation, truck, now_s, at, held, true};
  return objects_->size();
}

bool OnlineReplanner::take(std::uint64_t generation, Verdict& out) {
  std::lock_guard lock(mutex_);
  if (verdict_generation_ != generation || verdict_.seq <= out.seq) return false;
  // Moves the follower out; the rest is a few words (the object id fits the small buffer of
  // typical ids).
  out.seq = verdict_.seq;
  out.action = verdict_.action;
  out.reason = verdict_.reason;
  out.decel = verdict_.decel;
  out.stop_distance = verdict_.stop_distance;
  out.conflict_distance = verdict_.conflict_distance;
  out.conflict_time = verdict_.conflict_time;
  out.conflict_object = verdict_.conflict_object;
  out.now_s = verdict_.now_s;
  out.at = verdict_.at;
  out.objects = verdict_.objects;
  out.update_ms = verdict_.update_ms;
  if (out.error != verdict_.error) out.error = verdict_.error;
  out.stats = verdict_.stats;
  out.follower = std::move(verdict_.follower);
  out.maneuver_offset = verdict_.maneuver_offset;
  return true;
}

void OnlineReplanner::thread_main() {
  // Last resort: an unexpected exception stops the run it was checking (a smooth stop with the
  // reason) and the thread starts over, without the run; it never ends with std::terminate.
  for (;;) {
    try {
      thread_loop();
      return;
    } catch (const std::exception& e) {
      fail_run(std::string("online replanner: internal error: ") + log_safe(e.what()));
    } catch (...) {
      fail_run("online replanner: internal error (non-standard exception)");
    }
  }
}

void OnlineReplanner::fail_run(const std::string& why) {
  spdlog::error("{}", why);
  std::lock_guard lock(mutex_);
  Verdict v;
  v.seq = verdict_.seq + 1;
  v.action = OnlineAction::SmoothStop;
  v.reason = OnlineReason::NoTrajectory;
  v.decel = params_.online.comfort_decel;
  v.error = why;
  v.at = clock_type::now();
  verdict_ = std::move(v);
  verdict_generation_ = generation_;
}

void OnlineReplanner::thread_loop() {
  const auto period = std::chrono::duration_cast<clock_type::duration>(
      std::chrono::duration<double>(params_.period_s));
  // Owned by this thread only. The checker outlives the planner (kept by reference).
  std::unique_ptr<RunSetup> run;
  std::unique_ptr<TwoLevelCollisionChecker> checker;
  std::unique_ptr<OnlineClRrt> planner;
  std::uint64_t seq = 0;
  auto next = clock_type::now();
  for (;;) {
    std::unique_ptr<RunSetup> fresh;
    std::unique_ptr<RunSetup> old_run;
    Published truck;
    std::shared_ptr<const std::vector<PushedObject>> objects;
    SteadyTime received;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, next, [&] { return quit_ || pending_ || run_ended_; });
      if (quit_) break;
      fresh = std::move(pending_);
      if (run_ended_) {
        run_ended_ = false;
        old_run = std::move(run);
      }
      truck = truck_;
      objects = objects_;
      received = objects_received_;
    }
    if (old_run) {
      planner.reset();
      checker.reset();
      old_run.reset();
    }
    if (fresh) {
      planner.reset();
      checker.reset();
      run = std::move(fresh);
      seq = 0;
      try {
        Scenario statics = run->scene;
        statics.dynamic_obstacles.clear();
        run->scene = statics;
        checker = std::make_unique<TwoLevelCollisionChecker>(run->scene);
        planner = std::make_unique<OnlineClRrt>(run->vehicle, params_.online,
                                                make_clrrt_problem(run->scene), *checker,
                                                run->scene.safety, params_.seed);
        planner->adopt(run->plan);
      } catch (const std::exception& e) {
        // Without a replanner the run cannot be checked against moving objects: the verdict
        // says so and the control loop keeps the truck standing.
        spdlog::error("online replanner: {}", e.what());
        planner.reset();
        std::lock_guard lock(mutex_);
        verdict_ = Verdict{};
        verdict_.seq = ++seq;
        verdict_.action = OnlineAction::SmoothStop;
        verdict_.reason = OnlineReason::NoTrajectory;
        verdict_.decel = params_.online.comfort_decel;
        verdict_.error = std::string("the online replanner cannot check this run: ") + e.what();
        verdict_.at = clock_type::now();
        verdict_generation_ = run->generation;
      }
      next = clock_type::now();
    }
    next += period;
    if (clock_type::now() > next) next = clock_type::now();
    if (!run || !planner || !truck.valid || truck.generation != run->generation) continue;

    const auto t0 = clock_type::now();
    const std::vector<DynamicObstacle> objs =
        on_run_clock(*objects, received, truck.now_s, truck.at);
    const auto deadline = t0 + period * 8 / 10;
    Verdict out;
    try {
      OnlineVerdict v = planner->update(
          truck.now_s, truck.truck, objs,
          StopCondition::deadline([deadline] { return clock_type::now() > deadline; }));
      out.action = v.action;
      out.reason = v.reason;
      out.decel = v.decel;
      out.stop_distance = v.stop_distance;
      out.conflict_distance = v.conflict_distance;
      out.conflict_time = v.conflict_time;
      out.conflict_object = v.conflict_object;
      out.stats = v.stats;
      if (v.action == OnlineAction::Switched && v.trajectory) {
        out.follower =
            std::make_unique<PlanFollower>(run->vehicle, run->execution, std::move(*v.trajectory));
        out.maneuver_offset = 0;
      } else if (v.action == OnlineAction::Continue && truck.held) {
        if (auto rest = planner->rest_of_current()) {
          out.follower = std::make_unique<PlanFollower>(run->vehicle, run->execution, rest->plan);
          out.maneuver_offset = rest->first_maneuver;
        }
      }
    } catch (const std::exception& e) {
      // An object core refuses (validated at the API, so not expected): stand still, say why.
      out.action = OnlineAction::SmoothStop;
      out.reason = OnlineReason::NoTrajectory;
      out.decel = params_.online.comfort_decel;
      out.error = std::string("online replanner: ") + e.what();
    }
    out.objects = static_cast<int>(objs.size());
    out.now_s = truck.now_s;
    out.at = clock_type::now();
    out.update_ms = std::chrono::duration<double, std::milli>(out.at - t0).count();
    out.seq = ++seq;
    std::unique_ptr<PlanFollower> unused;
    {
      std::lock_guard lock(mutex_);
      if (generation_ != run->generation) continue;  // the run ended meanwhile
      unused = std::move(verdict_.follower);         // not taken: freed here, not under the lock
      verdict_ = std::move(out);
      verdict_generation_ = run->generation;
    }
  }
}

}  // namespace dockpilot::server

#include "daemon/PlannerPool.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "daemon/Utf8.hpp"
#include "io/SteadyDeadline.hpp"

namespace dockpilot::server {

PlannerPool::PlannerPool(int threads, std::map<std::string, std::shared_ptr<Planner>> planners,
                         Metrics& metrics, Done on_done, std::size_t max_queued)
    : planners_(std::move(planners)),
      metrics_(metrics),
      on_done_(std::move(on_done)),
      max_queued_(max_queued) {
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { worker(); });
}

PlannerPool::~PlannerPool() {
  shutdown();
}

PlannerPool::Reservation::~Reservation() {
  if (!pool_) return;
  std::lock_guard lock(pool_->mutex_);
  --pool_->reserved_;
}

PlannerPool::Reservation PlannerPool::reserve() {
  std::lock_guard lock(mutex_);
  if (stopping_ || (max_queued_ > 0 && queue_.size() + reserved_ >= max_queued_)) return {};
  ++reserved_;
  return Reservation(this);
}

int PlannerPool::retry_after_s() const {
  std::lock_guard lock(mutex_);
  const double threads = std::max<double>(1.0, static_cast<double>(threads_.size()));
  const double s = static_cast<double>(queue_.size() + 1) * mean_plan_s_ / threads;
  return static_cast<int>(std::clamp(std::ceil(s), 1.0, 60.0));
}

std::size_t PlannerPool::jobs_in_memory() const {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

void PlannerPool::submit(std::shared_ptr<PlanJob> job, Reservation slot) {
  {
    std::lock_guard lock(mutex_);
    if (slot.pool_ == this) {
      --reserved_;
      slot.pool_ = nullptr;
    }
    jobs_[job->id] = job;
    queue_.push_back(std::move(job));
  }
  metrics_.plans_submitted.fetch_add(1);
  metrics_.plans_queued.fetch_add(1);
  wake_.notify_one();
}

std::shared_ptr<PlanJob> PlannerPool::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

bool PlannerPool::cancel(const std::string& id) {
  auto job = find(id);
  if (!job) return false;
  auto snap = job->snapshot();
  if (snap.status != "queued" && snap.status != "running") return false;
  job->cancel.store(true);
  return true;
}

void PlannerPool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    for (auto& [id, job] : jobs_) job->cancel.store(true);
  }
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void PlannerPool::worker() {
  for (;;) {
    std::shared_ptr<PlanJob> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping; queued jobs are cancelled below by the drain
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    metrics_.plans_queued.fetch_sub(1);
    // Last resort: run() guards the planner and the store; anything else fails this job only.
    try {
      run(*job);
      // Stored by on_done: the result (plan, tree) lives in SQLite from now on, not here.
      std::lock_guard lock(mutex_);
      jobs_.erase(job->id);
    } catch (...) {
      metrics_.thread_internal_errors.fetch_add(1);
      try {
        std::lock_guard lock(job->mutex);
        job->state.status = "failed";
        job->state.outcome.status = "error";
        job->state.outcome.reason = "internal error in the planner pool";
        spdlog::error("plan {}: internal error in the planner pool", job->id);
      } catch (...) {
      }
    }
  }
}

void PlannerPool::run(PlanJob& job) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  PlanOutcome out;
  std::string status;
  if (job.cancel.load()) {
    out.status = "cancelled";
    out.reason = "cancelled before it started";
    status = "cancelled";
  } else {
    {
      std::lock_guard lock(job.mutex);
      job.state.status = "running";
    }
    metrics_.plans_running.fetch_add(1);
    const StopCondition stop = StopCondition::cancel_flag(job.cancel) ||
                               io::steady_deadline(job.request.budget_s, t0);
    try {
      out = planners_.at(job.request.planner)->plan(job.request, stop);
    } catch (const std::exception& e) {
      out = PlanOutcome{};
      out.status = "error";
      out.reason = std::string("planner failed: ") + e.what();
      spdlog::error("plan {}: {}", job.id, log_safe(out.reason));
    } catch (...) {
      out = PlanOutcome{};
      out.status = "error";
      out.reason = "planner failed with a non-standard exception";
      spdlog::error("plan {}: {}", job.id, out.reason);
    }
    metrics_.plans_running.fetch_sub(1);
    if (job.cancel.load() && !out.solved) {
      status = "cancelled";
    } else {
      status = out.solved ? "succeeded" : "failed";
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  metrics_.plan_seconds.observe(ms / 1000.0);
  {
    std::lock_guard lock(mutex_);
    mean_plan_s_ = 0.8 * mean_plan_s_ + 0.2 * (ms / 1000.0);
  }
  if (status == "succeeded")
    metrics_.plans_succeeded.fetch_add(1);
  else if (status == "cancelled")
    metrics_.plans_cancelled.fetch_add(1);
  else
    metrics_.plans_failed.fetch_add(1);
  {
    std::lock_guard lock(job.mutex);
    job.state.status = status;
    job.state.outcome = std::move(out);
    job.state.elapsed_ms = ms;
  }
  spdlog::info("plan {} {} ({}) in {:.2f} ms", job.id, status, job.snapshot().outcome.status, ms);
  if (on_done_) {
    try {
      on_done_(job);
    } catch (const std::exception& e) {
      spdlog::error("plan {}: storing the result failed: {}", job.id, log_safe(e.what()));
    } catch (...) {
      spdlog::error("plan {}: storing the result failed (non-standard exception)", job.id);
    }
  }
}

}  // namespace dockpilot::server

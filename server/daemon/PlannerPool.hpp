#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/Metrics.hpp"
#include "daemon/Planner.hpp"

namespace dockpilot::server {

/// One planning request in flight. Status moves queued -> running -> succeeded | failed |
/// cancelled; read it through snapshot().
struct PlanJob {
  std::string id;
  PlanRequest request;
  std::atomic<bool> cancel{false};

  struct Snapshot {
    std::string status = "queued";
    PlanOutcome outcome;
    double elapsed_ms = 0.0;
  };
  Snapshot snapshot() const {
    std::lock_guard lock(mutex);
    return state;
  }

  mutable std::mutex mutex;
  Snapshot state;  // guarded by mutex
};

/// Fixed pool of planner threads. Submitting never blocks the caller (an HTTP thread); each job
/// runs under its time budget and can be cancelled while queued or running. At most
/// `max_queued` jobs wait (0: no bound); a job leaves memory once on_done has stored it.
class PlannerPool {
 public:
  using Done = std::function<void(const PlanJob&)>;

  /// A place in the queue, taken before anything is stored, so that a full queue refuses a
  /// request before it leaves a trace. Given back when destroyed unless submit() used it.
  class Reservation {
   public:
    Reservation() = default;
    Reservation(Reservation&& o) noexcept : pool_(o.pool_) { o.pool_ = nullptr; }
    Reservation& operator=(Reservation&&) = delete;
    Reservation(const Reservation&) = delete;
    ~Reservation();
    explicit operator bool() const { return pool_ != nullptr; }

   private:
    friend class PlannerPool;
    explicit Reservation(PlannerPool* pool) : pool_(pool) {}
    PlannerPool* pool_ = nullptr;
  };

  PlannerPool(int threads, std::map<std::string, std::shared_ptr<Planner>> planners,
              Metrics& metrics, Done on_done, std::size_t max_queued = 0);
  ~PlannerPool();

  bool knows(const std::string& planner) const { return planners_.count(planner) > 0; }
  /// A place in the queue; empty (false) when max_queued jobs already wait.
  Reservation reserve();
  /// Queues `job` in the place `slot` holds.
  void submit(std::shared_ptr<PlanJob> job, Reservation slot);
  /// [s] when a place is likely to be free again: the waiting jobs at the recent mean planning
  /// time per thread, 1..60 s (a 503's Retry-After).
  int retry_after_s() const;
  /// Jobs in memory: queued or running (finished ones are in the store only).
  std::shared_ptr<PlanJob> find(const std::string& id) const;
  /// Queued and running jobs held.
  std::size_t jobs_in_memory() const;
  /// Requests cancellation; false when the job is unknown or already finished.
  bool cancel(const std::string& id);
  /// Cancels everything and joins the threads (idempotent).
  void shutdown();
  int threads() const { return static_cast<int>(threads_.size()); }

 private:
  void worker();
  void run(PlanJob& job);

  std::map<std::string, std::shared_ptr<Planner>> planners_;
  Metrics& metrics_;
  Done on_done_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<PlanJob>> queue_;
  std::map<std::string, std::shared_ptr<PlanJob>> jobs_;
  std::size_t max_queued_ = 0;
  std::size_t reserved_ = 0;  // places taken by reserve() not yet submitted
  double mean_plan_s_ = 0.5;  // recent mean planning time (exponential average)
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace dockpilot::server

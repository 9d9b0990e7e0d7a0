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
/// runs under its time budget and can be cancelled while queued or running.
class PlannerPool {
 public:
  using Done = std::function<void(const PlanJob&)>;

  PlannerPool(int threads, std::map<std::string, std::shared_ptr<Planner>> planners,
              Metrics& metrics, Done on_done);
  ~PlannerPool();

  bool knows(const std::string& planner) const { return planners_.count(planner) > 0; }
  void submit(std::shared_ptr<PlanJob> job);
  /// Jobs still in memory (queued, running, or finished during this daemon's life).
  std::shared_ptr<PlanJob> find(const std::string& id) const;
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
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace dockpilot::server

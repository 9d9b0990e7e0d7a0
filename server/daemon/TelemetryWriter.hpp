#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "can/PiMutex.hpp"
#include "daemon/TelemetrySample.hpp"

namespace SQLite {
class Database;
}

namespace dockpilot::server {

/// Writes run telemetry to SQLite in batches on its own thread and connection, so the control
/// loop only ever appends to an in-memory queue (a short mutex section, never disk I/O).
/// Actions (e.g. "the run ended") are queued in the same stream and run after the samples that
/// precede them, inside the same transaction.
class TelemetryWriter {
 public:
  using Action = std::function<void(SQLite::Database&)>;

  /// `flush_interval_s`: longest time a sample waits in memory. `max_queue`: samples held before
  /// new ones are dropped (counted) when the disk cannot keep up.
  TelemetryWriter(const std::string& db_path, double flush_interval_s,
                  std::size_t max_queue = 1'000'000);
  ~TelemetryWriter();

  void push(std::shared_ptr<const std::string> run_id, const TelemetrySample& s);
  void push_action(Action a);

  /// Blocks until everything queued before the call is committed.
  void flush();
  /// Flushes and stops the thread (idempotent).
  void stop();

  std::uint64_t written() const { return written_.load(); }
  std::uint64_t batches() const { return batches_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }
  std::uint64_t errors() const { return errors_.load(); }

 private:
  struct SampleItem {
    std::shared_ptr<const std::string> run_id;
    TelemetrySample sample;
  };
  using Item = std::variant<SampleItem, Action>;

  void loop();
  void write_batch(std::vector<Item>& batch);

  std::string db_path_;
  double flush_interval_s_;
  std::size_t max_queue_;
  std::unique_ptr<SQLite::Database> db_;
  can::PiMutex mutex_;  // push() on the control thread: priority inheritance
  std::condition_variable_any wake_;
  std::condition_variable_any done_;
  static constexpr std::size_t kReserve = 4096;  // items: 4 s of samples at 100 Hz
  std::vector<Item> queue_;
  std::vector<Item> batch_;      // the writer thread's side of the double buffer
  std::uint64_t enqueued_ = 0;   // guarded by mutex_
  std::uint64_t committed_ = 0;  // guarded by mutex_
  bool stopping_ = false;
  bool flush_requested_ = false;
  std::atomic<std::uint64_t> written_{0}, batches_{0}, dropped_{0}, errors_{0};
  std::thread thread_;
};

}  // namespace dockpilot::server

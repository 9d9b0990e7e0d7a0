#include "daemon/TelemetryWriter.hpp"

#include "daemon/Utf8.hpp"

#include <chrono>

#include <SQLiteCpp/SQLiteCpp.h>
#include <spdlog/spdlog.h>

#include "daemon/Store.hpp"

namespace dockpilot::server {

TelemetryWriter::TelemetryWriter(const std::string& db_path, double flush_interval_s,
                                 std::size_t max_queue)
    : db_path_(db_path), flush_interval_s_(flush_interval_s), max_queue_(max_queue) {
  db_ = open_database(db_path_);
  // Both sides of the queue keep their capacity (swapped, never freed): the control thread does
  // not reallocate while it pushes, and the writer thread never frees memory of the control
  // thread's malloc arena (a free takes the arena's lock, which has no priority inheritance).
  queue_.reserve(kReserve);
  batch_.reserve(kReserve);
  thread_ = std::thread([this] { loop(); });
}

TelemetryWriter::~TelemetryWriter() {
  stop();
}

void TelemetryWriter::push(std::shared_ptr<const std::string> run_id, const TelemetrySample& s) {
  std::lock_guard lock(mutex_);
  if (stopping_ || queue_.size() >= max_queue_) {
    dropped_.fetch_add(1);
    return;
  }
  queue_.emplace_back(SampleItem{std::move(run_id), s});
  ++enqueued_;
}

void TelemetryWriter::push_action(Action a) {
  {
    std::lock_guard lock(mutex_);
    queue_.emplace_back(std::move(a));
    ++enqueued_;
  }
  wake_.notify_one();
}

void TelemetryWriter::flush() {
  std::unique_lock lock(mutex_);
  if (!thread_.joinable()) return;
  const std::uint64_t target = enqueued_;
  flush_requested_ = true;
  wake_.notify_one();
  done_.wait(lock, [&] { return committed_ >= target || !thread_.joinable(); });
}

void TelemetryWriter::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void TelemetryWriter::loop() {
  const auto interval = std::chrono::duration<double>(flush_interval_s_);
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, interval, [&] { return stopping_ || flush_requested_; });
    flush_requested_ = false;
    batch_.swap(queue_);
    const std::uint64_t upto = committed_ + batch_.size();
    lock.unlock();
    if (!batch_.empty()) write_batch(batch_);
    batch_.clear();  // capacity kept
    lock.lock();
    committed_ = upto;
    done_.notify_all();
    if (stopping_ && queue_.empty()) break;
  }
}

void TelemetryWriter::write_batch(std::vector<Item>& batch) {
  try {
    SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement ins(*db_,
                          "INSERT OR REPLACE INTO run_telemetry(run_id, seq, t, x_truck, y_truck, "
                          "x_trailer, y_trailer, beta, delta, "
                          "steering, steering_cmd, v, v_cmd, maneuver, state, e_lat) "
                          "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    std::uint64_t n = 0;
    for (auto& item : batch) {
      if (auto* s = std::get_if<SampleItem>(&item)) {
        const auto& x = s->sample;
        ins.bind(1, *s->run_id);
        ins.bind(2, static_cast<std::int64_t>(x.seq));
        ins.bind(3, x.t);
        ins.bind(4, x.truck.x);
        ins.bind(5, x.truck.y);
        ins.bind(6, x.trailer.x);
        ins.bind(7, x.trailer.y);
        ins.bind(8, x.truck.beta);
        ins.bind(9, x.truck.delta);
        ins.bind(10, x.steering);
        ins.bind(11, x.steering_cmd);
        ins.bind(12, x.v);
        ins.bind(13, x.v_cmd);
        ins.bind(14, x.maneuver);
        ins.bind(15, phase_name(x.phase));
        ins.bind(16, x.e_lat);
        ins.exec();
        ins.reset();
        ++n;
      } else {
        // One failing action (a run record, a log line) neither loses the batch's samples nor
        // ends the writer thread.
        try {
          std::get<Action>(item)(*db_);
        } catch (const std::exception& e) {
          errors_.fetch_add(1);
          spdlog::error("telemetry writer: action failed: {}", log_safe(e.what()));
        } catch (...) {
          errors_.fetch_add(1);
          spdlog::error("telemetry writer: action failed (non-standard exception)");
        }
      }
    }
    tx.commit();
    written_.fetch_add(n);
    batches_.fetch_add(1);
  } catch (const std::exception& e) {
    errors_.fetch_add(1);
    spdlog::error("telemetry writer: batch of {} items lost: {}", batch.size(),
                  log_safe(e.what()));
  } catch (...) {
    errors_.fetch_add(1);
    spdlog::error("telemetry writer: batch of {} items lost (non-standard exception)",
                  batch.size());
  }
}

}  // namespace dockpilot::server

#pragma once

#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>

#include "can/CanFrame.hpp"
#include "can/PiMutex.hpp"

namespace dockpilot::can {

/// One line of a candump log (`candump -l`), the format can-utils' canplayer replays:
///   (1700000000.123456) vcan0 123#DEADBEEF00112233
/// Standard ids are 3 hex digits, extended ids 8; `R` marks a remote frame; error frames carry
/// CAN_ERR_FLAG (0x20000000) in an 8-digit id, as candump writes them.
struct CandumpRecord {
  std::int64_t time_us = 0;  ///< [us] since the Unix epoch
  std::string interface;
  CanFrame frame;
  bool error_frame = false;  ///< frame.id holds the CAN_ERR_* class bits
};

/// Formats one record (no trailing newline).
std::string format_candump(const CandumpRecord& r);
/// The same line into `out` without allocating; returns its length, 0 (nothing written) when
/// `out` is shorter than 48 + interface.size() characters.
std::size_t format_candump_line(std::span<char> out, std::int64_t time_us,
                                std::string_view interface, const CanFrame& frame,
                                bool error_frame = false);

/// Parses one line (a trailing newline is ignored); BadFormat names what is wrong.
CanResult<CandumpRecord> parse_candump(std::string_view line);

/// Appends records to a log file, one line each; thread-safe (a transport logs from its reader and
/// its senders). write() only formats into memory: a background thread of its own writes the
/// lines to the file every 100 ms, so that the 100 Hz bus threads never wait on the disk. flush()
/// (and the destructor) write everything pending before returning.
class CandumpWriter {
 public:
  /// Opens (truncates) the file; throws std::runtime_error naming the path when it cannot.
  explicit CandumpWriter(const std::string& path);
  ~CandumpWriter();

  void write(const CandumpRecord& r);
  void write(std::int64_t time_us, std::string_view interface, const CanFrame& frame);
  void flush();
  std::uint64_t lines() const;
  const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kBufferBytes = 256 * 1024;  // ~0.7 s of a 100 Hz run's lines
  void drain();  // writes the pending lines (file_mutex_ serialises the writers of the file)
  void append(std::int64_t time_us, std::string_view interface, const CanFrame& frame,
              bool error_frame);

  std::string path_;
  std::ofstream out_;
  std::mutex file_mutex_;
  // pending_, lines_, stop_; taken by the 100 Hz threads on every frame (priority inheritance).
  mutable PiMutex mutex_;
  std::string pending_;
  std::string spare_;  // the flusher's side of the double buffer (file_mutex_)
  std::uint64_t lines_ = 0;
  bool stop_ = false;
  std::condition_variable_any wake_;
  std::thread flusher_;
};

/// [us] since the Unix epoch, from the system clock (a log timestamp, never a control input).
std::int64_t unix_time_us();

}  // namespace dockpilot::can

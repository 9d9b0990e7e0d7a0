#include "can/CandumpLog.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dockpilot::can {

namespace {
constexpr std::uint32_t kErrFlag = 0x20000000U;  // CAN_ERR_FLAG
constexpr std::uint32_t kErrMask = 0x1FFFFFFFU;

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
}  // namespace

std::size_t format_candump_line(std::span<char> out, std::int64_t time_us,
                                std::string_view interface, const CanFrame& frame,
                                bool error_frame) {
  // Longest line: 19 time + 1 + interface + 1 + 9 id + 16 data; nothing written if it won't fit.
  if (out.size() < 48 + interface.size()) return 0;
  char* p = out.data();
  const std::int64_t sec = time_us / 1000000;
  const std::int64_t usec = time_us % 1000000;
  p += std::snprintf(p, 24, "(%010lld.%06lld) ", static_cast<long long>(sec),
                     static_cast<long long>(usec));
  std::memcpy(p, interface.data(), interface.size());
  p += interface.size();
  *p++ = ' ';
  if (error_frame) {
    p += std::snprintf(p, 10, "%08X#", kErrFlag | (frame.id & kErrMask));
  } else if (frame.extended) {
    p += std::snprintf(p, 10, "%08X#", frame.id);
  } else {
    p += std::snprintf(p, 10, "%03X#", frame.id);
  }
  if (frame.rtr && !error_frame) {
    *p++ = 'R';
    if (frame.dlc) *p++ = static_cast<char>('0' + frame.dlc);
    return static_cast<std::size_t>(p - out.data());
  }
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (unsigned i = 0; i < frame.dlc && i < 8; ++i) {
    *p++ = kHex[frame.data[i] >> 4];
    *p++ = kHex[frame.data[i] & 0xF];
  }
  return static_cast<std::size_t>(p - out.data());
}

std::string format_candump(const CandumpRecord& r) {
  std::string s(48 + r.interface.size(), '\0');
  s.resize(format_candump_line(s, r.time_us, r.interface, r.frame, r.error_frame));
  return s;
}

CanResult<CandumpRecord> parse_candump(std::string_view line) {
  using R = CanResult<CandumpRecord>;
  auto bad = [&](const std::string& why) {
    return R::failure(CanStatus::BadFormat, "candump line '" + std::string(line) + "': " + why);
  };
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  CandumpRecord r;
  // (seconds.microseconds)
  if (line.size() < 3 || line[0] != '(') return bad("expected '(' timestamp");
  const auto close = line.find(')');
  const auto dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) {
    return bad("timestamp must be (seconds.microseconds)");
  }
  const auto secs = line.substr(1, dot - 1);
  const auto usecs = line.substr(dot + 1, close - dot - 1);
  if (secs.empty() || usecs.size() != 6) return bad("timestamp must have 6 fractional digits");
  // 12 digits (until the year 33658) keep seconds * 10^6 inside int64: more overflowed (UB).
  if (secs.size() > 12) return bad("timestamp seconds out of range (at most 12 digits)");
  std::int64_t sec = 0, usec = 0;
  for (char c : secs) {
    if (c < '0' || c > '9') return bad("timestamp seconds not a number");
    sec = sec * 10 + (c - '0');
  }
  for (char c : usecs) {
    if (c < '0' || c > '9') return bad("timestamp microseconds not a number");
    usec = usec * 10 + (c - '0');
  }
  r.time_us = sec * 1000000 + usec;
  // interface
  std::size_t p = close + 1;
  if (p >= line.size() || line[p] != ' ') return bad("expected ' ' after the timestamp");
  ++p;
  const auto sp = line.find(' ', p);
  if (sp == std::string_view::npos || sp == p) return bad("expected 'interface ID#DATA'");
  r.interface = std::string(line.substr(p, sp - p));
  auto frame = line.substr(sp + 1);
  const auto hash = frame.find('#');
  if (hash == std::string_view::npos) return bad("expected ID#DATA");
  const auto id = frame.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) return bad("identifier must have 3 or 8 hex digits");
  std::uint32_t v = 0;
  for (char c : id) {
    const int h = hex(c);
    if (h < 0) return bad("identifier not hexadecimal");
    v = (v << 4) | static_cast<std::uint32_t>(h);
  }
  if (id.size() == 3) {
    if (v > 0x7FF) return bad("standard identifier above 0x7FF");
    r.frame.id = v;
  } else if (v & kErrFlag) {
    r.error_frame = true;
    r.frame.id = v & kErrMask;
  } else {
    if (v > kErrMask) return bad("extended identifier above 0x1FFFFFFF");
    r.frame.extended = true;
    r.frame.id = v;
  }
  auto data = frame.substr(hash + 1);
  if (!data.empty() && data[0] == '#') return bad("CAN FD frames are not supported");
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    // An error frame's bytes are the error report: it has no remote form (and the writer, which
    // prints an error frame's data, could not write this record back).
    if (r.error_frame) return bad("an error frame cannot be a remote frame");
    r.frame.rtr = true;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      r.frame.dlc = static_cast<std::uint8_t>(data[1] - '0');
    } else if (data.size() != 1) {
      return bad("remote frame must be R or R<dlc>");
    }
    return R::success(std::move(r));
  }
  unsigned n = 0;
  for (std::size_t i = 0; i < data.size();) {
    if (data[i] == '.') {  // canplayer accepts '.' between bytes
      ++i;
      continue;
    }
    if (i + 1 >= data.size()) return bad("odd number of data hex digits");
    const int hi = hex(data[i]), lo = hex(data[i + 1]);
    if (hi < 0 || lo < 0) return bad("data not hexadecimal");
    if (n >= 8) return bad("more than 8 data bytes");
    r.frame.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  r.frame.dlc = static_cast<std::uint8_t>(n);
  return R::success(std::move(r));
}

CandumpWriter::CandumpWriter(const std::string& path) : path_(path), out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("candump log '" + path + "': cannot open for writing");
  // Both buffers are allocated here, once (on the caller's thread), and keep their capacity:
  // the 100 Hz threads neither allocate nor free while they log, and the flusher never frees
  // memory of their malloc arenas (a free takes the arena's lock, which has no priority
  // inheritance).
  // Touched here too (resize writes every page), so that no page fault hits a 100 Hz thread.
  pending_.resize(kBufferBytes);
  pending_.clear();
  spare_.resize(kBufferBytes);
  spare_.clear();
  flusher_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::milliseconds(100), [&] { return stop_; });
      lock.unlock();
      drain();
      lock.lock();
    }
  });
}

CandumpWriter::~CandumpWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  flusher_.join();
  flush();
}

void CandumpWriter::drain() {
  std::lock_guard file(file_mutex_);
  {
    std::lock_guard lock(mutex_);
    pending_.swap(spare_);
  }
  if (spare_.empty()) return;
  out_.write(spare_.data(), static_cast<std::streamsize>(spare_.size()));
  out_.flush();
  spare_.clear();  // capacity kept
}

void CandumpWriter::write(const CandumpRecord& r) {
  append(r.time_us, r.interface, r.frame, r.error_frame);
}

void CandumpWriter::write(std::int64_t time_us, std::string_view interface, const CanFrame& frame) {
  append(time_us, interface, frame, false);
}

void CandumpWriter::append(std::int64_t time_us, std::string_view interface, const CanFrame& frame,
                           bool error_frame) {
  std::array<char, 128> buf;
  std::size_t n = format_candump_line(buf, time_us, interface, frame, error_frame);
  std::string long_line;  // only for an interface name too long for the stack buffer
  const char* text = buf.data();
  if (n == 0) {
    long_line = format_candump({time_us, std::string(interface), frame, error_frame});
    text = long_line.data();
    n = long_line.size();
  }
  std::lock_guard lock(mutex_);
  pending_.append(text, n);
  pending_ += '\n';
  ++lines_;
}

void CandumpWriter::flush() {
  drain();
}

std::uint64_t CandumpWriter::lines() const {
  std::lock_guard lock(mutex_);
  return lines_;
}

std::int64_t unix_time_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace dockpilot::can

#include "can/FrameCodec.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dockpilot::can {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string qualified(const MessageSpec& m, const SignalSpec& s) {
  return std::string(m.name) + "." + std::string(s.name);
}

std::string range_text(const SignalSpec& s) {
  std::string t = "[" + fmt(s.minimum) + ", " + fmt(s.maximum) + "]";
  if (!s.unit.empty()) t += " " + std::string(s.unit);
  return t;
}

// Visits the bit positions of a signal from its least significant raw bit upwards:
// f(raw_bit_index, frame_bit_position).
template <class F>
void for_each_bit(unsigned start_bit, unsigned length, ByteOrder order, F&& f) {
  if (length == 0 || length > 64) throw std::out_of_range("signal length must be 1..64");
  if (order == ByteOrder::Intel) {
    for (unsigned i = 0; i < length; ++i) {
      const unsigned pos = start_bit + i;
      if (pos >= 64) throw std::out_of_range("Intel signal leaves the 8 data bytes");
      f(i, pos);
    }
    return;
  }
  // Motorola: start_bit is the MSB; walk down within a byte, then to bit 7 of the next byte.
  unsigned pos = start_bit;
  for (unsigned k = 0; k < length; ++k) {
    if (pos >= 64) throw std::out_of_range("Motorola signal leaves the 8 data bytes");
    f(length - 1 - k, pos);
    pos = (pos % 8 == 0) ? pos + 15 : pos - 1;
  }
}

std::int64_t to_signed(std::uint64_t raw, unsigned length, bool is_signed) {
  if (!is_signed || length == 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign = std::uint64_t{1} << (length - 1);
  if (raw & sign) return static_cast<std::int64_t>(raw | ~((sign << 1) - 1));
  return static_cast<std::int64_t>(raw);
}

std::uint64_t to_pattern(std::int64_t raw, unsigned length) {
  const auto u = static_cast<std::uint64_t>(raw);
  return length == 64 ? u : u & ((std::uint64_t{1} << length) - 1);
}

}  // namespace

std::uint8_t crc8_j1850(std::span<const std::uint8_t> bytes) {
  std::uint8_t crc = 0xFF;
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) {
      crc = (crc & 0x80) ? static_cast<std::uint8_t>((crc << 1) ^ 0x1D)
                         : static_cast<std::uint8_t>(crc << 1);
    }
  }
  return crc ^ 0xFF;
}

std::uint8_t frame_checksum(const MessageSpec& spec, const CanFrame& frame) {
  const unsigned cs_byte = spec.checksum().start_bit / 8;
  std::array<std::uint8_t, 10> buf{};
  std::size_t n = 0;
  buf[n++] = static_cast<std::uint8_t>(frame.id & 0xFF);
  buf[n++] = static_cast<std::uint8_t>((frame.id >> 8) & 0xFF);
  for (unsigned i = 0; i < spec.dlc && i < 8; ++i) {
    if (i != cs_byte) buf[n++] = frame.data[i];
  }
  return crc8_j1850(std::span<const std::uint8_t>(buf.data(), n));
}

std::uint64_t extract_raw(const std::array<std::uint8_t, 8>& data, unsigned start_bit,
                          unsigned length, ByteOrder order) {
  std::uint64_t raw = 0;
  for_each_bit(start_bit, length, order, [&](unsigned i, unsigned pos) {
    if ((data[pos / 8] >> (pos % 8)) & 1U) raw |= std::uint64_t{1} << i;
  });
  return raw;
}

void insert_raw(std::array<std::uint8_t, 8>& data, unsigned start_bit, unsigned length,
                ByteOrder order, std::uint64_t raw) {
  for_each_bit(start_bit, length, order, [&](unsigned i, unsigned pos) {
    const auto mask = static_cast<std::uint8_t>(1U << (pos % 8));
    if ((raw >> i) & 1U) {
      data[pos / 8] |= mask;
    } else {
      data[pos / 8] &= static_cast<std::uint8_t>(~mask);
    }
  });
}

void validate_spec(const MessageSpec& spec) {
  const std::string m(spec.name);
  if (spec.id > 0x7FF) throw std::logic_error(m + ": id is not an 11-bit identifier");
  if (spec.dlc > 8) throw std::logic_error(m + ": DLC > 8");
  std::uint64_t used = 0;
  int counters = 0, checksums = 0;
  for (const auto& s : spec.signals) {
    const std::string q = qualified(spec, s);
    for_each_bit(s.start_bit, s.length, s.order, [&](unsigned, unsigned pos) {
      if (pos >= spec.dlc * 8u) throw std::logic_error(q + ": outside the DLC");
      const std::uint64_t bit = std::uint64_t{1} << pos;
      if (used & bit)
        throw std::logic_error(q + ": overlaps another signal at bit " + std::to_string(pos));
      used |= bit;
    });
    if (!(s.factor > 0.0)) throw std::logic_error(q + ": factor must be > 0");
    if (s.minimum > s.maximum) throw std::logic_error(q + ": minimum > maximum");
    const std::int64_t lo = s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0;
    const std::int64_t hi = s.is_signed
                                ? (std::int64_t{1} << (s.length - 1)) - 1
                                : static_cast<std::int64_t>((std::uint64_t{1} << s.length) - 1);
    if (s.raw_minimum() < lo || s.raw_maximum() > hi) {
      throw std::logic_error(q + ": " + range_text(s) + " not representable in the raw field");
    }
    if (s.role == SignalRole::AliveCounter) {
      ++counters;
      if (s.length != 4 || s.is_signed) throw std::logic_error(q + ": counter must be 4 bit");
    }
    if (s.role == SignalRole::Checksum) {
      ++checksums;
      if (s.length != 8 || s.start_bit % 8 != 0 || s.order != ByteOrder::Intel) {
        throw std::logic_error(q + ": checksum must be one whole byte");
      }
    }
  }
  if (counters != 1 || checksums != 1) {
    throw std::logic_error(m + ": needs exactly one AliveCounter and one Checksum");
  }
}

CanResult<CanFrame> encode_frame(const MessageSpec& spec, std::span<const double> values,
                                 std::uint8_t counter) {
  if (values.size() != spec.value_count()) {
    throw std::invalid_argument(std::string(spec.name) + ": expected " +
                                std::to_string(spec.value_count()) + " values, got " +
                                std::to_string(values.size()));
  }
  if (counter > 15) {
    throw std::invalid_argument(std::string(spec.name) + ": alive counter must be 0..15");
  }
  CanFrame frame;
  frame.id = spec.id;
  frame.dlc = spec.dlc;
  std::size_t k = 0;
  for (const auto& s : spec.signals) {
    std::int64_t raw = 0;
    if (s.role == SignalRole::Value) {
      const double v = values[k++];
      if (!std::isfinite(v)) {
        return CanResult<CanFrame>::failure(CanStatus::OutOfRange,
                                            qualified(spec, s) + ": not finite (" + fmt(v) + ")");
      }
      raw = std::llround((v - s.offset) / s.factor);
      // The limits are decimal and the grid binary: allow a millionth of a step so that every
      // decoded value encodes again; anything further out is refused.
      const double tol = 1e-6 * s.factor;
      if (v < s.minimum - tol || v > s.maximum + tol || raw < s.raw_minimum() ||
          raw > s.raw_maximum()) {
        return CanResult<CanFrame>::failure(
            CanStatus::OutOfRange,
            qualified(spec, s) + ": " + fmt(v) + " outside " + range_text(s));
      }
    } else if (s.role == SignalRole::AliveCounter) {
      raw = counter;
    } else {
      continue;  // checksum last, over the finished payload
    }
    insert_raw(frame.data, s.start_bit, s.length, s.order, to_pattern(raw, s.length));
  }
  const auto& cs = spec.checksum();
  insert_raw(frame.data, cs.start_bit, cs.length, cs.order, frame_checksum(spec, frame));
  return CanResult<CanFrame>::success(frame);
}

CanResult<DecodedFrame> decode_frame(const CanFrame& frame) {
  using R = CanResult<DecodedFrame>;
  if (frame.extended || frame.rtr) {
    return R::failure(CanStatus::BadFormat, "frame " + std::to_string(frame.id) +
                                                ": extended or remote frames are not in the set");
  }
  const MessageSpec* spec = find_message(frame.id);
  if (!spec) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "id 0x%03X: not in the message set", frame.id);
    return R::failure(CanStatus::UnknownId, buf);
  }
  const std::string m(spec->name);
  if (frame.dlc != spec->dlc) {
    return R::failure(CanStatus::BadDlc, m + ": DLC " + std::to_string(frame.dlc) + ", expected " +
                                             std::to_string(spec->dlc));
  }
  const auto& cs = spec->checksum();
  const auto carried = extract_raw(frame.data, cs.start_bit, cs.length, cs.order);
  const auto expected = frame_checksum(*spec, frame);
  if (carried != expected) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ": checksum 0x%02X, expected 0x%02X",
                  static_cast<unsigned>(carried), static_cast<unsigned>(expected));
    return R::failure(CanStatus::BadChecksum, m + buf);
  }
  DecodedFrame out;
  out.spec = spec;
  out.values.reserve(spec->value_count());
  for (const auto& s : spec->signals) {
    const auto raw =
        to_signed(extract_raw(frame.data, s.start_bit, s.length, s.order), s.length, s.is_signed);
    if (s.role == SignalRole::AliveCounter) {
      out.counter = static_cast<std::uint8_t>(raw);
      continue;
    }
    if (s.role != SignalRole::Value) continue;
    const double v = static_cast<double>(raw) * s.factor + s.offset;
    if (raw < s.raw_minimum() || raw > s.raw_maximum()) {
      return R::failure(CanStatus::OutOfRange, qualified(*spec, s) + ": raw " +
                                                   std::to_string(raw) + " (" + fmt(v) +
                                                   ") outside " + range_text(s));
    }
    out.values.push_back(v);
  }
  return R::success(std::move(out));
}

}  // namespace dockpilot::can

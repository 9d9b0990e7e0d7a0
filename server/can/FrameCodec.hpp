#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "can/CanFrame.hpp"
#include "can/MessageSet.hpp"

namespace dockpilot::can {

/// CRC-8 SAE J1850: polynomial 0x1D, initial value 0xFF, no reflection, final XOR 0xFF
/// (check value of "123456789" is 0x4B).
std::uint8_t crc8_j1850(std::span<const std::uint8_t> bytes);

/// The checksum a frame of this message must carry: CRC-8 SAE J1850 over the identifier's low
/// byte, its high byte, then every data byte except the checksum byte, in order (the comment of
/// api/can/dockpilot.dbc).
std::uint8_t frame_checksum(const MessageSpec& spec, const CanFrame& frame);

/// Raw bit access in DBC numbering (see ByteOrder). The raw value is the unsigned bit pattern;
/// sign extension is the caller's business. Throws std::out_of_range when the signal leaves the
/// 8 data bytes.
std::uint64_t extract_raw(const std::array<std::uint8_t, 8>& data, unsigned start_bit,
                          unsigned length, ByteOrder order);
void insert_raw(std::array<std::uint8_t, 8>& data, unsigned start_bit, unsigned length,
                ByteOrder order, std::uint64_t raw);

/// Checks a message definition: signals inside the DLC, no two signals sharing a bit, limits
/// representable in the raw field, exactly one 4-bit counter and one byte-aligned 8-bit checksum.
/// Throws std::logic_error naming the message and signal.
void validate_spec(const MessageSpec& spec);

/// A frame of the message set, decoded: the Value signals in table order, in physical units.
struct DecodedFrame {
  const MessageSpec* spec = nullptr;
  std::vector<double> values;
  std::uint8_t counter = 0;
};

/// Encodes the Value signals (table order) plus the alive counter (0..15) and fills in the
/// checksum. A value that is not finite or lies outside the signal's [min, max] is refused with
/// OutOfRange and an error naming the signal; nothing is ever clamped or wrapped. Passing the
/// wrong number of values or a counter > 15 is misuse and throws std::invalid_argument.
CanResult<CanFrame> encode_frame(const MessageSpec& spec, std::span<const double> values,
                                 std::uint8_t counter);

/// Decodes a frame of the message set, checking in this order: known standard identifier
/// (UnknownId, BadFormat for extended/RTR), DLC (BadDlc), checksum (BadChecksum), every raw value
/// inside its [min, max] (OutOfRange). The alive counter's continuity is AliveCounterTracker's job.
CanResult<DecodedFrame> decode_frame(const CanFrame& frame);

template <class M>
CanResult<CanFrame> encode(const M& message, std::uint8_t counter) {
  return encode_frame(message_spec(M::kId), to_values(message), counter);
}

/// Decodes a frame as message M (WrongId when the identifier is another one). The frame's alive
/// counter is stored in *counter when given.
template <class M>
CanResult<M> decode(const CanFrame& frame, std::uint8_t* counter = nullptr) {
  if (frame.id != M::kId || frame.extended) {
    return CanResult<M>::failure(
        CanStatus::WrongId,
        std::string(message_spec(M::kId).name) + ": frame has id " + std::to_string(frame.id));
  }
  auto d = decode_frame(frame);
  if (!d.ok()) return CanResult<M>::failure(d.status, std::move(d.error));
  M m;
  from_values(d.value.values, m);
  if (counter) *counter = d.value.counter;
  return CanResult<M>::success(m);
}

}  // namespace dockpilot::can

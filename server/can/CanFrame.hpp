#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>

namespace dockpilot::can {

/// One classical CAN data frame as the application sees it (no error frames: the transport
/// reports those as BusEvents).
struct CanFrame {
  std::uint32_t id = 0;   ///< 11-bit identifier (29-bit when extended)
  bool extended = false;  ///< 29-bit identifier
  bool rtr = false;       ///< remote transmission request
  std::uint8_t dlc = 0;   ///< data length code 0..8
  std::array<std::uint8_t, 8> data{};

  bool operator==(const CanFrame&) const = default;
};

/// Expected outcomes of encoding, decoding, opening and sending. Misuse (a programming error)
/// throws instead.
enum class CanStatus {
  Ok,
  OutOfRange,   ///< a signal value outside its [min, max], or not finite
  UnknownId,    ///< the identifier is not in the message set
  WrongId,      ///< decoded as a different message than the frame carries
  BadDlc,       ///< the DLC differs from the message definition
  BadChecksum,  ///< CRC-8 mismatch
  BadFormat,    ///< malformed text or wire bytes
  SystemError,  ///< a system call failed (message carries errno text)
  WouldBlock,   ///< transmit queue full, frame not sent
  PeerAbsent,   ///< datagram peer not (yet) bound, frame not sent
};

const char* to_string(CanStatus s);

/// A value or the reason there is none. `error` names the field and why, e.g.
/// "SteeringCommand.TargetAngle: 1.2 outside [-1, 1] rad".
template <class T>
struct CanResult {
  CanStatus status = CanStatus::Ok;
  std::string error;
  T value{};

  bool ok() const { return status == CanStatus::Ok; }
  static CanResult success(T v) { return CanResult{CanStatus::Ok, {}, std::move(v)}; }
  static CanResult failure(CanStatus s, std::string why) {
    return CanResult{s, std::move(why), T{}};
  }
};

}  // namespace dockpilot::can

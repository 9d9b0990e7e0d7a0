#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "can/CanFrame.hpp"

namespace dockpilot::can {

/// Size of `struct can_frame` (<linux/can.h>): the unit both transports carry.
inline constexpr std::size_t kWireFrameSize = 16;

/// A controller/bus problem reported by an error frame (CAN_ERR_FLAG, <linux/can/error.h>) or by
/// the transport itself.
struct BusEvent {
  std::uint32_t error_class = 0;  ///< CAN_ERR_* class bits of the error frame's can_id
  std::array<std::uint8_t, 8> data{};
  bool bus_off = false;        ///< CAN_ERR_BUSOFF: the controller left the bus
  bool error_passive = false;  ///< CAN_ERR_CRTL_{RX,TX}_PASSIVE
  bool error_warning = false;  ///< CAN_ERR_CRTL_{RX,TX}_WARNING
  bool restarted = false;      ///< CAN_ERR_RESTARTED: back on the bus after bus-off
  std::string text;            ///< human-readable summary, e.g. "bus-off"
};

/// One received wire unit: a data frame or an error frame.
struct WireFrame {
  bool is_error = false;
  CanFrame frame;  ///< valid when !is_error
  BusEvent event;  ///< valid when is_error
};

/// The exact `struct can_frame` bytes of a data frame (host byte order can_id with the
/// CAN_EFF_FLAG / CAN_RTR_FLAG bits, len, zero padding, data). Throws std::invalid_argument for
/// an identifier wider than its format or a DLC > 8.
std::array<std::uint8_t, kWireFrameSize> to_wire(const CanFrame& frame);

/// The `struct can_frame` bytes of an error frame with these CAN_ERR_* class bits and data.
std::array<std::uint8_t, kWireFrameSize> error_frame_to_wire(std::uint32_t error_class,
                                                             const std::array<std::uint8_t, 8>& d);

/// Parses one received unit. BadFormat for anything but exactly 16 bytes (e.g. a 72-byte CAN FD
/// frame) or a length > 8.
CanResult<WireFrame> from_wire(std::span<const std::uint8_t> bytes);

/// Describes an error frame's class bits and controller state (fills the BusEvent flags + text).
BusEvent describe_error(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data);

}  // namespace dockpilot::can

#include "can/CanWire.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstring>
#include <stdexcept>

namespace dockpilot::can {

static_assert(sizeof(struct can_frame) == kWireFrameSize);

std::array<std::uint8_t, kWireFrameSize> to_wire(const CanFrame& frame) {
  if (frame.dlc > 8) throw std::invalid_argument("CAN frame DLC must be 0..8");
  if (frame.extended ? frame.id > CAN_EFF_MASK : frame.id > CAN_SFF_MASK) {
    throw std::invalid_argument("CAN identifier " + std::to_string(frame.id) +
                                " too wide for its format");
  }
  struct can_frame cf;
  std::memset(&cf, 0, sizeof cf);
  cf.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U) | (frame.rtr ? CAN_RTR_FLAG : 0U);
  cf.len = frame.dlc;
  std::memcpy(cf.data, frame.data.data(), 8);
  std::array<std::uint8_t, kWireFrameSize> out;
  std::memcpy(out.data(), &cf, sizeof cf);
  return out;
}

std::array<std::uint8_t, kWireFrameSize> error_frame_to_wire(std::uint32_t error_class,
                                                             const std::array<std::uint8_t, 8>& d) {
  struct can_frame cf;
  std::memset(&cf, 0, sizeof cf);
  cf.can_id = CAN_ERR_FLAG | (error_class & CAN_ERR_MASK);
  cf.len = CAN_ERR_DLC;
  std::memcpy(cf.data, d.data(), 8);
  std::array<std::uint8_t, kWireFrameSize> out;
  std::memcpy(out.data(), &cf, sizeof cf);
  return out;
}

BusEvent describe_error(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data) {
  BusEvent e;
  e.error_class = error_class;
  e.data = data;
  auto add = [&](const char* t) {
    if (!e.text.empty()) e.text += ", ";
    e.text += t;
  };
  if (error_class & CAN_ERR_BUSOFF) {
    e.bus_off = true;
    add("bus-off");
  }
  if (error_class & CAN_ERR_RESTARTED) {
    e.restarted = true;
    add("controller restarted");
  }
  if (error_class & CAN_ERR_CRTL) {
    const std::uint8_t c = data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      e.error_passive = true;
      add("error-passive");
    }
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      e.error_warning = true;
      add("error-warning");
    }
    if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW))
      add("controller buffer overflow");
    if (c & CAN_ERR_CRTL_ACTIVE) add("error-active again");
    if (c == 0) add("controller problem");
  }
  if (error_class & CAN_ERR_TX_TIMEOUT) add("tx timeout");
  if (error_class & CAN_ERR_LOSTARB) add("lost arbitration");
  if (error_class & CAN_ERR_PROT) add("protocol violation");
  if (error_class & CAN_ERR_TRX) add("transceiver error");
  if (error_class & CAN_ERR_ACK) add("no ack");
  if (error_class & CAN_ERR_BUSERROR) add("bus error");
  if (e.text.empty()) add("error frame");
  return e;
}

CanResult<WireFrame> from_wire(std::span<const std::uint8_t> bytes) {
  using R = CanResult<WireFrame>;
  if (bytes.size() != kWireFrameSize) {
    return R::failure(CanStatus::BadFormat,
                      "wire unit of " + std::to_string(bytes.size()) +
                          " bytes, expected 16 (struct can_frame; CAN FD is not supported)");
  }
  struct can_frame cf;
  std::memcpy(&cf, bytes.data(), sizeof cf);
  WireFrame w;
  std::array<std::uint8_t, 8> d;
  std::memcpy(d.data(), cf.data, 8);
  if (cf.can_id & CAN_ERR_FLAG) {
    w.is_error = true;
    w.event = describe_error(cf.can_id & CAN_ERR_MASK, d);
    return R::success(std::move(w));
  }
  if (cf.len > 8) {
    return R::failure(CanStatus::BadFormat, "wire frame length " + std::to_string(cf.len) + " > 8");
  }
  w.frame.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
  w.frame.rtr = (cf.can_id & CAN_RTR_FLAG) != 0;
  w.frame.id = cf.can_id & (w.frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  w.frame.dlc = cf.len;
  w.frame.data = d;
  return R::success(std::move(w));
}

}  // namespace dockpilot::can

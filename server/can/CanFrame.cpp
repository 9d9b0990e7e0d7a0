#include "can/CanFrame.hpp"

namespace dockpilot::can {

const char* to_string(CanStatus s) {
  switch (s) {
    case CanStatus::Ok:
      return "ok";
    case CanStatus::OutOfRange:
      return "out of range";
    case CanStatus::UnknownId:
      return "unknown id";
    case CanStatus::WrongId:
      return "wrong id";
    case CanStatus::BadDlc:
      return "bad DLC";
    case CanStatus::BadChecksum:
      return "bad checksum";
    case CanStatus::BadFormat:
      return "bad format";
    case CanStatus::SystemError:
      return "system error";
    case CanStatus::WouldBlock:
      return "would block";
    case CanStatus::PeerAbsent:
      return "peer absent";
  }
  return "?";
}

}  // namespace dockpilot::can

// The CAN frame decoder: received wire units (struct can_frame bytes, CanWire) and decoded
// frames of the message set (FrameCodec). Contract: CanResult statuses, never an exception.
#include <cstddef>
#include <cstdint>
#include <span>

#include "FuzzSupport.hpp"
#include "can/CanWire.hpp"
#include "can/FrameCodec.hpp"
#include "can/MessageSet.hpp"

using namespace dockpilot::can;

namespace {

void check_decode(const CanFrame& frame) {
  auto d = decode_frame(frame);
  if (!d.ok()) return;
  // What decodes encodes back to a frame that decodes to the same values: the codec loses
  // nothing. (Not the same bytes: bits outside every signal are ignored, then written as 0.)
  auto e = encode_frame(*d.value.spec, d.value.values, d.value.counter);
  if (!e.ok()) dockpilot::fuzz::failed("re-encode", e.error);
  auto again = decode_frame(e.value);
  if (!again.ok()) dockpilot::fuzz::failed("re-decode", again.error);
  if (again.value.values != d.value.values || again.value.counter != d.value.counter)
    dockpilot::fuzz::failed("re-decode", "values differ for id " + std::to_string(frame.id));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  std::span<const std::uint8_t> rest(data + 1, size - 1);
  try {
    if (mode & 1) {
      // A frame of a known message with a correct checksum, so the decoder's range checks and
      // the signal extraction are reached (random bytes almost never pass the CRC).
      if (rest.size() < 1) return 0;
      const auto& set = message_set();
      const MessageSpec& spec = set[rest[0] % set.size()];
      CanFrame f;
      f.id = spec.id;
      f.dlc = spec.dlc;
      for (std::size_t i = 0; i < 8 && i + 1 < rest.size(); ++i) f.data[i] = rest[i + 1];
      f.data[spec.checksum().start_bit / 8] = frame_checksum(spec, f);
      check_decode(f);
    } else {
      auto w = from_wire(rest);
      if (w.ok() && !w.value.is_error) check_decode(w.value.frame);
    }
  } catch (const std::exception& e) {
    dockpilot::fuzz::unexpected("can frame", e);
  }
  return 0;
}

// The DBC parser (DbcParser). Contract: CanResult BadFormat with "line N: why", never an
// exception, and only signals that fit the declared DLC.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "FuzzSupport.hpp"
#include "can/DbcParser.hpp"
#include "can/FrameCodec.hpp"

using namespace dockpilot::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    auto r = parse_dbc(text);
    if (!r.ok()) return 0;
    // What the parser accepts, a codec built from it reads: extract_raw may refuse a signal
    // leaving the 8 bytes (std::out_of_range, its contract), nothing else.
    const std::array<std::uint8_t, 8> bytes{0xA5, 0x5A, 0xFF, 0x00, 0x12, 0x34, 0x56, 0x78};
    for (const auto& m : r.value.messages) {
      (void)r.value.find(m.id);
      for (const auto& s : m.signals) {
        if (s.length == 0 || s.length > 64) continue;
        try {
          (void)extract_raw(bytes, s.start_bit, s.length, s.order);
        } catch (const std::out_of_range&) {
        }
      }
    }
  } catch (const std::exception& e) {
    dockpilot::fuzz::unexpected("dbc", e);
  }
  return 0;
}

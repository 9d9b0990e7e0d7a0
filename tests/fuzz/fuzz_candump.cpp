// The candump log reader (CandumpLog): one record per line. Contract: CanResult BadFormat,
// never an exception; a line that parses formats back to a line that parses to the same record.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "FuzzSupport.hpp"
#include "can/CandumpLog.hpp"

using namespace dockpilot::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    while (!text.empty()) {
      const std::size_t nl = text.find('\n');
      const std::string_view line = text.substr(0, nl);
      text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
      auto r = parse_candump(line);
      if (!r.ok()) continue;
      const std::string again = format_candump(r.value);
      auto back = parse_candump(again);
      if (!back.ok()) dockpilot::fuzz::failed("candump round trip", back.error + ": " + again);
      const auto& a = r.value;
      const auto& b = back.value;
      if (a.time_us != b.time_us || a.interface != b.interface || !(a.frame == b.frame) ||
          a.error_frame != b.error_frame)
        dockpilot::fuzz::failed("candump round trip", "record differs: " + again);
    }
  } catch (const std::exception& e) {
    dockpilot::fuzz::unexpected("candump", e);
  }
  return 0;
}

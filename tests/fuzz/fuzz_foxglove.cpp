// WebSocket client messages of the Foxglove protocol (Foxglove::apply_client_message) on one
// session's subscription table, which persists over a few messages per input as on a real
// connection. Contract: an error message or nullopt, never an exception; at most
// kMaxSubscriptions subscriptions.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "FuzzSupport.hpp"
#include "daemon/Foxglove.hpp"

using namespace dockpilot::server;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::map<std::uint32_t, Channel> subs;
  try {
    // Messages separated by a NUL byte: each is one WebSocket text frame.
    while (true) {
      const std::size_t cut = text.find('\0');
      // The session answers an error with a status message that echoes parts of the input.
      if (auto err = foxglove::apply_client_message(std::string(text.substr(0, cut)), subs))
        (void)foxglove::status_error(*err);
      if (subs.size() > foxglove::kMaxSubscriptions)
        dockpilot::fuzz::failed("foxglove", "more than kMaxSubscriptions subscriptions");
      if (cut == std::string_view::npos) break;
      text = text.substr(cut + 1);
    }
  } catch (const std::exception& e) {
    dockpilot::fuzz::unexpected("foxglove", e);
  }
  return 0;
}

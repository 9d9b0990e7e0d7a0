#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace dockpilot::server {

/// Foxglove channel ids the daemon advertises.
enum class Channel : std::uint32_t { State = 1, Events = 2 };

/// One outgoing telemetry item, built once and shared by every client. `text` is the message
/// of the plain protocol, `payload` the JSON payload of the Foxglove channel.
struct TelemetryItem {
  Channel channel = Channel::State;
  std::uint64_t stamp_ns = 0;  ///< receive timestamp for Foxglove [ns since epoch]
  std::shared_ptr<const std::string> text;
  std::shared_ptr<const std::string> payload;
};

/// A connected WebSocket client, as the hub sees it (no network types here).
class TelemetryClient {
 public:
  virtual ~TelemetryClient() = default;
  /// Called from any thread; must only queue (the session posts to its own strand).
  virtual void deliver(const TelemetryItem& item) = 0;
};

/// Shared state of the chat-multi pattern: the set of connected clients. Broadcasting copies
/// the client list under the lock and delivers outside it.
class TelemetryHub {
 public:
  void join(const std::shared_ptr<TelemetryClient>& c);
  void leave(TelemetryClient* c);
  void broadcast(const TelemetryItem& item);
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::unordered_map<TelemetryClient*, std::weak_ptr<TelemetryClient>> clients_;
};

}  // namespace dockpilot::server

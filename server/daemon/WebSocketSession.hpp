#pragma once

#include <deque>
#include <map>
#include <memory>
#include <string>

#include "daemon/Net.hpp"
#include "daemon/ServerContext.hpp"
#include "daemon/TelemetryHub.hpp"

namespace dockpilot::server {

/// One telemetry WebSocket client (chat-multi pattern): its own bounded send queue with exactly
/// one async write in flight. When the queue is full the oldest waiting message is dropped and
/// counted, so a slow client never slows the producer. Speaks the plain DockPilot protocol (JSON
/// text messages) or, when negotiated, the Foxglove WebSocket protocol v1. `Stream`: PlainStream
/// (ws://) or TlsStream (wss://, the HTTPS session's stream after its handshake); instantiated
/// for those two in WebSocketSession.cpp.
template <class Stream>
class WebSocketSession : public TelemetryClient,
                         public std::enable_shared_from_this<WebSocketSession<Stream>> {
 public:
  /// `stream`: the upgraded HTTP session's. `subprotocol`: the one selected in the handshake
  /// ("" / "dockpilot.telemetry.v1" / "foxglove.websocket.v1").
  WebSocketSession(Stream&& stream, ServerContext& ctx, std::string subprotocol);
  ~WebSocketSession() override;

  void run(http::request<http::string_body> req);
  void deliver(const TelemetryItem& item) override;

 private:
  struct Out {
    std::shared_ptr<const std::string> data;
    bool binary = false;
  };
  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t n);
  void enqueue(Out out);
  void do_write();
  void on_write(beast::error_code ec, std::size_t n);

  websocket::stream<Stream> ws_;
  beast::flat_buffer buffer_;
  ServerContext& ctx_;
  std::string subprotocol_;
  bool foxglove_ = false;
  bool joined_ = false;
  std::uint64_t id_ = 0;
  std::deque<Out> queue_;  // front is in flight while writing_
  bool writing_ = false;
  bool closed_ = false;
  std::map<std::uint32_t, Channel> subscriptions_;
};

}  // namespace dockpilot::server

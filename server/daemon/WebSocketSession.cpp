#include "daemon/WebSocketSession.hpp"

#include <spdlog/spdlog.h>

#include "daemon/Foxglove.hpp"
#include "daemon/Utf8.hpp"

namespace dockpilot::server {

template <class Stream>
WebSocketSession<Stream>::WebSocketSession(Stream&& stream, ServerContext& ctx,
                                           std::string subprotocol)
    : ws_(std::move(stream)), ctx_(ctx), subprotocol_(std::move(subprotocol)) {
  foxglove_ = subprotocol_ == foxglove::kSubprotocol;
  id_ = ctx_.next_session.fetch_add(1);
  ctx_.open_connections.fetch_add(1);  // the HttpSession handing the socket over gives its own up
}

template <class Stream>
WebSocketSession<Stream>::~WebSocketSession() {
  ctx_.open_connections.fetch_sub(1);
  ctx_.ws_sessions.fetch_sub(1);  // reserved by HttpSession::upgrade
  if (joined_) {
    ctx_.hub->leave(this);
    ctx_.metrics->ws_clients.fetch_sub(1);
    spdlog::info("ws {} closed", id_);
  }
}

template <class Stream>
void WebSocketSession<Stream>::run(http::request<http::string_body> req) {
  // The HTTP timeout no longer applies; the websocket stream has its own (ping-based) one.
  beast::get_lowest_layer(ws_).expires_never();
  if (ctx_.ws_send_buffer > 0) {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().set_option(
        net::socket_base::send_buffer_size(static_cast<int>(ctx_.ws_send_buffer)), ec);
    if (ec) spdlog::warn("ws {}: SO_SNDBUF: {}", id_, ec.message());
  }
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(
      websocket::stream_base::decorator([proto = subprotocol_](websocket::response_type& res) {
        res.set(http::field::server, "dockpilotd");
        if (!proto.empty()) res.set(http::field::sec_websocket_protocol, proto);
      }));
  ws_.read_message_max(64 * 1024);
  ws_.async_accept(
      req, beast::bind_front_handler(&WebSocketSession::on_accept, this->shared_from_this()));
}

template <class Stream>
void WebSocketSession<Stream>::on_accept(beast::error_code ec) {
  if (ec) {
    spdlog::warn("ws {} accept failed: {}", id_, ec.message());
    return;
  }
  joined_ = true;
  ctx_.metrics->ws_clients.fetch_add(1);
  spdlog::info("ws {} open ({})", id_, foxglove_ ? "foxglove" : "dockpilot");
  if (foxglove_) {
    enqueue({std::make_shared<const std::string>(
                 foxglove::server_info("dockpilotd-" + std::to_string(id_))),
             false});
    enqueue({std::make_shared<const std::string>(ctx_.foxglove_advertise), false});
  }
  ctx_.hub->join(this->shared_from_this());
  do_read();
}

template <class Stream>
void WebSocketSession<Stream>::do_read() {
  ws_.async_read(buffer_,
                 beast::bind_front_handler(&WebSocketSession::on_read, this->shared_from_this()));
}

template <class Stream>
void WebSocketSession<Stream>::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    // Closed or failed: the session ends when the last handler lets go.
    closed_ = true;
    return;
  }
  if (foxglove_) try {
      if (!ws_.got_text()) {
        enqueue({std::make_shared<const std::string>(
                     foxglove::status_error("client publishing is not supported")),
                 false});
      } else {
        auto err = foxglove::apply_client_message(beast::buffers_to_string(buffer_.data()),
                                                  subscriptions_);
        if (err)
          enqueue({std::make_shared<const std::string>(foxglove::status_error(*err)), false});
      }
    } catch (const std::exception& e) {
      // A client message never ends the daemon; the client gets an error status.
      spdlog::error("ws {}: client message failed: {}", id_, log_safe(e.what()));
      enqueue(
          {std::make_shared<const std::string>(foxglove::status_error("internal error")), false});
    }
  buffer_.consume(buffer_.size());
  do_read();
}

template <class Stream>
void WebSocketSession<Stream>::deliver(const TelemetryItem& item) {
  net::post(ws_.get_executor(), [self = this->shared_from_this(), item] {
    if (!self->foxglove_) {
      self->enqueue({item.text, false});
      return;
    }
    for (const auto& [sub, ch] : self->subscriptions_) {
      if (ch != item.channel) continue;
      self->enqueue({std::make_shared<const std::string>(
                         foxglove::message_data(sub, item.stamp_ns, *item.payload)),
                     true});
    }
  });
}

template <class Stream>
void WebSocketSession<Stream>::enqueue(Out out) {
  if (closed_) return;
  // Waiting messages (not counting the one being written) are bounded.
  const std::size_t waiting = queue_.size() - (writing_ ? 1 : 0);
  if (waiting >= ctx_.ws_queue_limit) {
    queue_.erase(queue_.begin() + (writing_ ? 1 : 0));
    ctx_.metrics->ws_messages_dropped.fetch_add(1);
  }
  queue_.push_back(std::move(out));
  if (!writing_) do_write();
}

template <class Stream>
void WebSocketSession<Stream>::do_write() {
  writing_ = true;
  ws_.binary(queue_.front().binary);
  ws_.async_write(net::buffer(*queue_.front().data),
                  beast::bind_front_handler(&WebSocketSession::on_write, this->shared_from_this()));
}

template <class Stream>
void WebSocketSession<Stream>::on_write(beast::error_code ec, std::size_t) {
  writing_ = false;
  if (ec) {
    closed_ = true;
    queue_.clear();
    return;
  }
  ctx_.metrics->ws_messages_sent.fetch_add(1, std::memory_order_relaxed);
  queue_.pop_front();
  if (!queue_.empty()) do_write();
}

template class WebSocketSession<PlainStream>;
template class WebSocketSession<TlsStream>;

}  // namespace dockpilot::server

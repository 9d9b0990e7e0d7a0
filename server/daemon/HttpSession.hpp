#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <type_traits>

#include "daemon/Net.hpp"
#include "daemon/ServerContext.hpp"

namespace dockpilot::server {

/// The router's view of a parsed request (the body is moved out). Free functions, so the fuzz
/// target (tests/fuzz) runs the same conversion as a connection.
Request to_request(http::request<http::string_body>& req, const std::string& remote);
/// The Beast response for a router Response.
http::response<http::string_body> to_beast(const Response& r, unsigned version, bool keep_alive);

/// One HTTP/1.1 connection (advanced-server-flex pattern): reads a request with a body limit and
/// a timeout, answers it through the Router, keeps the connection alive when asked, and hands a
/// WebSocket upgrade of /api/v1/telemetry to a WebSocketSession after checking the token.
/// `Stream` is PlainStream or TlsStream (HTTPS; the session does the server handshake first and
/// a TLS shutdown at the end). Instantiated for those two in HttpSession.cpp.
template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  static constexpr bool kTls = std::is_same_v<Stream, TlsStream>;
  /// Takes over the place in ctx.open_connections the Listener reserved (given back here).
  /// `buffer`: bytes already read from the connection (the TLS detection's).
  HttpSession(Stream&& stream, ServerContext& ctx, beast::flat_buffer&& buffer = {});
  ~HttpSession();
  void run();

 private:
  void on_handshake(beast::error_code ec, std::size_t used);
  void do_read();
  void on_read(beast::error_code ec, std::size_t n);
  void handle_request(http::request<http::string_body>&& req);
  void upgrade(http::request<http::string_body>&& req);
  void send(http::response<http::string_body>&& res, bool close);
  void on_write(bool close, beast::error_code ec, std::size_t n);
  void do_close();
  void drain();
  void log(const std::string& method, const std::string& target, int status, std::size_t bytes);

  Stream stream_;
  beast::flat_buffer buffer_;
  ServerContext& ctx_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<http::response<http::string_body>> res_;
  std::chrono::steady_clock::time_point t0_;
  std::string remote_;
  bool unread_ = false;  ///< the request was not read to its end (answered with an error)
};

/// Accepts connections and starts a session for each (each on its own strand). With a TLS
/// context every connection must be TLS: the first bytes are inspected (Beast's
/// async_detect_ssl); a TLS ClientHello goes on to an HttpSession<TlsStream>, anything else is
/// answered 400 https_required and closed without being routed.
class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Binds and listens; throws std::runtime_error saying what failed. `tls` (may be null: plain
  /// HTTP) must outlive the listener and its sessions.
  Listener(net::io_context& ioc, const tcp::endpoint& endpoint, ServerContext& ctx,
           ssl::context* tls = nullptr);
  void run();
  void stop();
  unsigned short port() const;

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);

  net::io_context& ioc_;
  tcp::acceptor acceptor_;
  ServerContext& ctx_;
  ssl::context* tls_;
};

}  // namespace dockpilot::server

#include "daemon/HttpSession.hpp"

#include <spdlog/spdlog.h>

#include "daemon/Foxglove.hpp"
#include "daemon/Utf8.hpp"
#include "daemon/WebSocketSession.hpp"

namespace dockpilot::server {

static constexpr const char* kTelemetryPath = "/api/v1/telemetry";
static constexpr const char* kPlainSubprotocol = "dockpilot.telemetry.v1";

template <class Stream>
HttpSession<Stream>::HttpSession(Stream&& stream, ServerContext& ctx, beast::flat_buffer&& buffer)
    : stream_(std::move(stream)), buffer_(std::move(buffer)), ctx_(ctx) {
  beast::error_code ec;
  auto ep = beast::get_lowest_layer(stream_).socket().remote_endpoint(ec);
  if (!ec) remote_ = ep.address().to_string() + ":" + std::to_string(ep.port());
}

template <class Stream>
HttpSession<Stream>::~HttpSession() {
  ctx_.open_connections.fetch_sub(1);
}

static std::chrono::milliseconds timeout_of(const ServerContext& ctx) {
  return std::chrono::milliseconds(static_cast<long long>(ctx.timeout_s * 1000));
}

namespace {

/// A connection refused before any request is parsed: a connection beyond http/max_connections
/// (503), plain HTTP to the TLS listener (400). The answer is written at once in plain text and
/// the connection closed; what the client sent is read and dropped until it closes (or 2 s
/// pass), so that the close does not reset the connection before the client has read the answer.
class RefusedConnection : public std::enable_shared_from_this<RefusedConnection> {
 public:
  RefusedConnection(beast::tcp_stream&& stream, std::string response)
      : stream_(std::move(stream)), response_(std::move(response)) {}
  /// The full HTTP/1.1 response text of a refusal.
  static std::string response(int status, const std::string& error, const std::string& message,
                              const std::string& extra_headers = "") {
    const std::string body =
        dump_json({{"status", status}, {"error", error}, {"message", message}});
    return "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) +
           "\r\nServer: dockpilotd\r\nContent-Type: application/json\r\n" + extra_headers +
           "Connection: close\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" +
           body;
  }
  void run() {
    stream_.expires_after(std::chrono::seconds(2));
    net::async_write(stream_, net::buffer(response_),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return;
                       beast::error_code e;
                       self->stream_.socket().shutdown(tcp::socket::shutdown_send, e);
                       self->drain();
                     });
  }

 private:
  void drain() {
    stream_.async_read_some(net::buffer(buf_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t) {
                              if (!ec) self->drain();
                            });
  }
  beast::tcp_stream stream_;
  std::string response_;
  char buf_[1024];
};

/// The first bytes of a connection to the TLS listener: a TLS ClientHello goes on to an HTTPS
/// session (with the bytes read so far), anything else is answered 400 and closed, so that a
/// token sent in plain text by mistake is never acted on. Holds the connection's place in
/// ctx.open_connections until it hands the connection over.
class TlsDetector : public std::enable_shared_from_this<TlsDetector> {
 public:
  TlsDetector(tcp::socket&& socket, ServerContext& ctx, ssl::context& tls)
      : stream_(std::move(socket)), ctx_(ctx), tls_(tls) {}
  ~TlsDetector() {
    if (!handed_over_) ctx_.open_connections.fetch_sub(1);
  }
  void run() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      self->stream_.expires_after(timeout_of(self->ctx_));
      beast::async_detect_ssl(self->stream_, self->buffer_,
                              beast::bind_front_handler(&TlsDetector::on_detect, self));
    });
  }

 private:
  void on_detect(beast::error_code ec, bool is_tls) {
    if (ec) return;  // closed or timed out before saying anything
    if (is_tls) {
      handed_over_ = true;
      std::make_shared<HttpSession<TlsStream>>(TlsStream(std::move(stream_), tls_), ctx_,
                                               std::move(buffer_))
          ->run();
      return;
    }
    ctx_.metrics->tls_plain_refused.fetch_add(1);
    beast::error_code e;
    auto ep = stream_.socket().remote_endpoint(e);
    spdlog::info("{}: plain HTTP to the TLS listener: 400 https_required",
                 e ? std::string("-") : ep.address().to_string() + ":" + std::to_string(ep.port()));
    std::make_shared<RefusedConnection>(
        std::move(stream_),
        RefusedConnection::response(400, "https_required",
                                    "this daemon serves HTTPS and WSS only (http/tls): use "
                                    "https:// or wss://; the request was not read"))
        ->run();
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  ServerContext& ctx_;
  ssl::context& tls_;
  bool handed_over_ = false;
};

}  // namespace

template <class Stream>
void HttpSession<Stream>::run() {
  if constexpr (kTls) {
    // On the connection's strand already (the TlsDetector's handler).
    beast::get_lowest_layer(stream_).expires_after(timeout_of(ctx_));
    stream_.async_handshake(
        ssl::stream_base::server, buffer_.data(),
        beast::bind_front_handler(&HttpSession::on_handshake, this->shared_from_this()));
  } else {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::do_read, this->shared_from_this()));
  }
}

template <class Stream>
void HttpSession<Stream>::on_handshake(beast::error_code ec, std::size_t used) {
  if (ec) {
    // An untrusted certificate on the client's side, a scanner, a timeout: nothing was served.
    ctx_.metrics->tls_handshake_failures.fetch_add(1);
    spdlog::info("{}: TLS handshake failed: {}", remote_, log_safe(ec.message()));
    return;
  }
  buffer_.consume(used);  // the ClientHello bytes the detection had read
  do_read();
}

template <class Stream>
void HttpSession<Stream>::do_read() {
  parser_.emplace();
  parser_->body_limit(ctx_.body_limit);
  parser_->header_limit(16 * 1024);
  beast::get_lowest_layer(stream_).expires_after(timeout_of(ctx_));
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, this->shared_from_this()));
}

Request to_request(http::request<http::string_body>& req, const std::string& remote) {
  Request r;
  r.method = std::string(req.method_string());
  r.target = std::string(req.target());
  r.authorization = std::string(req[http::field::authorization]);
  r.content_type = std::string(req[http::field::content_type]);
  r.if_none_match = std::string(req[http::field::if_none_match]);
  r.body = std::move(req.body());
  r.remote = remote;
  return r;
}

http::response<http::string_body> to_beast(const Response& r, unsigned version, bool keep_alive) {
  http::response<http::string_body> res{static_cast<http::status>(r.status), version};
  res.set(http::field::server, "dockpilotd");
  res.set(http::field::content_type, r.content_type);
  for (const auto& [k, v] : r.headers) res.set(k, v);
  res.keep_alive(keep_alive);
  res.body() = r.body;
  res.prepare_payload();
  return res;
}

template <class Stream>
void HttpSession<Stream>::log(const std::string& method, const std::string& target, int status,
                              std::size_t bytes) {
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  ctx_.metrics->http_seconds.observe(ms / 1000.0);
  const int cls = status / 100;
  ctx_.metrics->http_by_class[cls >= 1 && cls <= 5 ? cls : 0].fetch_add(1,
                                                                        std::memory_order_relaxed);
  spdlog::info("{} {} {} {} {}B {:.2f}ms", remote_, log_safe(method),
               log_safe(redact_target(target)), status, bytes, ms);
}

template <class Stream>
void HttpSession<Stream>::on_read(beast::error_code ec, std::size_t) {
  t0_ = std::chrono::steady_clock::now();
  if (ec == http::error::end_of_stream) return do_close();
  if (ec == beast::error::timeout || ec == net::error::operation_aborted ||
      ec == net::error::connection_reset || ec == net::error::eof ||
      ec == ssl::error::stream_truncated) {
    // Gone or silent: a TLS shutdown would only wait for it; a plain one costs nothing.
    if constexpr (!kTls) do_close();
    return;
  }
  // After these answers the client may still be sending the rest of its request: the close
  // reads and drops it first (do_close), so that the unread bytes do not reset the connection
  // before the client has read the answer.
  if (ec) unread_ = true;
  if (ec == http::error::body_limit) {
    auto r = error_response(413, "payload_too_large",
                            "request body exceeds " + std::to_string(ctx_.body_limit) + " bytes");
    log("-", "-", 413, r.body.size());
    return send(to_beast(r, 11, false), true);
  }
  if (ec) {
    auto r = error_response(400, "bad_request", "cannot parse the HTTP request: " + ec.message());
    log("-", "-", 400, r.body.size());
    return send(to_beast(r, 11, false), true);
  }
  // Last resort: whatever a request throws outside the router's own guard (building the
  // response, the upgrade, logging) answers 500 and closes this connection; the daemon lives on.
  try {
    handle_request(parser_->release());
  } catch (const std::exception& e) {
    spdlog::error("{}: request failed: {}", remote_, log_safe(e.what()));
    send(to_beast(error_response(500, "internal", "internal error"), 11, false), true);
  } catch (...) {
    spdlog::error("{}: request failed with a non-standard exception", remote_);
    send(to_beast(error_response(500, "internal", "internal error"), 11, false), true);
  }
}

template <class Stream>
void HttpSession<Stream>::handle_request(http::request<http::string_body>&& req) {
  if (websocket::is_upgrade(req)) return upgrade(std::move(req));

  Request r = to_request(req, remote_);
  Response out;
  if (!parse_target(r.target, r.path, r.query)) {
    out = error_response(400, "bad_request", "malformed request target");
  } else {
    out = ctx_.router->handle(r);
  }
  log(r.method, r.target, out.status, out.body.size());
  const bool keep = req.keep_alive();
  auto res = to_beast(out, req.version(), keep);
  if (r.method == "HEAD") res.body().clear();
  send(std::move(res), !keep);
}

template <class Stream>
void HttpSession<Stream>::upgrade(http::request<http::string_body>&& req) {
  Request r;
  r.method = "GET";
  r.target = std::string(req.target());
  std::string protocols(req[http::field::sec_websocket_protocol]);
  if (!parse_target(r.target, r.path, r.query) || r.path != kTelemetryPath) {
    auto res =
        error_response(404, "not_found", "WebSocket endpoint is " + std::string(kTelemetryPath));
    log("WS", r.target, 404, res.body.size());
    return send(to_beast(res, req.version(), false), true);
  }
  // Token: Authorization header, ?token= (browsers), or a "bearer.<token>" subprotocol.
  std::optional<Principal> who;
  std::string header(req[http::field::authorization]);
  std::string query_token = r.query_or("token", "");
  std::string proto_token = token_from_subprotocols(protocols);
  if (!header.empty())
    who = ctx_.auth->authenticate_header(header);
  else if (!query_token.empty())
    who = ctx_.auth->authenticate_token(query_token);
  else if (!proto_token.empty())
    who = ctx_.auth->authenticate_token(proto_token);
  if (!who) {
    const bool missing = header.empty() && query_token.empty() && proto_token.empty();
    auto res = error_response(401, "unauthorized",
                              missing ? "missing bearer token" : "invalid bearer token");
    res.headers.emplace_back("WWW-Authenticate", "Bearer");
    log("WS", r.target, 401, res.body.size());
    return send(to_beast(res, req.version(), false), true);
  }
  // A place among the telemetry clients, handed to the WebSocketSession (which gives it back).
  if (ctx_.ws_sessions.fetch_add(1) >= ctx_.max_ws_clients) {
    ctx_.ws_sessions.fetch_sub(1);
    ctx_.metrics->refused_ws_clients.fetch_add(1);
    auto res = error_response(503, "too_many_clients",
                              "at most " + std::to_string(ctx_.max_ws_clients) +
                                  " telemetry clients at once (telemetry/max_clients)");
    res.headers.emplace_back("Retry-After", "5");
    log("WS", r.target, 503, res.body.size());
    return send(to_beast(res, req.version(), false), true);
  }
  std::string selected;
  if (offers_subprotocol(protocols, foxglove::kSubprotocol))
    selected = foxglove::kSubprotocol;
  else if (offers_subprotocol(protocols, kPlainSubprotocol))
    selected = kPlainSubprotocol;
  log("WS", r.target, 101, 0);
  // The stream (TLS state included) moves to the WebSocket session; nothing here touches it again.
  std::make_shared<WebSocketSession<Stream>>(std::move(stream_), ctx_, selected)
      ->run(std::move(req));
}

template <class Stream>
void HttpSession<Stream>::send(http::response<http::string_body>&& res, bool close) {
  res_ = std::make_shared<http::response<http::string_body>>(std::move(res));
  beast::get_lowest_layer(stream_).expires_after(timeout_of(ctx_));
  http::async_write(
      stream_, *res_,
      beast::bind_front_handler(&HttpSession::on_write, this->shared_from_this(), close));
}

template <class Stream>
void HttpSession<Stream>::on_write(bool close, beast::error_code ec, std::size_t) {
  res_.reset();
  if (ec) {
    if constexpr (!kTls) do_close();
    return;
  }
  if (close) return do_close();
  do_read();
}

template <class Stream>
void HttpSession<Stream>::do_close() {
  if constexpr (kTls) {
    if (unread_) return drain();
    // close_notify, bounded by the timeout; the socket closes with the session either way.
    beast::get_lowest_layer(stream_).expires_after(timeout_of(ctx_));
    stream_.async_shutdown([self = this->shared_from_this()](beast::error_code) {});
  } else {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }
}

template <class Stream>
void HttpSession<Stream>::drain() {
  // Until the client closes (having read the answer), at most 2 s; then the socket closes.
  beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(2));
  buffer_.clear();
  stream_.async_read_some(buffer_.prepare(4096),
                          [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
                            if (!ec) self->drain();
                          });
}

template class HttpSession<PlainStream>;
template class HttpSession<TlsStream>;

Listener::Listener(net::io_context& ioc, const tcp::endpoint& endpoint, ServerContext& ctx,
                   ssl::context* tls)
    : ioc_(ioc), acceptor_(net::make_strand(ioc)), ctx_(ctx), tls_(tls) {
  beast::error_code ec;
  auto fail = [&](const char* what) {
    throw std::runtime_error(std::string("listen on ") + endpoint.address().to_string() + ":" +
                             std::to_string(endpoint.port()) + ": " + what + ": " + ec.message());
  };
  acceptor_.open(endpoint.protocol(), ec);
  if (ec) fail("open");
  acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (ec) fail("set_option");
  acceptor_.bind(endpoint, ec);
  if (ec) fail("bind");
  acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) fail("listen");
}

unsigned short Listener::port() const {
  return acceptor_.local_endpoint().port();
}

void Listener::run() {
  do_accept();
}

void Listener::stop() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ec;
    self->acceptor_.close(ec);
  });
}

void Listener::do_accept() {
  acceptor_.async_accept(net::make_strand(ioc_),
                         beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted) return;
  if (ec) {
    spdlog::warn("accept: {}", ec.message());
  } else if (ctx_.open_connections.fetch_add(1) >= ctx_.max_connections) {
    ctx_.open_connections.fetch_sub(1);
    ctx_.metrics->refused_connections.fetch_add(1);
    // In plain text even on the TLS listener: a TLS client then sees a failed handshake.
    std::make_shared<RefusedConnection>(
        beast::tcp_stream(std::move(socket)),
        RefusedConnection::response(503, "too_many_connections",
                                    "the daemon serves at most " +
                                        std::to_string(ctx_.max_connections) +
                                        " connections at once (http/max_connections); try "
                                        "again shortly",
                                    "Retry-After: 1\r\n"))
        ->run();
  } else if (tls_) {
    std::make_shared<TlsDetector>(std::move(socket), ctx_, *tls_)->run();  // takes over the place
  } else {
    std::make_shared<HttpSession<PlainStream>>(PlainStream(std::move(socket)), ctx_)
        ->run();  // takes over the place
  }
  if (acceptor_.is_open()) do_accept();
}

}  // namespace dockpilot::server

#include "Harness.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

#include "../TestTls.hpp"
#include "Eventually.hpp"

namespace dockpilot::it {

namespace beast = boost::beast;
namespace http_ns = boost::beast::http;
namespace websocket = boost::beast::websocket;
namespace net = boost::asio;
namespace ssl = net::ssl;
using tcp = net::ip::tcp;
using nlohmann::json;

// Ports of running TLS daemons -> the certificate their clients trust.
static std::mutex tls_mutex;
static std::map<unsigned short, std::string> tls_ports;

static std::optional<std::string> tls_ca(unsigned short port) {
  std::lock_guard lock(tls_mutex);
  auto it = tls_ports.find(port);
  if (it == tls_ports.end()) return std::nullopt;
  return it->second;
}

json with_tls(json config, const std::filesystem::path& dir) {
  const auto files = server::test::make_self_signed(dir);
  config["http"]["tls"] = {{"certificate", files.certificate}, {"private_key", files.private_key}};
  return config;
}

json test_config(const std::filesystem::path& dir, Transport t) {
  json j = test_config(dir);
  return t == Transport::Tls ? with_tls(j, dir) : j;
}

json test_config(const std::filesystem::path& dir) {
  json j = server::test::config_json(dir);
  j["db"] = (dir / "it.db").string();
  j.merge_patch({{"log_level", "info"},
                 {"http", {{"body_limit_bytes", 65536}, {"timeout_s", 10}, {"io_threads", 2}}},
                 {"telemetry", {{"rate_hz", 20}, {"store_flush_interval_s", 0.1}}},
                 {"control", {{"reverse_speed", 0.8}, {"decel", 0.8}}}});
  return j;
}

json wait_plan(unsigned short port, const std::string& id, std::chrono::milliseconds timeout) {
  json p = test::eventually_value(
      [&] { return http(port, "GET", "/api/v1/plans/" + id).json(); },
      [](const json& j) { return j["status"] != "queued" && j["status"] != "running"; }, timeout);
  if (p["status"] == "queued" || p["status"] == "running") return nullptr;
  return p;
}

std::string plan_scenario(unsigned short port, const json& scenario, const std::string& planner,
                          std::chrono::milliseconds timeout) {
  auto sc = http(port, "POST", "/api/v1/scenarios", scenario.dump());
  EXPECT_EQ(sc.status, 201) << sc.body;
  auto pl = http(port, "POST", "/api/v1/plans",
                 json{{"scenario_id", sc.json()["id"]}, {"planner", planner}, {"seed", 1}}.dump());
  EXPECT_EQ(pl.status, 202) << pl.body;
  const std::string id = pl.json()["id"];
  const json p = wait_plan(port, id, timeout);
  EXPECT_EQ(p["status"], "succeeded") << p.dump().substr(0, 2000);
  return id;
}

std::string direct_plan(unsigned short port, double start_x) {
  return plan_scenario(port, dock_scenario(start_x), "direct");
}

json wait_run(unsigned short port, const std::string& id, std::chrono::milliseconds timeout,
              const std::function<bool(const json&)>& pred) {
  return test::eventually_value([&] { return http(port, "GET", "/api/v1/runs/" + id).json(); },
                                pred, timeout, std::chrono::milliseconds(20));
}

json wait_run_end(unsigned short port, const std::string& id, std::chrono::milliseconds timeout) {
  return wait_run(port, id, timeout, [](const json& r) { return r["status"] != "active"; });
}

static pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv;
    std::string bin = DOCKPILOTD;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

static std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Daemon::Daemon(const std::filesystem::path& dir, const json& config) {
  const std::string cfg = server::test::write_config(dir, config);
  const auto port_file = dir / "port";
  std::filesystem::remove(port_file);
  log_path_ = dir / ("daemon-" + std::to_string(std::random_device{}()) + ".log");
  pid_ = spawn({"--config", cfg, "--listen", "127.0.0.1:0", "--port-file", port_file.string()},
               log_path_);
  const bool listening = test::eventually(
      [&] {
        if (std::filesystem::exists(port_file)) {
          std::ifstream in(port_file);
          int p = 0;
          in >> p;
          if (p > 0) {
            port_ = static_cast<unsigned short>(p);
            return true;
          }
        }
        int status = 0;
        if (waitpid(pid_, &status, WNOHANG) == pid_) {
          reaped_ = true;
          throw std::runtime_error("dockpilotd exited during start-up:\n" + log());
        }
        return false;
      },
      std::chrono::seconds(20), std::chrono::milliseconds(20));
  if (listening) {
    const json cert = config.value(json::json_pointer("/http/tls/certificate"), json());
    if (cert.is_string()) {
      std::lock_guard lock(tls_mutex);
      tls_ports[port_] = cert.get<std::string>();
    }
    return;
  }
  throw std::runtime_error("dockpilotd did not start listening:\n" + log());
}

Daemon::~Daemon() {
  {
    std::lock_guard lock(tls_mutex);
    tls_ports.erase(port_);
  }
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

void Daemon::signal(int sig) {
  ::kill(pid_, sig);
}

int Daemon::wait(std::chrono::milliseconds timeout) {
  int status = 0;
  if (!test::eventually([&] { return waitpid(pid_, &status, WNOHANG) == pid_; }, timeout))
    return -1;
  reaped_ = true;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string Daemon::log() const {
  return slurp(log_path_);
}

std::pair<int, std::string> run_daemon_once(const std::vector<std::string>& args) {
  TempDir d;
  auto log = d.path / "out.log";
  pid_t pid = spawn(args, log);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(log)};
}

static void set_timeout(tcp::socket& s, int ms) {
  timeval tv{ms / 1000, (ms % 1000) * 1000};
  setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(s.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

/// A client connection: TCP, with TLS on top for a TLS daemon's port (unless `plain`).
struct Conn {
  net::io_context ioc;
  tcp::socket sock{ioc};
  std::optional<ssl::context> ctx;
  std::optional<ssl::stream<tcp::socket&>> tls;

  Conn(unsigned short port, bool plain = false) {
    sock.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    set_timeout(sock, 10000);
    if (auto ca = plain ? std::nullopt : tls_ca(port)) {
      ctx.emplace(ssl::context::tls_client);
      ctx->load_verify_file(*ca);
      ctx->set_verify_mode(ssl::verify_peer);
      tls.emplace(sock, *ctx);
      tls->set_verify_callback(ssl::host_name_verification("127.0.0.1"));
      tls->handshake(ssl::stream_base::client);
    }
  }
  /// f(the stream to talk HTTP over).
  template <class F>
  decltype(auto) with(F&& f) {
    if (tls) return f(*tls);
    return f(sock);
  }
};

static HttpResult to_result(http_ns::response<http_ns::string_body>& res) {
  HttpResult r;
  r.status = static_cast<int>(res.result_int());
  r.body = res.body();
  for (const auto& f : res) r.headers[std::string(f.name_string())] = std::string(f.value());
  return r;
}

static HttpResult request_on(Conn& conn, const std::string& method, const std::string& target,
                             const std::string& body, const std::string& token) {
  http_ns::request<http_ns::string_body> req{http_ns::string_to_verb(method), target, 11};
  req.set(http_ns::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http_ns::field::authorization, "Bearer " + token);
  if (!body.empty()) req.set(http_ns::field::content_type, "application/json");
  req.body() = body;
  req.prepare_payload();
  req.keep_alive(false);
  return conn.with([&](auto& stream) {
    http_ns::write(stream, req);
    beast::flat_buffer buf;
    http_ns::response_parser<http_ns::string_body> parser;
    parser.body_limit(64 * 1024 * 1024);
    beast::error_code ec;
    http_ns::read(stream, buf, parser, ec);
    // A TLS server that closes without close_notify after the answer: the answer is complete.
    if (ec && ec != http_ns::error::end_of_stream &&
        !(ec == ssl::error::stream_truncated && parser.is_done()))
      throw std::runtime_error(method + " " + target + ": " + ec.message());
    auto res = parser.release();
    return to_result(res);
  });
}

HttpResult http(unsigned short port, const std::string& method, const std::string& target,
                const std::string& body, const std::string& token) {
  Conn conn(port);
  return request_on(conn, method, target, body, token);
}

HttpResult http_plain(unsigned short port, const std::string& method, const std::string& target,
                      const std::string& body, const std::string& token) {
  Conn conn(port, true);
  return request_on(conn, method, target, body, token);
}

std::vector<HttpResult> http_keep_alive(unsigned short port, const std::string& target, int n,
                                        const std::string& token) {
  Conn conn(port);
  std::vector<HttpResult> out;
  beast::flat_buffer buf;
  for (int i = 0; i < n; ++i) {
    http_ns::request<http_ns::string_body> req{http_ns::verb::get, target, 11};
    req.set(http_ns::field::host, "127.0.0.1");
    if (!token.empty()) req.set(http_ns::field::authorization, "Bearer " + token);
    req.keep_alive(true);
    conn.with([&](auto& stream) {
      http_ns::write(stream, req);
      http_ns::response<http_ns::string_body> res;
      http_ns::read(stream, buf, res);
      out.push_back(to_result(res));
    });
  }
  return out;
}

struct WsClient::Impl {
  net::io_context ioc;
  std::optional<ssl::context> ctx;
  std::optional<websocket::stream<tcp::socket>> plain;
  std::optional<websocket::stream<ssl::stream<tcp::socket>>> tls;
  std::string selected;
  beast::flat_buffer buf;
  template <class F>
  decltype(auto) with(F&& f) {
    if (tls) return f(*tls);
    return f(*plain);
  }
};

template <class Ws>
static void ws_connect(Ws& ws, unsigned short port, const std::string& target,
                       const std::string& auth, const std::vector<std::string>& protos,
                       std::string& selected, int receive_buffer_bytes) {
  tcp::socket& sock = beast::get_lowest_layer(ws);
  sock.open(tcp::v4());
  if (receive_buffer_bytes > 0)
    sock.set_option(net::socket_base::receive_buffer_size(receive_buffer_bytes));
  sock.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  set_timeout(sock, 10000);
  if constexpr (!std::is_same_v<Ws, websocket::stream<tcp::socket>>) {
    ws.next_layer().set_verify_callback(ssl::host_name_verification("127.0.0.1"));
    ws.next_layer().handshake(ssl::stream_base::client);
  }
  std::string joined;
  for (const auto& p : protos) joined += (joined.empty() ? "" : ", ") + p;
  ws.set_option(websocket::stream_base::decorator([auth, joined](websocket::request_type& req) {
    if (!auth.empty()) req.set(http_ns::field::authorization, auth);
    if (!joined.empty()) req.set(http_ns::field::sec_websocket_protocol, joined);
  }));
  websocket::response_type res;
  beast::error_code ec;
  ws.handshake(res, "127.0.0.1", target, ec);
  if (ec) throw std::runtime_error("ws handshake: " + std::to_string(res.result_int()));
  selected = std::string(res[http_ns::field::sec_websocket_protocol]);
}

WsClient::WsClient(unsigned short port, const std::string& target, const std::string& auth_header,
                   const std::vector<std::string>& subprotocols, int receive_buffer_bytes)
    : impl_(std::make_unique<Impl>()) {
  if (auto ca = tls_ca(port)) {
    impl_->ctx.emplace(ssl::context::tls_client);
    impl_->ctx->load_verify_file(*ca);
    impl_->ctx->set_verify_mode(ssl::verify_peer);
    impl_->tls.emplace(impl_->ioc, *impl_->ctx);
  } else {
    impl_->plain.emplace(impl_->ioc);
  }
  impl_->with([&](auto& ws) {
    ws_connect(ws, port, target, auth_header, subprotocols, impl_->selected, receive_buffer_bytes);
  });
}

WsClient::~WsClient() {
  impl_->with([](auto& ws) {
    beast::error_code ec;
    beast::get_lowest_layer(ws).shutdown(tcp::socket::shutdown_both, ec);
  });
}

std::string WsClient::subprotocol() const {
  return impl_->selected;
}

std::optional<WsClient::Message> WsClient::read(std::chrono::milliseconds timeout) {
  return impl_->with([&](auto& ws) -> std::optional<Message> {
    set_timeout(beast::get_lowest_layer(ws), static_cast<int>(timeout.count()));
    beast::error_code ec;
    impl_->buf.clear();
    ws.read(impl_->buf, ec);
    if (ec) return std::nullopt;
    Message m;
    m.binary = ws.got_binary();
    m.data = beast::buffers_to_string(impl_->buf.data());
    return m;
  });
}

void WsClient::write_text(const std::string& text) {
  impl_->with([&](auto& ws) {
    ws.text(true);
    ws.write(net::buffer(text));
  });
}

int ws_handshake_status(unsigned short port, const std::string& target,
                        const std::string& auth_header) {
  // A plain HTTP upgrade request, so a refusal's status line is read as such.
  Conn conn(port);
  http_ns::request<http_ns::empty_body> req{http_ns::verb::get, target, 11};
  req.set(http_ns::field::host, "127.0.0.1");
  req.set(http_ns::field::connection, "Upgrade");
  req.set(http_ns::field::upgrade, "websocket");
  req.set(http_ns::field::sec_websocket_version, "13");
  req.set(http_ns::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
  if (!auth_header.empty()) req.set(http_ns::field::authorization, auth_header);
  return conn.with([&](auto& stream) {
    http_ns::write(stream, req);
    beast::flat_buffer buf;
    http_ns::response_parser<http_ns::string_body> parser;
    parser.skip(false);
    beast::error_code ec;
    http_ns::read_header(stream, buf, parser, ec);
    if (ec) throw std::runtime_error("upgrade " + target + ": " + ec.message());
    return static_cast<int>(parser.get().result_int());
  });
}

}  // namespace dockpilot::it

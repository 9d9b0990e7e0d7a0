#pragma once

// Test harness for daemon_integration_tests: starts the real dockpilotd binary and talks HTTP
// and WebSocket to it over loopback (Beast client, compiled in Harness.cpp only).
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../DaemonTestConfig.hpp"

namespace dockpilot::it {

inline const char* kOperator = server::test::kOperatorToken;
inline const char* kViewer = server::test::kViewerToken;

using server::test::dock_scenario;
using server::test::TempDir;

/// How a test talks to the daemon: plain HTTP and WebSocket, or HTTPS and WSS.
enum class Transport { Plain, Tls };
inline const char* transport_name(Transport t) {
  return t == Transport::Tls ? "tls" : "plain";
}

/// `config` with http/tls naming a fresh self-signed certificate and key (TestTls.hpp) written
/// into `dir`. A Daemon started with such a configuration registers its port: every client
/// function below then speaks HTTPS/WSS to it, trusting only that certificate and checking that
/// it names 127.0.0.1.
nlohmann::json with_tls(nlohmann::json config, const std::filesystem::path& dir);
/// test_config(dir), with TLS when `t` is Transport::Tls.
nlohmann::json test_config(const std::filesystem::path& dir, Transport t);

/// The shared test configuration (DaemonTestConfig.hpp) for a real daemon: its own log level,
/// HTTP limits, 20 Hz telemetry, reverse cruise 0.8 m/s and stop deceleration 0.8 m/s^2.
nlohmann::json test_config(const std::filesystem::path& dir);

/// Polls GET /api/v1/plans/{id} until the job is no longer queued or running (null after
/// `timeout`).
nlohmann::json wait_plan(unsigned short port, const std::string& id,
                         std::chrono::milliseconds timeout = std::chrono::seconds(5));

/// Stores `scenario`, plans it with `planner` (seed 1) and waits up to `timeout` for the job,
/// expecting each step to succeed (gtest EXPECTs). Returns the plan id.
std::string plan_scenario(unsigned short port, const nlohmann::json& scenario,
                          const std::string& planner,
                          std::chrono::milliseconds timeout = std::chrono::seconds(5));
/// dock_scenario(start_x) planned by the "direct" planner: a straight reverse into slot A.
std::string direct_plan(unsigned short port, double start_x);

/// Polls GET /api/v1/runs/{id} every 20 ms until pred(run) or `timeout`; the last document read.
nlohmann::json wait_run(unsigned short port, const std::string& id,
                        std::chrono::milliseconds timeout,
                        const std::function<bool(const nlohmann::json&)>& pred);
/// wait_run until the run is no longer active.
nlohmann::json wait_run_end(unsigned short port, const std::string& id,
                            std::chrono::milliseconds timeout);

/// One dockpilotd process on 127.0.0.1 with an OS-chosen port.
class Daemon {
 public:
  /// Writes `config` to dir/config.json, starts the binary, waits until it listens.
  /// Throws std::runtime_error (with the daemon's log) when it does not come up.
  Daemon(const std::filesystem::path& dir, const nlohmann::json& config);
  ~Daemon();  // SIGKILL if still running

  unsigned short port() const { return port_; }
  int pid() const { return pid_; }
  void signal(int sig);
  /// Waits for exit; returns the exit code, or 128 + signal number. -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  std::string log() const;

 private:
  int pid_ = -1;
  unsigned short port_ = 0;
  std::filesystem::path log_path_;
  bool reaped_ = false;
};

/// Runs dockpilotd with arguments and returns (exit code, stderr+stdout) - for start-up errors.
std::pair<int, std::string> run_daemon_once(const std::vector<std::string>& args);

struct HttpResult {
  int status = 0;
  std::string body;
  std::map<std::string, std::string> headers;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
};

/// One HTTP/1.1 request on a fresh connection (HTTPS to a TLS daemon's port). token "" = no
/// Authorization header.
HttpResult http(unsigned short port, const std::string& method, const std::string& target,
                const std::string& body = "", const std::string& token = kOperator);
/// The same request in plain HTTP whatever the port serves (a TLS daemon refuses it).
HttpResult http_plain(unsigned short port, const std::string& method, const std::string& target,
                      const std::string& body = "", const std::string& token = kOperator);
/// Two requests on one keep-alive connection; returns both results.
std::vector<HttpResult> http_keep_alive(unsigned short port, const std::string& target, int n,
                                        const std::string& token = kOperator);

/// A WebSocket client with a receive timeout.
class WsClient {
 public:
  struct Message {
    bool binary = false;
    std::string data;
  };
  /// Handshake on `target`; throws std::runtime_error with the HTTP status on refusal.
  /// receive_buffer_bytes > 0 sets SO_RCVBUF before connecting (a slow client's small window).
  WsClient(unsigned short port, const std::string& target, const std::string& auth_header = "",
           const std::vector<std::string>& subprotocols = {}, int receive_buffer_bytes = 0);
  ~WsClient();
  /// The subprotocol the server selected ("" when none).
  std::string subprotocol() const;
  std::optional<Message> read(std::chrono::milliseconds timeout);
  void write_text(const std::string& text);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Status of a refused WebSocket handshake (e.g. 401), or 101 if it was accepted.
int ws_handshake_status(unsigned short port, const std::string& target,
                        const std::string& auth_header = "");

}  // namespace dockpilot::it

#include "daemon/Server.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

#include "daemon/App.hpp"
#include "daemon/HttpSession.hpp"
#include "daemon/Tls.hpp"
#include "daemon/Utf8.hpp"

namespace dockpilot::server {

static void write_port_file(const std::string& path, unsigned short port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << port << "\n";
    if (!out) throw std::runtime_error("--port-file: cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

int run_daemon(const Config& config) {
  App app(config);
  // Declared before the io_context, so it outlives the handlers destroyed with it (a
  // WebSocketSession's destructor leaves ctx.hub and counts in ctx.metrics).
  ServerContext ctx;
  ctx.router = &app.router();
  ctx.auth = &app.auth();
  ctx.metrics = &app.metrics();
  ctx.hub = &app.hub();
  ctx.body_limit = config.body_limit;
  ctx.timeout_s = config.http_timeout_s;
  ctx.ws_queue_limit = config.ws_queue_limit;
  ctx.ws_send_buffer = config.ws_send_buffer;
  ctx.foxglove_advertise = app.foxglove_advertise();
  ctx.max_connections = config.max_connections;
  ctx.max_ws_clients = config.ws_max_clients;
  // HTTPS and WSS (http/tls): loaded before anything listens, a bad file ends the start naming
  // the setting. Declared before the io_context for the same reason as ctx.
  std::unique_ptr<ssl::context> tls;
  if (config.tls.enabled()) tls = make_tls_context(config.tls);
  net::io_context ioc{config.io_threads};

  boost::system::error_code ec;
  std::string host = config.listen_host == "localhost" ? "127.0.0.1" : config.listen_host;
  auto address = net::ip::make_address(host, ec);
  if (ec) throw std::runtime_error("--listen: '" + config.listen_host + "' is not an IP address");
  auto listener =
      std::make_shared<Listener>(ioc, tcp::endpoint{address, config.listen_port}, ctx, tls.get());
  listener->run();
  const unsigned short port = listener->port();
  if (!config.port_file.empty()) write_port_file(config.port_file, port);

  app.start();
  if (!tls && !address.is_loopback())
    spdlog::warn(
        "plain HTTP on {} (http/allow_insecure): tokens and commands cross the network "
        "unencrypted",
        host);
  spdlog::info(
      "dockpilotd listening on {}://{}:{} (db {}, schema v{}, {} planner threads, truck: {})",
      tls ? "https" : "http", host, port, config.db_path, app.store().schema_version(),
      config.planner_threads, config.can.transport);

  // The telemetry timer and the signal handler share one strand: with several io threads the
  // handler that cancels the timer at a signal and the timer's handler that re-arms it would
  // otherwise touch the timer at the same time (ThreadSanitizer: data race in
  // deadline_timer_service::cancel, Server.cpp on_timer vs the signal handler).
  auto strand = net::make_strand(ioc);
  bool stopping = false;  // on the strand: no re-arming once the signal handler cancelled
  // Telemetry broadcast at the configured rate, on the io threads (never the control thread).
  net::steady_timer timer(strand);
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / config.telemetry_rate_hz));
  auto next = std::chrono::steady_clock::now();
  std::function<void(boost::system::error_code)> on_timer = [&](boost::system::error_code e) {
    if (e || stopping) return;
    if (app.hub().size() > 0)
      for (const auto& item : app.telemetry_items()) app.hub().broadcast(item);
    next += period;
    if (next < std::chrono::steady_clock::now()) next = std::chrono::steady_clock::now() + period;
    timer.expires_at(next);
    timer.async_wait(on_timer);
  };
  timer.expires_at(next);
  timer.async_wait(on_timer);

  net::signal_set signals(strand, SIGINT, SIGTERM);
  signals.async_wait([&](boost::system::error_code e, int sig) {
    if (e) return;
    spdlog::info("signal {}: stopping the truck, then the daemon", sig);
    stopping = true;
    listener->stop();
    timer.cancel();
    app.shutdown(std::string("daemon received signal ") + std::to_string(sig));
    ioc.stop();
  });

  // Last resort on every io thread: a handler that throws (none should: sessions and the router
  // turn exceptions into responses) is logged and the thread goes back to serving.
  auto serve = [&ioc, &app] {
    for (;;) {
      try {
        ioc.run();
        return;
      } catch (const std::exception& e) {
        app.metrics().thread_internal_errors.fetch_add(1);
        spdlog::error("io thread: unexpected exception: {}", log_safe(e.what()));
      } catch (...) {
        app.metrics().thread_internal_errors.fetch_add(1);
        spdlog::error("io thread: unexpected non-standard exception");
      }
    }
  };
  std::vector<std::thread> threads;
  for (int i = 1; i < config.io_threads; ++i) threads.emplace_back(serve);
  serve();
  for (auto& t : threads) t.join();
  app.shutdown("daemon stopped");
  spdlog::info("dockpilotd exited cleanly");
  return 0;
}

}  // namespace dockpilot::server

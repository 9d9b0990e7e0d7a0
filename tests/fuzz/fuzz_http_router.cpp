// Raw HTTP request bytes as a connection reads them: Beast's request parser with the daemon's
// limits, the daemon's Request conversion (HttpSession's to_request, parse_target), then
// Router::handle of a real App (SQLite store in a temporary directory, planner pool) and the
// response conversion. The first byte picks the caller: odd, an operator token replaces whatever
// Authorization header the bytes carry; even, the bytes' own header (usually none or a wrong
// one). Contract: every request gets a response; an exception or a crash is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "../server/DaemonTestConfig.hpp"
#include "FuzzSupport.hpp"
#include "daemon/App.hpp"
#include "daemon/HttpSession.hpp"
#include "daemon/Net.hpp"
#include "daemon/ServerContext.hpp"
#include "daemon/Utf8.hpp"

using namespace dockpilot::server;
namespace test = dockpilot::server::test;

namespace {

struct Harness {
  test::TempDir dir;
  std::unique_ptr<App> app;
  Harness() {
    spdlog::set_level(spdlog::level::off);  // a log line per request would dominate the run
    nlohmann::json cfg = test::config_json(dir.path);
    cfg["planner"]["threads"] = 1;  // the machine is shared; plans are not what is fuzzed here
    app = std::make_unique<App>(load_config({"--config", test::write_config(dir.path, cfg)}));
  }
};

App& app() {
  static Harness h;
  return *h.app;
}

// With the operator token these would queue planning jobs and drive the truck: each accepted
// POST /api/v1/plans holds a job and a stored row for good (no queue bound yet, issue 14 item
// 4), so a fuzz run would grow without limit and measure the planner instead of the parser.
// Their bodies are fuzzed by fuzz_json_bodies; without a token they are fuzzed here (401).
// DOCKPILOT_FUZZ_ALL_ROUTES=1 routes them too (to watch the memory that costs).
bool skipped_with_token(const Request& r) {
  static const bool all = std::getenv("DOCKPILOT_FUZZ_ALL_ROUTES") != nullptr;
  return !all && r.method == "POST" &&
         (r.path.rfind("/api/v1/plans", 0) == 0 || r.path.rfind("/api/v1/runs", 0) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  App& a = app();
  const bool with_token = data[0] & 1;
  try {
    http::request_parser<http::string_body> parser;
    parser.body_limit(a.config().body_limit);
    parser.header_limit(16 * 1024);
    parser.eager(true);
    beast::error_code ec;
    net::const_buffer buf(data + 1, size - 1);
    while (buf.size() > 0 && !parser.is_done()) {
      const std::size_t used = parser.put(buf, ec);
      buf += used;
      if (ec == http::error::need_more) {
        if (used == 0) break;
        ec = {};
        continue;
      }
      if (ec) return 0;  // the session answers 400/413 and closes
    }
    if (!parser.is_done()) {
      parser.put_eof(ec);
      if (ec || !parser.is_done()) return 0;  // the connection would wait or time out
    }
    auto req = parser.release();
    if (websocket::is_upgrade(req)) {
      // HttpSession::upgrade up to the token check.
      Request r;
      r.target = std::string(req.target());
      if (!parse_target(r.target, r.path, r.query)) return 0;
      const std::string header(req[http::field::authorization]);
      const std::string proto =
          token_from_subprotocols(std::string(req[http::field::sec_websocket_protocol]));
      if (!header.empty()) (void)a.auth().authenticate_header(header);
      if (!proto.empty()) (void)a.auth().authenticate_token(proto);
      (void)a.auth().authenticate_token(r.query_or("token", ""));
      return 0;
    }
    Request r = to_request(req, "fuzz");
    if (with_token) r.authorization = std::string("Bearer ") + test::kOperatorToken;
    Response out;
    if (!parse_target(r.target, r.path, r.query)) {
      out = error_response(400, "bad_request", "malformed request target");
    } else {
      if (with_token && skipped_with_token(r)) return 0;
      out = a.router().handle(r);
    }
    if (out.status < 100 || out.status > 599) dockpilot::fuzz::failed("router", "bad status");
    (void)log_safe(redact_target(r.target));
    auto res = to_beast(out, req.version(), req.keep_alive());
    // Serialise as the session writes it: the header must be well-formed for the client.
    std::string wire;
    http::response_serializer<http::string_body> sr(res);
    sr.split(false);
    while (!sr.is_done()) {
      sr.next(ec, [&](beast::error_code&, const auto& buffers) {
        for (auto b : beast::buffers_range(buffers))
          wire.append(static_cast<const char*>(b.data()), b.size());
        sr.consume(beast::buffer_bytes(buffers));
      });
      if (ec) dockpilot::fuzz::failed("serialise", ec.message());
    }
  } catch (const std::exception& e) {
    dockpilot::fuzz::unexpected("http router", e);
  } catch (...) {
    dockpilot::fuzz::unexpected("http router");
  }
  return 0;
}

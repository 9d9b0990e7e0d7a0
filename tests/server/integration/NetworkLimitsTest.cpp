// dockpilotd's network limits against the real binary: HTTP timeouts (a partial or trickled
// request is closed after http.timeout_s, others are still served), a declared body over the
// limit (413 before any body arrives), and a slow WebSocket client (loses its oldest messages,
// counted, while the control loop keeps its period).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <mutex>
#include <thread>

#include "Eventually.hpp"
#include "Harness.hpp"

using namespace dockpilot::it;
using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

/// A raw TCP connection to the daemon (no HTTP library: the tests send broken requests).
struct RawConn {
  int fd = -1;
  explicit RawConn(unsigned short port) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ~RawConn() {
    if (fd >= 0) ::close(fd);
  }
  bool send(const std::string& s) { return ::send(fd, s.data(), s.size(), MSG_NOSIGNAL) >= 0; }
  /// Reads until the peer closes (true) or `timeout` passes (false); appends what came.
  bool read_until_closed(std::chrono::milliseconds timeout, std::string& got) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      if (::poll(&p, 1, static_cast<int>(std::max<long long>(1, left.count()))) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) return true;  // EOF or reset: closed by the daemon
      got.append(buf, static_cast<std::size_t>(n));
    }
    return false;
  }
};

double metric(unsigned short port, const std::string& name) {
  const std::string body = http(port, "GET", "/metrics", "", kViewer).body;
  const auto pos = body.find("\n" + name + " ");
  if (pos == std::string::npos) throw std::runtime_error("no metric " + name);
  return std::stod(body.substr(pos + name.size() + 2));
}

}  // namespace

TEST(NetworkLimits, PartialAndTrickledRequestsAreClosedAfterTheTimeout) {
  TempDir d;
  json cfg = test_config(d.path);
  cfg["http"]["timeout_s"] = 1.0;
  Daemon dm(d.path, cfg);
  const auto port = dm.port();

  RawConn partial(port);
  ASSERT_GE(partial.fd, 0);
  const auto t0 = Clock::now();
  ASSERT_TRUE(partial.send("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n"));  // no end

  // A slowloris client: a header byte every 200 ms never completes the request; the timeout
  // covers the whole request, not the gap between bytes.
  RawConn trickle(port);
  ASSERT_GE(trickle.fd, 0);
  std::atomic<bool> trickle_closed{false};
  std::thread trickler([&] {
    const std::string line = "GET /api/v1/health HTTP/1.1\r\nX-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaa";
    for (char c : line) {
      if (!trickle.send(std::string(1, c))) break;
      std::string got;
      if (trickle.read_until_closed(200ms, got)) {
        trickle_closed = true;
        break;
      }
    }
  });

  // Meanwhile the daemon serves everybody else.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(http(port, "GET", "/api/v1/health", "", "").status, 200);

  std::string got;
  ASSERT_TRUE(partial.read_until_closed(10s, got)) << "partial request never closed";
  const double closed_after = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(got.empty()) << got;  // closed, not answered
  EXPECT_GE(closed_after, 0.9);     // not before the configured timeout
  EXPECT_LT(closed_after, 8.0);
  trickler.join();
  EXPECT_TRUE(trickle_closed.load()) << "trickled request never closed";

  // An idle keep-alive connection is closed after the timeout too.
  RawConn idle(port);
  ASSERT_TRUE(idle.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"));
  std::string reply;
  EXPECT_TRUE(idle.read_until_closed(10s, reply));
  EXPECT_NE(reply.find("200 OK"), std::string::npos) << reply;

  EXPECT_EQ(http(port, "GET", "/api/v1/health", "", "").status, 200);
  std::cout << "[figures] partial request closed after " << closed_after << " s (timeout 1 s)\n";
}

TEST(NetworkLimits, DeclaredBodyOverTheLimitIsRefusedWithoutReadingIt) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));  // body limit 65536 bytes
  const auto port = dm.port();
  RawConn c(port);
  ASSERT_GE(c.fd, 0);
  ASSERT_TRUE(c.send(
      std::string("POST /api/v1/scenarios HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer ") +
      kOperator + "\r\nContent-Type: application/json\r\nContent-Length: 50000000\r\n\r\n{"));
  std::string reply;
  EXPECT_TRUE(c.read_until_closed(5s, reply));  // answered and closed without the 50 MB
  EXPECT_EQ(reply.rfind("HTTP/1.1 413", 0), 0u) << reply;
  EXPECT_NE(reply.find("payload_too_large"), std::string::npos) << reply;
  // A chunked body that grows past the limit is refused the same way.
  RawConn ch(port);
  std::string chunked = std::string(
                            "POST /api/v1/scenarios HTTP/1.1\r\nHost: x\r\nAuthorization: "
                            "Bearer ") +
                        kOperator + "\r\nTransfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 20; ++i) chunked += "1000\r\n" + std::string(4096, ' ') + "\r\n";
  ch.send(chunked);
  std::string reply2;
  EXPECT_TRUE(ch.read_until_closed(5s, reply2));
  EXPECT_EQ(reply2.rfind("HTTP/1.1 413", 0), 0u) << reply2;
  EXPECT_TRUE(http(port, "GET", "/api/v1/scenarios").json()["scenarios"].empty());
  EXPECT_EQ(http(port, "GET", "/api/v1/health", "", "").status, 200);
}

TEST(NetworkLimits, SlowWebSocketClientLosesItsOldestMessagesNotTheControlLoop) {
  TempDir d;
  json cfg = test_config(d.path);
  constexpr int kQueue = 8;
  cfg["telemetry"]["ws_queue_limit"] = kQueue;
  cfg["telemetry"]["ws_send_buffer_bytes"] = 4096;
  Daemon dm(d.path, cfg);
  const auto port = dm.port();

  // A long run (40 m straight reverse at 0.8 m/s), so the control loop is busy all along.
  auto sc = http(port, "POST", "/api/v1/scenarios", dock_scenario(60.0).dump());
  ASSERT_EQ(sc.status, 201);
  auto pl = http(port, "POST", "/api/v1/plans",
                 json{{"scenario_id", sc.json()["id"]}, {"planner", "direct"}}.dump());
  ASSERT_EQ(wait_plan(port, pl.json()["id"])["status"], "succeeded");
  auto run = http(port, "POST", "/api/v1/runs", json{{"plan_id", pl.json()["id"]}}.dump());
  ASSERT_EQ(run.status, 201) << run.body;
  const std::string rid = run.json()["id"];

  auto seq_of = [&](const WsClient::Message& m) -> long long {
    json j = json::parse(m.data);
    if (j["type"] != "telemetry" || j["run_id"] != rid) return -1;
    return j["state"]["seq"].get<long long>();
  };

  // A fast client reading all the time: its latest seq tells what "now" is.
  std::mutex mu;
  long long fast_latest = -1;
  int fast_count = 0;
  std::atomic<bool> stop{false};
  WsClient fast(port, "/api/v1/telemetry", std::string("Bearer ") + kViewer);
  std::thread reader([&] {
    while (!stop) {
      auto m = fast.read(500ms);
      if (!m) continue;
      const long long s = seq_of(*m);
      if (s < 0) continue;
      std::lock_guard lock(mu);
      fast_latest = std::max(fast_latest, s);
      ++fast_count;
    }
  });

  // The slow client: a small receive window, then it stops reading.
  WsClient slow(port, "/api/v1/telemetry", std::string("Bearer ") + kViewer, {}, 4096);
  long long first = -1;
  while (first < 0) {
    auto m = slow.read(2s);
    ASSERT_TRUE(m);
    first = seq_of(*m);
  }
  const double dropped0 = metric(port, "dockpilot_telemetry_dropped_total");
  const double ticks0 = metric(port, "dockpilot_control_ticks_total");
  const double misses0 = metric(port, "dockpilot_control_deadline_misses_total");
  const auto stall_start = Clock::now();
  std::this_thread::sleep_for(4s);  // the stall under test: the slow client reads nothing for 4 s
  long long now_seq;
  int fast_in_stall;
  {
    std::lock_guard lock(mu);
    now_seq = fast_latest;
    fast_in_stall = fast_count;
  }
  const double stall_s = std::chrono::duration<double>(Clock::now() - stall_start).count();
  const double dropped1 = metric(port, "dockpilot_telemetry_dropped_total");
  const double ticks1 = metric(port, "dockpilot_control_ticks_total");
  const double misses1 = metric(port, "dockpilot_control_deadline_misses_total");

  // Resume: read the backlog until messages newer than `now_seq` (live ones) arrive.
  std::vector<long long> seqs;
  while (seqs.empty() || seqs.back() <= now_seq) {
    auto m = slow.read(3s);
    ASSERT_TRUE(m) << "slow client got nothing after resuming";
    const long long s = seq_of(*m);
    if (s >= 0) seqs.push_back(s);
    ASSERT_LT(seqs.size(), 1000u);
  }
  stop = true;
  reader.join();

  // Order is kept; messages were lost in between.
  for (std::size_t i = 1; i < seqs.size(); ++i) ASSERT_GT(seqs[i], seqs[i - 1]);
  const long long step = 5;  // 100 Hz control ticks / 20 Hz telemetry
  std::size_t gap = 0;
  for (std::size_t i = 1; i < seqs.size() && gap == 0; ++i)
    if (seqs[i] - seqs[i - 1] > 4 * step) gap = i;
  ASSERT_GT(gap, 0u) << "no message lost over a " << stall_s << " s stall";
  // The OLDEST were dropped: what waited in the daemon's queue were the newest messages, those
  // sent just before the client resumed (within the queue's depth of `now_seq`). Dropping the
  // newest instead would leave nothing between the old backlog and the live messages.
  int newest_kept = 0;
  for (long long s : seqs)
    if (s <= now_seq && s > now_seq - (kQueue + 2) * step) ++newest_kept;
  EXPECT_GE(newest_kept, kQueue / 2) << "first after the gap " << seqs[gap] << ", now " << now_seq;
  EXPECT_GT(seqs[gap], now_seq - (kQueue + 2) * step);
  // Counted: /metrics says how many.
  EXPECT_GE(dropped1 - dropped0, 10.0);
  // The fast client was not held back by the slow one (20 Hz: about 80 messages in 4 s).
  EXPECT_GE(fast_in_stall, 50);
  // The control loop kept its period: one tick per 10 ms while the slow client's writes were
  // stuck (the control thread never writes to a socket). Its deadline misses are printed, not
  // asserted: on a shared 2-core machine they come from the scheduler, with or without a slow
  // client (Daemon.RunParksWithTelemetryOverWebSocketAndInTheStore prints them too); the load
  // benchmark measures them.
  const double ticks = ticks1 - ticks0, misses = misses1 - misses0;
  EXPECT_GE(ticks, 0.9 * stall_s * 100);
  EXPECT_EQ(http(port, "GET", "/api/v1/runs/" + rid).json()["status"], "active");
  std::cout << "[figures] slow client: " << dropped1 - dropped0 << " messages dropped over "
            << stall_s << " s, " << seqs.size() << " read after resuming (" << newest_kept
            << " of the newest kept); control loop " << ticks << " ticks, " << misses
            << " deadline misses\n";
}

// Bytes that are not UTF-8, raw in the request line, percent-encoded in the target, in header
// values and in JSON bodies: each request gets a valid JSON error and the daemon keeps serving
// (one such request once ended it: the error message quoting the bytes could not be serialised).
TEST(NetworkLimits, BytesThatAreNotUtf8NeverEndTheDaemon) {
  TempDir d;
  Daemon dm(d.path, test_config(d.path));
  const auto port = dm.port();
  auto expect_json_error = [&](const std::string& request, int status) {
    RawConn c(port);
    ASSERT_GE(c.fd, 0);
    ASSERT_TRUE(c.send(request));
    std::string got;
    EXPECT_TRUE(c.read_until_closed(5s, got)) << request;
    EXPECT_EQ(got.rfind("HTTP/1.1 " + std::to_string(status), 0), 0u) << got;
    const auto body = got.find("\r\n\r\n");
    ASSERT_NE(body, std::string::npos) << got;
    const json e = json::parse(got.substr(body + 4));  // valid UTF-8 JSON
    EXPECT_EQ(e["status"], status);
  };
  const std::string auth = std::string("Authorization: Bearer ") + kOperator + "\r\n";
  expect_json_error("GET /api/%FF HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 400);
  expect_json_error("GET /api/v1/runs/%ff%fe HTTP/1.1\r\nHost: x\r\n" + auth +
                        "Connection: close\r\n\r\n",
                    400);
  expect_json_error("GET /api/\xFF\xFE HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 400);
  expect_json_error("GET /api/v1/runs HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer \xFF\xFE\r\n"
                    "Connection: close\r\n\r\n",
                    401);
  const std::string body = "{\"name\": \"\xFF\"}";
  expect_json_error("POST /api/v1/scenarios HTTP/1.1\r\nHost: x\r\n" + auth +
                        "Content-Type: application/json\r\nContent-Length: " +
                        std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body,
                    400);
  // Still serving, and nothing was stored.
  EXPECT_EQ(http(port, "GET", "/api/v1/health", "", "").status, 200);
  EXPECT_TRUE(http(port, "GET", "/api/v1/scenarios").json()["scenarios"].empty());
  EXPECT_EQ(dm.wait(1ms), -1) << "the daemon exited";
}

// Issue 14 item 4: beyond http/max_connections a connection gets 503 with Retry-After and is
// closed; the ones open are served on, and a place freed is taken again.
TEST(NetworkLimits, ConnectionsBeyondTheMaximumAreRefusedCleanly) {
  TempDir d;
  json cfg = test_config(d.path);
  cfg["http"]["max_connections"] = 3;
  Daemon dm(d.path, cfg);
  const auto port = dm.port();
  std::vector<std::unique_ptr<RawConn>> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(std::make_unique<RawConn>(port));
    ASSERT_GE(held.back()->fd, 0);
  }
  // The daemon counts a connection once it has accepted it: the fourth is refused once the
  // three are in (awaited by the refusal itself, retried until it comes).
  std::string got;
  for (int attempt = 0; attempt < 50 && got.find(" 503 ") == std::string::npos; ++attempt) {
    RawConn extra(port);
    ASSERT_GE(extra.fd, 0);
    extra.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n");
    got.clear();
    EXPECT_TRUE(extra.read_until_closed(5s, got)) << "the refused connection stays open";
  }
  EXPECT_NE(got.find("HTTP/1.1 503"), std::string::npos) << got;
  EXPECT_NE(got.find("Retry-After: 1"), std::string::npos) << got;
  EXPECT_NE(got.find("too_many_connections"), std::string::npos) << got;
  // A held connection is still served.
  ASSERT_TRUE(held[0]->send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  std::string ok;
  EXPECT_TRUE(held[0]->read_until_closed(5s, ok));
  EXPECT_NE(ok.find("HTTP/1.1 200"), std::string::npos) << ok;
  held.clear();
  // Places freed: served again (the daemon notices the closes asynchronously).
  int status = 0;
  dockpilot::test::eventually(
      [&] {
        try {
          status = http(port, "GET", "/api/v1/health", "", "").status;
        } catch (const std::exception&) {
          status = 0;
        }
        return status == 200;
      },
      2s, 20ms);
  EXPECT_EQ(status, 200);
  EXPECT_GE(metric(port, "dockpilot_refused_total{what=\"connection\"}"), 1.0);
}

TEST(NetworkLimits, WebSocketClientsBeyondTheMaximumAreRefused503) {
  TempDir d;
  json cfg = test_config(d.path);
  cfg["telemetry"]["max_clients"] = 2;
  Daemon dm(d.path, cfg);
  const auto port = dm.port();
  const std::string auth = std::string("Bearer ") + kViewer;
  auto a = std::make_unique<WsClient>(port, "/api/v1/telemetry", auth);
  WsClient b(port, "/api/v1/telemetry", auth);
  EXPECT_EQ(ws_handshake_status(port, "/api/v1/telemetry", auth), 503);
  EXPECT_TRUE(b.read(2s));  // the two admitted are served
  a.reset();
  int status = 0;
  dockpilot::test::eventually(
      [&] {
        status = ws_handshake_status(port, "/api/v1/telemetry", auth);
        return status == 101;
      },
      2s, 20ms);
  EXPECT_EQ(status, 101) << "the place of the closed client was not given back";
  EXPECT_GE(metric(port, "dockpilot_refused_total{what=\"ws_client\"}"), 1.0);
}

#include "can/CanTransport.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <random>
#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include "Eventually.hpp"
#include "TestSupport.hpp"
#include "can/FrameCodec.hpp"

namespace dockpilot::can {
namespace {

using namespace std::chrono_literals;
using dockpilot::test::eventually;
using test::TempDir;

// An io_context running on its own thread plus a transport that records what it receives.
struct Endpoint {
  boost::asio::io_context io;
  std::unique_ptr<CanTransport> bus;
  std::mutex mutex;
  std::vector<CanFrame> frames;
  std::vector<BusEvent> events;
  std::thread thread;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work{io.get_executor()};

  explicit Endpoint(const TransportConfig& c) {
    auto r = CanTransport::open(io, c);
    if (!r.ok()) throw std::runtime_error(r.error);
    bus = std::move(r.value);
    bus->start(
        [this](const CanFrame& f) {
          std::lock_guard l(mutex);
          frames.push_back(f);
        },
        [this](const BusEvent& e) {
          std::lock_guard l(mutex);
          events.push_back(e);
        });
    thread = std::thread([this] { io.run(); });
  }
  ~Endpoint() {
    boost::asio::post(io, [this] { bus->stop(); });
    work.reset();
    io.stop();
    thread.join();
  }
  std::size_t frame_count() {
    std::lock_guard l(mutex);
    return frames.size();
  }
  std::size_t event_count() {
    std::lock_guard l(mutex);
    return events.size();
  }
};

TransportConfig datagram(const std::string& local, const std::string& peer) {
  TransportConfig c;
  c.type = TransportType::Datagram;
  c.interface = "dpbus0";
  c.local_path = local;
  c.peer_path = peer;
  return c;
}

TEST(SocketCan, OpeningFailsWithAClearMessageNamingTheInterfaceAndErrno) {
  boost::asio::io_context io;
  TransportConfig c;
  c.type = TransportType::SocketCan;
  c.interface = "dpnosuch0";  // no such interface on any machine
  const auto r = CanTransport::open(io, c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status, CanStatus::SystemError);
  EXPECT_NE(r.error.find("socketcan interface 'dpnosuch0'"), std::string::npos) << r.error;
  // This kernel has no PF_CAN (EAFNOSUPPORT); a kernel with CAN support lacks the interface.
  const bool names_errno = r.error.find(std::strerror(EAFNOSUPPORT)) != std::string::npos ||
                           r.error.find(std::strerror(ENODEV)) != std::string::npos;
  EXPECT_TRUE(names_errno) << r.error;
  std::cout << "SocketCAN open error: " << r.error << "\n";

  c.interface = "a-name-longer-than-ifnamsiz";
  const auto r2 = CanTransport::open(io, c);
  EXPECT_EQ(r2.status, CanStatus::BadFormat);
  EXPECT_NE(r2.error.find("'a-name-longer-than-ifnamsiz'"), std::string::npos) << r2.error;
}

TEST(Transport, ParsesTheTypeName) {
  EXPECT_EQ(parse_transport_type("socketcan").value, TransportType::SocketCan);
  EXPECT_EQ(parse_transport_type("datagram").value, TransportType::Datagram);
  const auto r = parse_transport_type("udp");
  EXPECT_EQ(r.status, CanStatus::BadFormat);
  EXPECT_NE(r.error.find("'udp'"), std::string::npos);
}

TEST(CanWire, DataFramesAreStructCanFrameBytes) {
  CanFrame f;
  f.id = 0x123;
  f.dlc = 3;
  f.data = {1, 2, 3, 0, 0, 0, 0, 0};
  const auto w = to_wire(f);
  struct can_frame cf;
  std::memcpy(&cf, w.data(), sizeof cf);
  EXPECT_EQ(cf.can_id, 0x123u);
  EXPECT_EQ(cf.len, 3);
  EXPECT_EQ(cf.data[2], 3);
  f.id = 0x1234567;
  f.extended = true;
  f.rtr = true;
  std::memcpy(&cf, to_wire(f).data(), sizeof cf);
  EXPECT_EQ(cf.can_id, 0x1234567u | CAN_EFF_FLAG | CAN_RTR_FLAG);
  const auto back = from_wire(to_wire(f));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value.frame, f);
  f.extended = false;
  EXPECT_THROW(to_wire(f), std::invalid_argument);  // 29-bit id in an 11-bit frame
  f.id = 1;
  f.dlc = 9;
  EXPECT_THROW(to_wire(f), std::invalid_argument);
  const std::array<std::uint8_t, 72> fd{};
  EXPECT_EQ(from_wire(fd).status, CanStatus::BadFormat);
}

TEST(DatagramTransport, TwoEndpointsExchangeFramesAsynchronouslyWithExactBytes) {
  TempDir dir;
  Endpoint a(datagram(dir / "a", dir / "b"));
  Endpoint b(datagram(dir / "b", dir / "a"));
  std::mt19937 rng(3);
  std::vector<CanFrame> a_to_b, b_to_a;
  for (int i = 0; i < 300; ++i) {
    CanFrame f;
    f.extended = rng() % 5 == 0;
    f.id = f.extended ? rng() % 0x20000000 : rng() % 0x800;
    f.rtr = rng() % 17 == 0;
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (unsigned k = 0; k < f.dlc; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    (i % 2 ? a_to_b : b_to_a).push_back(f);
  }
  // Both directions at once, from two sender threads (send() is thread-safe).
  auto pump = [](CanTransport& t, const std::vector<CanFrame>& fs) {
    for (const auto& f : fs) {
      for (;;) {
        const auto r = t.send(f);
        if (r.ok()) break;
        ASSERT_TRUE(r.status == CanStatus::WouldBlock || r.status == CanStatus::PeerAbsent)
            << r.error;
        std::this_thread::sleep_for(100us);  // a sender's back-off while the socket is full
      }
    }
  };
  std::thread ta([&] { pump(*a.bus, a_to_b); });
  std::thread tb([&] { pump(*b.bus, b_to_a); });
  ta.join();
  tb.join();
  ASSERT_TRUE(eventually([&] { return b.frame_count() == a_to_b.size(); }, 5s));
  ASSERT_TRUE(eventually([&] { return a.frame_count() == b_to_a.size(); }, 5s));
  std::lock_guard la(a.mutex), lb(b.mutex);
  for (std::size_t i = 0; i < a_to_b.size(); ++i) {
    EXPECT_EQ(to_wire(b.frames[i]), to_wire(a_to_b[i])) << "frame " << i;
  }
  for (std::size_t i = 0; i < b_to_a.size(); ++i) {
    EXPECT_EQ(to_wire(a.frames[i]), to_wire(b_to_a[i])) << "frame " << i;
  }
  EXPECT_EQ(a.bus->stats().tx_frames, a_to_b.size());
  EXPECT_EQ(b.bus->stats().rx_frames, a_to_b.size());
}

// What travels on the socket is exactly the 16-byte struct can_frame, readable by any program that
// speaks SocketCAN's frame layout.
TEST(DatagramTransport, TheSocketCarriesStructCanFrameBytes) {
  TempDir dir;
  const std::string raw_path = dir / "raw";
  const int raw = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, raw_path.c_str());
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  Endpoint a(datagram(dir / "a", raw_path));
  const auto frame = encode(SteeringCommand{0.1234, 0.5, true}, 3).value;
  ASSERT_TRUE(a.bus->send(frame).ok());
  std::array<std::uint8_t, 64> buf{};
  const ssize_t n = ::recv(raw, buf.data(), buf.size(), 0);
  ASSERT_EQ(n, 16);
  struct can_frame cf;
  std::memcpy(&cf, buf.data(), sizeof cf);
  EXPECT_EQ(cf.can_id, 0x110u);
  EXPECT_EQ(cf.len, 8);
  const std::array<std::uint8_t, 8> expected{0xD2, 0x04, 0x88, 0x13, 0x01, 0x00, 0x03, 0x27};
  EXPECT_EQ(std::memcmp(cf.data, expected.data(), 8), 0);
  // And a foreign struct can_frame sent into the endpoint arrives as that frame.
  struct can_frame in;
  std::memset(&in, 0, sizeof in);
  in.can_id = 0x321;
  in.len = 2;
  in.data[0] = 0xAB;
  in.data[1] = 0xCD;
  sockaddr_un to{};
  to.sun_family = AF_UNIX;
  std::strcpy(to.sun_path, (dir / "a").c_str());
  ASSERT_EQ(::sendto(raw, &in, sizeof in, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 16);
  ASSERT_TRUE(eventually([&] { return a.frame_count() == 1; }, 2s));
  std::lock_guard l(a.mutex);
  EXPECT_EQ(a.frames[0].id, 0x321u);
  EXPECT_EQ(a.frames[0].dlc, 2);
  EXPECT_EQ(a.frames[0].data[1], 0xCD);
  ::close(raw);
}

TEST(DatagramTransport, PeerAbsentUntilThePeerBindsThenDelivers) {
  TempDir dir;
  Endpoint a(datagram(dir / "a", dir / "b"));
  CanFrame f;
  f.id = 0x42;
  f.dlc = 1;
  const auto r = a.bus->send(f);
  EXPECT_EQ(r.status, CanStatus::PeerAbsent);
  EXPECT_NE(r.error.find(dir / "b"), std::string::npos) << r.error;
  EXPECT_EQ(a.bus->stats().tx_dropped, 1u);
  {
    Endpoint b(datagram(dir / "b", dir / "a"));
    EXPECT_TRUE(a.bus->send(f).ok());
    EXPECT_TRUE(eventually([&] { return b.frame_count() == 1; }, 2s));
  }
  // The peer went away: reported, not fatal; a new peer at the same path is found again.
  EXPECT_EQ(a.bus->send(f).status, CanStatus::PeerAbsent);
  Endpoint b2(datagram(dir / "b", dir / "a"));
  EXPECT_TRUE(a.bus->send(f).ok());
  EXPECT_TRUE(eventually([&] { return b2.frame_count() == 1; }, 2s));
}

TEST(DatagramTransport, ErrorFramesReportBusOffUntilRestart) {
  TempDir dir;
  Endpoint a(datagram(dir / "a", dir / "b"));
  Endpoint b(datagram(dir / "b", dir / "a"));
  ASSERT_TRUE(a.bus->send_wire(error_frame_to_wire(CAN_ERR_BUSOFF, {})).ok());
  ASSERT_TRUE(eventually([&] { return b.event_count() == 1; }, 2s));
  EXPECT_TRUE(b.bus->bus_off());
  {
    std::lock_guard l(b.mutex);
    EXPECT_TRUE(b.events[0].bus_off);
    EXPECT_EQ(b.events[0].text, "bus-off");
  }
  std::array<std::uint8_t, 8> d{};
  d[1] = CAN_ERR_CRTL_TX_PASSIVE;
  ASSERT_TRUE(a.bus->send_wire(error_frame_to_wire(CAN_ERR_CRTL, d)).ok());
  ASSERT_TRUE(a.bus->send_wire(error_frame_to_wire(CAN_ERR_RESTARTED, {})).ok());
  ASSERT_TRUE(eventually([&] { return b.event_count() == 3; }, 2s));
  EXPECT_FALSE(b.bus->bus_off());
  {
    std::lock_guard l(b.mutex);
    EXPECT_TRUE(b.events[1].error_passive);
    EXPECT_TRUE(b.events[2].restarted);
    EXPECT_TRUE(b.frames.empty());  // error frames never reach the frame handler
  }
  // A unit that is not a struct can_frame (here a 72-byte CAN FD frame) is reported, not decoded.
  const std::array<std::uint8_t, 72> fd{};
  ASSERT_TRUE(a.bus->send_wire(fd).ok());
  ASSERT_TRUE(eventually([&] { return b.event_count() == 4; }, 2s));
  std::lock_guard l(b.mutex);
  EXPECT_NE(b.events[3].text.find("72 bytes"), std::string::npos) << b.events[3].text;
  EXPECT_EQ(b.bus->stats().rx_errors, 4u);
}

TEST(DatagramTransport, RefusesBadPathsAndPathsInUse) {
  TempDir dir;
  boost::asio::io_context io;
  auto r = CanTransport::open(io, datagram("", dir / "b"));
  EXPECT_EQ(r.status, CanStatus::BadFormat);
  EXPECT_NE(r.error.find("local_path"), std::string::npos);
  r = CanTransport::open(io, datagram(dir / "a", std::string(200, 'x')));
  EXPECT_EQ(r.status, CanStatus::BadFormat);
  EXPECT_NE(r.error.find("peer_path"), std::string::npos);
  r = CanTransport::open(io, datagram(dir / "a", dir / "a"));
  EXPECT_EQ(r.status, CanStatus::BadFormat);
  r = CanTransport::open(io, datagram("/nonexistent-dir/a", dir / "b"));
  EXPECT_EQ(r.status, CanStatus::SystemError);
  EXPECT_NE(r.error.find("'/nonexistent-dir/a': bind: "), std::string::npos) << r.error;

  auto first = CanTransport::open(io, datagram(dir / "a", dir / "b"));
  ASSERT_TRUE(first.ok()) << first.error;
  r = CanTransport::open(io, datagram(dir / "a", dir / "b"));
  EXPECT_EQ(r.status, CanStatus::SystemError);
  EXPECT_NE(r.error.find("in use"), std::string::npos) << r.error;
  first.value.reset();  // unlinks its path
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));

  // A stale socket file (its owner died without unlinking) is taken over.
  {
    const int s = ::socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, (dir / "a").c_str());
    ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::close(s);
  }
  EXPECT_TRUE(CanTransport::open(io, datagram(dir / "a", dir / "b")).ok());
  // A regular file is never deleted.
  std::ofstream(dir / "file") << "x";
  r = CanTransport::open(io, datagram(dir / "file", dir / "b"));
  EXPECT_EQ(r.status, CanStatus::SystemError);
  EXPECT_NE(r.error.find("not a socket"), std::string::npos);
}

TEST(DatagramTransport, LogsEverySentAndReceivedFrameInCandumpFormat) {
  TempDir dir;
  auto log = std::make_shared<CandumpWriter>(dir / "bus.log");
  {
    Endpoint a(datagram(dir / "a", dir / "b"));
    Endpoint b(datagram(dir / "b", dir / "a"));
    a.bus->set_log(log);
    for (std::uint8_t c = 0; c < 10; ++c) {
      ASSERT_TRUE(a.bus->send(encode(Heartbeat{DaemonState::Driving, false, c}, c).value).ok());
      ASSERT_TRUE(b.bus->send(encode(VehicleFeedback{}, c).value).ok());
    }
    ASSERT_TRUE(eventually([&] { return a.frame_count() == 10 && b.frame_count() == 10; }, 2s));
    a.bus->set_log(nullptr);
  }
  log->flush();
  std::ifstream in(dir / "bus.log");
  int heartbeats = 0, feedback = 0;
  for (std::string line; std::getline(in, line);) {
    const auto p = parse_candump(line);
    ASSERT_TRUE(p.ok()) << p.error;
    EXPECT_EQ(p.value.interface, "dpbus0");
    EXPECT_GT(p.value.time_us, 1600000000000000);  // a Unix time stamp
    EXPECT_TRUE(decode_frame(p.value.frame).ok());
    heartbeats += p.value.frame.id == Heartbeat::kId;
    feedback += p.value.frame.id == VehicleFeedback::kId;
  }
  EXPECT_EQ(heartbeats, 10);
  EXPECT_EQ(feedback, 10);
}

}  // namespace
}  // namespace dockpilot::can

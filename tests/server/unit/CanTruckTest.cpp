// CanTruck against a peer on the real AF_UNIX datagram transport that plays the truck: real
// frames of the message set in both directions.
#include "daemon/CanTruck.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>

#include "Eventually.hpp"
#include "can/FrameCodec.hpp"

using namespace dockpilot;
using namespace dockpilot::server;
using namespace dockpilot::can;
using namespace std::chrono_literals;

namespace {

struct Dir {
  std::filesystem::path path;
  Dir() {
    std::string t = "/tmp/dpct.XXXXXX";
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp");
    path = t;
  }
  ~Dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// The truck's end of the bus: sends feedback frames, records the commands.
class TruckPeer {
 public:
  explicit TruckPeer(const Dir& d) : work_(io_.get_executor()) {
    TransportConfig c;
    c.type = TransportType::Datagram;
    c.local_path = (d.path / "truck").string();
    c.peer_path = (d.path / "daemon").string();
    auto r = CanTransport::open(io_, c);
    if (!r.ok()) throw std::runtime_error(r.error);
    bus_ = std::move(r.value);
    bus_->start([this](const CanFrame& f) {
      std::lock_guard l(m_);
      rx_.push_back(f);
    });
    thread_ = std::thread([this] { io_.run(); });
  }
  ~TruckPeer() {
    work_.reset();
    io_.stop();
    thread_.join();
    bus_->stop();
  }
  template <class M>
  void send(const M& msg) {
    auto& k = counter_[M::kId];
    auto f = encode(msg, k);
    ASSERT_TRUE(f.ok()) << f.error;
    k = static_cast<std::uint8_t>((k + 1) % 16);
    raw(f.value);
  }
  void raw(const CanFrame& f) {
    // Until the daemon's socket is bound (a sender's retry, no wait in a test's assertion).
    dockpilot::test::eventually([&] { return bus_->send(f).ok(); }, 500ms, 5ms);
  }
  void all(double speed = 0.0, bool override_ = false, double x = 12.0) {
    send(SteeringFeedback{0.1, 0.0, true});
    VehicleFeedback vf;
    vf.speed = speed;
    vf.driver_override = override_;
    send(vf);
    send(LocalisationPose{x, -3.0, 0.5});
    send(TrailerAngle{0.1, 0.4});
  }
  std::vector<CanFrame> received() {
    std::lock_guard l(m_);
    return rx_;
  }
  std::map<std::uint32_t, std::uint8_t> counter_;  // next alive counter per id

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::unique_ptr<CanTransport> bus_;
  std::thread thread_;
  std::mutex m_;
  std::vector<CanFrame> rx_;
};

CanTruck::Params params(const Dir& d) {
  CanTruck::Params p;
  p.transport.type = TransportType::Datagram;
  p.transport.local_path = (d.path / "daemon").string();
  p.transport.peer_path = (d.path / "truck").string();
  p.feedback_timeout_s = 0.1;
  return p;
}

/// Until p() (2 s: the frames cross a local datagram socket).
template <class Pred>
bool eventually(Pred p) {
  return dockpilot::test::eventually(p, 2s, 5ms);
}

}  // namespace

TEST(CanTruck, FeedbackIsDecodedAndReadyOnlyWithEveryMessage) {
  Dir d;
  CanTruck truck(params(d));
  TruckPeer peer(d);
  EXPECT_FALSE(truck.read(std::chrono::steady_clock::now()).ready);
  peer.send(SteeringFeedback{0.1, 0.0, true});
  peer.send(LocalisationPose{12.0, -3.0, 0.5});
  // Both arrived and were decoded (the pose and the steering angle are read) ...
  ASSERT_TRUE(eventually([&] {
    const TruckState s = truck.read(std::chrono::steady_clock::now());
    return std::abs(s.pose.x - 12.0) < 0.01 && std::abs(s.steering - 0.1) < 1e-4;
  })) << "the SteeringFeedback and LocalisationPose frames never arrived";
  EXPECT_EQ(truck.stats().rx_frames, 2u);
  // ... and still not ready: no vehicle / trailer yet.
  EXPECT_FALSE(truck.read(std::chrono::steady_clock::now()).ready);
  VehicleFeedback vf;
  vf.speed = -0.75;
  peer.send(vf);
  peer.send(TrailerAngle{0.1, 0.4});
  ASSERT_TRUE(eventually([&] { return truck.read(std::chrono::steady_clock::now()).ready; }));
  const TruckState s = truck.read(std::chrono::steady_clock::now());
  EXPECT_TRUE(s.fault.empty()) << s.fault;
  EXPECT_NEAR(s.pose.x, 12.0, 0.01);
  EXPECT_NEAR(s.pose.y, -3.0, 0.01);
  EXPECT_NEAR(s.pose.beta, 0.5, 1e-4);
  EXPECT_NEAR(s.pose.delta, 0.4, 1e-4);
  EXPECT_NEAR(s.steering, 0.1, 1e-4);
  EXPECT_NEAR(s.speed, -0.75, 1e-3);
  EXPECT_LT(s.speed_age_s, 0.5);
  // Nothing arrives for longer than the timeout: stale, named, timed at last arrival + 100 ms.
  const auto later = std::chrono::steady_clock::now() + 150ms;
  const TruckState stale = truck.read(later);
  EXPECT_NE(stale.fault.find("feedback older than 100 ms"), std::string::npos) << stale.fault;
  EXPECT_LT(stale.fault_at, later);
  EXPECT_GT(stale.fault_at, later - 150ms);
}

TEST(CanTruck, ChecksumAndCounterErrorsAreLatchedUntilCleared) {
  Dir d;
  CanTruck truck(params(d));
  TruckPeer peer(d);
  peer.all();
  ASSERT_TRUE(eventually([&] { return truck.read(std::chrono::steady_clock::now()).ready; }));
  // A corrupted checksum byte.
  auto f = encode(LocalisationPose{12.0, -3.0, 0.5}, peer.counter_[LocalisationPose::kId]);
  ASSERT_TRUE(f.ok());
  f.value.data[7] ^= 0x5A;
  peer.raw(f.value);
  ASSERT_TRUE(
      eventually([&] { return !truck.read(std::chrono::steady_clock::now()).fault.empty(); }));
  std::string fault = truck.read(std::chrono::steady_clock::now()).fault;
  EXPECT_NE(fault.find("checksum error on LocalisationPose (0x220)"), std::string::npos) << fault;
  // Good frames do not clear it: once they have arrived (their pose, x = 13, is read) the
  // fault is still the checksum error.
  peer.all(0.0, false, 13.0);
  ASSERT_TRUE(eventually([&] {
    return std::abs(truck.read(std::chrono::steady_clock::now()).pose.x - 13.0) < 0.01;
  })) << "the good frames never arrived";
  EXPECT_EQ(truck.read(std::chrono::steady_clock::now()).fault, fault);
  truck.clear_faults();
  EXPECT_TRUE(truck.read(std::chrono::steady_clock::now()).fault.empty());
  // A repeated alive counter: a frozen sender.
  auto& pc = peer.counter_[LocalisationPose::kId];
  pc = static_cast<std::uint8_t>((pc + 15) % 16);
  peer.send(LocalisationPose{12.0, -3.0, 0.5});
  ASSERT_TRUE(
      eventually([&] { return !truck.read(std::chrono::steady_clock::now()).fault.empty(); }));
  fault = truck.read(std::chrono::steady_clock::now()).fault;
  EXPECT_NE(fault.find("alive counter error on LocalisationPose"), std::string::npos) << fault;
  EXPECT_NE(fault.find("repeated"), std::string::npos) << fault;
  truck.clear_faults();
  // Lost frames (counter jumps).
  auto& vc = peer.counter_[VehicleFeedback::kId];
  vc = static_cast<std::uint8_t>((vc + 3) % 16);
  peer.send(VehicleFeedback{});
  ASSERT_TRUE(
      eventually([&] { return !truck.read(std::chrono::steady_clock::now()).fault.empty(); }));
  fault = truck.read(std::chrono::steady_clock::now()).fault;
  EXPECT_NE(fault.find("3 frame(s) lost"), std::string::npos) << fault;
}

TEST(CanTruck, DriverOverrideAndTruckFaultsAreReported) {
  Dir d;
  CanTruck truck(params(d));
  TruckPeer peer(d);
  peer.all(0.5, true);
  ASSERT_TRUE(eventually([&] { return truck.read(std::chrono::steady_clock::now()).ready; }));
  TruckState s = truck.read(std::chrono::steady_clock::now());
  EXPECT_TRUE(s.driver_override);
  EXPECT_GT(s.fault_at.time_since_epoch().count(), 0);
  VehicleFeedback vf;
  vf.fault_heartbeat_lost = true;
  peer.send(vf);
  ASSERT_TRUE(
      eventually([&] { return !truck.read(std::chrono::steady_clock::now()).fault.empty(); }));
  s = truck.read(std::chrono::steady_clock::now());
  EXPECT_FALSE(s.driver_override);
  EXPECT_NE(s.fault.find("the truck reports a fault: heartbeat lost"), std::string::npos)
      << s.fault;
  peer.send(VehicleFeedback{});  // a fault the truck reports is its current state, not latched
  ASSERT_TRUE(
      eventually([&] { return truck.read(std::chrono::steady_clock::now()).fault.empty(); }));
}

TEST(CanTruck, CommandsAreValidFramesWithCountersAndTheEmergencyStopGoesOutAtOnce) {
  Dir d;
  CanTruck truck(params(d));
  TruckPeer peer(d);
  peer.all();  // lets the daemon side connect
  TruckCommand drive;
  drive.mode = TruckMode::Driving;
  drive.steering = -0.3;
  drive.steering_rate = 0.6;
  drive.steering_enable = true;
  drive.gear = -1;
  drive.accel = 0.7;
  TruckCommand brake = drive;
  brake.accel = -1.25;
  TruckCommand hold;  // idle, neutral
  for (int i = 0; i < 20; ++i) truck.command(drive);
  truck.command(brake);
  truck.command(hold);
  truck.emergency_now();
  ASSERT_TRUE(eventually([&] { return peer.received().size() >= 69; }));
  std::vector<Heartbeat> hbs;
  std::vector<SteeringCommand> scs;
  std::vector<LongitudinalCommand> lcs;
  std::uint8_t expect[3] = {0, 0, 0};
  for (const auto& f : peer.received()) {
    std::uint8_t c = 0;
    if (f.id == Heartbeat::kId) {
      auto m = decode<Heartbeat>(f, &c);
      ASSERT_TRUE(m.ok()) << m.error;
      EXPECT_EQ(c, expect[0]++ % 16);
      hbs.push_back(m.value);
    } else if (f.id == SteeringCommand::kId) {
      auto m = decode<SteeringCommand>(f, &c);
      ASSERT_TRUE(m.ok()) << m.error;
      EXPECT_EQ(c, expect[1]++ % 16);
      scs.push_back(m.value);
    } else if (f.id == LongitudinalCommand::kId) {
      auto m = decode<LongitudinalCommand>(f, &c);
      ASSERT_TRUE(m.ok()) << m.error;
      EXPECT_EQ(c, expect[2]++ % 16);
      lcs.push_back(m.value);
    }
  }
  ASSERT_EQ(hbs.size(), 23u);
  ASSERT_EQ(lcs.size(), 23u);
  EXPECT_EQ(hbs[0].state, DaemonState::Driving);
  EXPECT_EQ(hbs[1].sequence, hbs[0].sequence + 1);
  EXPECT_NEAR(scs[0].target_angle, -0.3, 1e-4);
  EXPECT_NEAR(scs[0].rate_limit, 0.6, 1e-4);
  EXPECT_TRUE(scs[0].enable);
  EXPECT_EQ(lcs[0].gear, Gear::Reverse);
  EXPECT_EQ(lcs[0].mode, LongitudinalMode::Gas);
  EXPECT_NEAR(lcs[0].gas_request, 0.7, 1e-3);
  EXPECT_EQ(lcs[0].brake_decel, 0.0);
  EXPECT_NEAR(lcs[20].brake_decel, 1.25, 1e-3);  // braking cuts the drive
  EXPECT_EQ(lcs[20].gas_request, 0.0);
  EXPECT_EQ(lcs[21].gear, Gear::Neutral);  // standstill in neutral: the hold brake
  EXPECT_GT(lcs[21].brake_decel, 0.0);
  EXPECT_TRUE(hbs[22].emergency_stop);  // emergency_now(): at once, full brake
  EXPECT_GE(lcs[22].brake_decel, 8.0 - 1e-3);
}

// The real dockpilot-trucksim process on the datagram transport, driven from the test through the
// codec and the transport, as the daemon will drive it. Wall-clock figures are printed; the
// assertions on them leave room for a loaded machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>
#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include "Eventually.hpp"
#include "TestSupport.hpp"
#include "TruckSimProcess.hpp"
#include "can/AliveCounterTracker.hpp"
#include "can/CanTransport.hpp"
#include "can/FrameCodec.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot::can {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using dockpilot::test::eventually;
using test::TempDir;
using testsupport::run_to_end;
using testsupport::slurp;
using testsupport::TruckSimProcess;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

struct Received {
  Clock::time_point at;
  CanFrame frame;
};

/// Plays the daemon: a 100 Hz sender of Heartbeat + SteeringCommand + LongitudinalCommand and a
/// recorder of everything the truck sends.
class DaemonSide {
 public:
  explicit DaemonSide(const TempDir& dir) {
    TransportConfig c;
    c.type = TransportType::Datagram;
    c.interface = "dpbus0";
    c.local_path = TruckSimProcess::peer_socket(dir.path());
    c.peer_path = TruckSimProcess::bus_socket(dir.path());
    auto r = CanTransport::open(io_, c);
    if (!r.ok()) throw std::runtime_error(r.error);
    bus_ = std::move(r.value);
    bus_->start([this](const CanFrame& f) {
      std::lock_guard l(mutex_);
      rx_.push_back({Clock::now(), f});
    });
    io_thread_ = std::thread([this] { io_.run(); });
    tx_thread_ = std::thread([this] { send_loop(); });
  }
  ~DaemonSide() {
    running_ = false;
    tx_thread_.join();
    work_.reset();
    io_.stop();
    io_thread_.join();
  }

  void set(const SteeringCommand& s, const LongitudinalCommand& l) {
    std::lock_guard lk(mutex_);
    steering_ = s;
    longitudinal_ = l;
  }
  /// Stops (or resumes) the heartbeat; returns the time the last heartbeat was sent.
  Clock::time_point set_heartbeat(bool on) {
    std::lock_guard lk(mutex_);
    heartbeat_ = on;
    return last_heartbeat_;
  }
  std::vector<Received> received() {
    std::lock_guard l(mutex_);
    return rx_;
  }
  std::size_t count(std::uint32_t id) {
    std::lock_guard l(mutex_);
    return static_cast<std::size_t>(
        std::count_if(rx_.begin(), rx_.end(), [&](const Received& r) { return r.frame.id == id; }));
  }
  /// The latest decodable message M (nullopt if none yet).
  template <class M>
  std::optional<M> latest() {
    std::lock_guard l(mutex_);
    for (auto it = rx_.rbegin(); it != rx_.rend(); ++it) {
      if (it->frame.id != M::kId) continue;
      auto d = decode<M>(it->frame);
      if (d.ok()) return d.value;
    }
    return std::nullopt;
  }

 private:
  void send_loop() {
    auto next = Clock::now();
    std::uint8_t counter = 0;
    std::uint16_t seq = 0;
    while (running_) {
      next += 10ms;
      std::this_thread::sleep_until(next);
      SteeringCommand s;
      LongitudinalCommand l;
      bool hb;
      {
        std::lock_guard lk(mutex_);
        s = steering_;
        l = longitudinal_;
        hb = heartbeat_;
      }
      if (hb) {
        bus_->send(encode(Heartbeat{DaemonState::Driving, false, seq++}, counter).value);
        std::lock_guard lk(mutex_);
        last_heartbeat_ = Clock::now();
      }
      bus_->send(encode(s, counter).value);
      bus_->send(encode(l, counter).value);
      counter = static_cast<std::uint8_t>((counter + 1) % 16);
    }
  }

  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_{
      io_.get_executor()};
  std::unique_ptr<CanTransport> bus_;
  std::mutex mutex_;
  std::vector<Received> rx_;
  SteeringCommand steering_{0.0, 0.5, true};
  LongitudinalCommand longitudinal_{};
  bool heartbeat_ = true;
  Clock::time_point last_heartbeat_{};
  std::atomic<bool> running_{true};
  std::thread io_thread_, tx_thread_;
};

LongitudinalCommand cruise(double v, Gear g = Gear::Forward) {
  return {LongitudinalMode::Cruise, g, v, 0.0, 0.0};
}

TEST(TruckSimProcess, FeedbackAt100HzAndSteeringConvergesWithinTheRateLimit) {
  TempDir dir;
  DaemonSide daemon(dir);
  daemon.set({0.0, 0.5, true}, LongitudinalCommand{});
  TruckSimProcess truck(dir.path(), {"--candump", dir / "truck.log"});
  ASSERT_TRUE(truck.running());
  ASSERT_TRUE(eventually([&] { return daemon.count(VehicleFeedback::kId) > 20; }, 5s))
      << truck.log();

  const auto t0 = Clock::now();
  daemon.set({0.3, 0.2, true}, LongitudinalCommand{});
  std::this_thread::sleep_for(2500ms);  // the window measured (rates, gaps): a duration, no wait
  const auto rx = daemon.received();

  // Frame rate over a 2 s window and the inter-arrival times of VehicleFeedback.
  std::vector<double> gaps;
  std::size_t in_window = 0;
  Clock::time_point prev{};
  for (const auto& r : rx) {
    if (r.frame.id != VehicleFeedback::kId) continue;
    if (r.at >= t0 && r.at < t0 + 2s) ++in_window;
    if (prev != Clock::time_point{}) gaps.push_back(seconds(r.at - prev));
    prev = r.at;
  }
  std::sort(gaps.begin(), gaps.end());
  const double rate = static_cast<double>(in_window) / 2.0;
  std::cout << "trucksim VehicleFeedback rate " << rate << " Hz over 2 s; inter-arrival median "
            << gaps[gaps.size() / 2] * 1e3 << " ms, p99 " << gaps[gaps.size() * 99 / 100] * 1e3
            << " ms, max " << gaps.back() * 1e3 << " ms\n";
  EXPECT_GE(rate, 90.0);
  EXPECT_LE(rate, 110.0);

  // Steering: per frame (one simulated period) never faster than the commanded 0.2 rad/s, and at
  // the target 0.3 rad after 1.5 s of simulated time.
  AliveCounterTracker tracker;
  double prev_angle = 0.0;
  int ramp_frames = 0, lost = 0;
  bool reached = false;
  Clock::time_point started{}, reached_at{};
  for (const auto& r : rx) {
    if (r.frame.id != SteeringFeedback::kId) continue;
    std::uint8_t counter = 0;
    const auto d = decode<SteeringFeedback>(r.frame, &counter);
    ASSERT_TRUE(d.ok()) << d.error;
    if (tracker.observe(r.frame.id, counter).status == CounterStatus::Lost) ++lost;
    const double a = d.value.angle;
    EXPECT_LE(a - prev_angle, 0.2 * 0.01 + 1.1e-4);
    EXPECT_LE(a, 0.3 + 1e-9);
    if (a > 0.0 && prev_angle == 0.0) started = r.at;
    if (a > 0.0 && !reached) ++ramp_frames;
    if (!reached && std::abs(a - 0.3) < 1e-4) {
      reached = true;
      reached_at = r.at;
    }
    prev_angle = a;
  }
  EXPECT_EQ(lost, 0);
  ASSERT_TRUE(reached);
  EXPECT_NEAR(ramp_frames, 150, 2);  // 0.3 rad at 0.2 rad/s = 1.5 s = 150 periods
  std::cout << "steering 0 -> 0.3 rad at 0.2 rad/s: " << ramp_frames << " periods, "
            << seconds(reached_at - started) << " s wall clock\n";
  EXPECT_NEAR(seconds(reached_at - started), 1.5, 0.3);
  EXPECT_NEAR(daemon.latest<SteeringFeedback>()->angle, 0.3, 1e-4);

  // The candump log of the run holds what the truck sent and what it received.
  EXPECT_EQ(truck.stop(), 0) << truck.log();
  std::ifstream log(dir / "truck.log");
  int commands = 0, feedback = 0;
  for (std::string line; std::getline(log, line);) {
    const auto p = parse_candump(line);
    ASSERT_TRUE(p.ok()) << p.error;
    EXPECT_TRUE(decode_frame(p.value.frame).ok());
    commands += p.value.frame.id == SteeringCommand::kId;
    feedback += p.value.frame.id == SteeringFeedback::kId;
  }
  EXPECT_GT(commands, 200);
  EXPECT_GT(feedback, 200);
}

TEST(TruckSimProcess, TheTruckMovesAsCommanded) {
  TempDir dir;
  DaemonSide daemon(dir);
  const VehicleParams p;
  const TrailerAxleState start{0.1, 0.05, 20.0, 30.0};
  TruckSimProcess truck(dir.path(), {"--initial-state", "0.1,0.05,20,30", "--seed", "3"});
  ASSERT_TRUE(eventually([&] { return daemon.latest<LocalisationPose>().has_value(); }, 5s))
      << truck.log();
  // The pose on the bus is the truck rear axle of the given trailer-axle configuration.
  const auto truck_axle = to_truck_axle(start, p);
  auto pose = *daemon.latest<LocalisationPose>();
  EXPECT_NEAR(pose.x, truck_axle.x, 0.006);
  EXPECT_NEAR(pose.y, truck_axle.y, 0.006);
  EXPECT_NEAR(pose.heading, 0.1, 1e-4);
  auto trailer = *daemon.latest<TrailerAngle>();
  EXPECT_NEAR(trailer.hitch_angle, 0.05, 1e-4);
  EXPECT_NEAR(trailer.trailer_heading, 0.05, 1e-4);

  // Straight ahead in cruise at 1.5 m/s: the pose advances by the integral of the reported speed.
  daemon.set({0.0, 0.5, true}, cruise(1.5));
  ASSERT_TRUE(eventually([&] { return daemon.latest<VehicleFeedback>()->speed > 1.49; }, 5s));
  const auto before = daemon.received().size();
  std::this_thread::sleep_for(1500ms);  // 1.5 s of driving integrated below: the window measured
  const auto rx = daemon.received();
  double distance = 0.0;
  std::optional<LocalisationPose> first, last;
  for (std::size_t i = before; i < rx.size(); ++i) {
    const auto& f = rx[i].frame;
    if (f.id == VehicleFeedback::kId && first)
      distance += decode<VehicleFeedback>(f).value.speed * 0.01;
    if (f.id == LocalisationPose::kId) {
      (first ? last : first) = decode<LocalisationPose>(f).value;
    }
  }
  ASSERT_TRUE(first && last);
  const double dx = last->x - first->x, dy = last->y - first->y;
  EXPECT_NEAR(std::hypot(dx, dy), distance, 0.03);
  EXPECT_GT(distance, 1.5);
  EXPECT_NEAR(std::atan2(dy, dx), 0.1, 0.01);  // along the heading
  EXPECT_NEAR(last->heading, 0.1, 1e-3);
  EXPECT_NEAR(daemon.latest<VehicleFeedback>()->speed, 1.5, 0.002);
  EXPECT_EQ(daemon.latest<VehicleFeedback>()->gear, Gear::Forward);

  // Steering 0.2 rad: the heading turns at v tan(alpha) / L2 (3.1).
  daemon.set({0.2, 0.6, true}, cruise(1.5));
  ASSERT_TRUE(eventually([&] { return daemon.latest<SteeringFeedback>()->angle > 0.1999; }, 5s));
  const auto h0 = daemon.latest<LocalisationPose>()->heading;
  const auto t_start = Clock::now();
  std::this_thread::sleep_for(1000ms);  // 1 s of turning compared below: the window measured
  const auto rx2 = daemon.received();
  double predicted = 0.0;
  double h1 = h0;
  bool counting = false;
  for (const auto& r : rx2) {
    if (r.at < t_start - 500ms) continue;
    if (r.frame.id == LocalisationPose::kId) {
      const double h = decode<LocalisationPose>(r.frame).value.heading;
      if (!counting && std::abs(h - h0) < 1e-12) counting = true;
      h1 = h;
    }
    if (counting && r.frame.id == VehicleFeedback::kId) {
      predicted += decode<VehicleFeedback>(r.frame).value.speed * std::tan(0.2) / p.L2 * 0.01;
    }
  }
  ASSERT_TRUE(counting);
  EXPECT_GT(h1 - h0, 0.05);
  EXPECT_NEAR(h1 - h0, predicted, 0.05 * predicted + 2e-3);
}

TEST(TruckSimProcess, HeartbeatLossBringsTheTruckToAStandstill) {
  TempDir dir;
  DaemonSide daemon(dir);
  TruckSimProcess truck(dir.path(), {});
  daemon.set({0.0, 0.5, true}, cruise(2.78));
  ASSERT_TRUE(eventually(
      [&] {
        const auto v = daemon.latest<VehicleFeedback>();
        return v && v->speed > 2.77;
      },
      8s))
      << truck.log();
  const auto last_hb = daemon.set_heartbeat(false);
  Clock::time_point fault_at{}, stop_at{};
  ASSERT_TRUE(eventually(
      [&] {
        const auto v = daemon.latest<VehicleFeedback>();
        return v && v->standstill && v->speed == 0.0;
      },
      5s));
  // Walk the feedback after the last heartbeat: full speed until the fault, then a monotonic
  // deceleration to zero.
  double prev_speed = 2.78;
  for (const auto& r : daemon.received()) {
    if (r.at < last_hb || r.frame.id != VehicleFeedback::kId) continue;
    const auto v = decode<VehicleFeedback>(r.frame).value;
    if (v.fault_heartbeat_lost && fault_at == Clock::time_point{}) fault_at = r.at;
    if (fault_at == Clock::time_point{}) {
      EXPECT_GT(v.speed, 2.77);
    } else {
      EXPECT_LE(v.speed, prev_speed + 1e-9);
    }
    prev_speed = v.speed;
    if (v.standstill && stop_at == Clock::time_point{}) {
      stop_at = r.at;
      EXPECT_TRUE(v.fault_heartbeat_lost);
    }
  }
  ASSERT_NE(fault_at, Clock::time_point{});
  ASSERT_NE(stop_at, Clock::time_point{});
  const double to_fault = seconds(fault_at - last_hb), to_stop = seconds(stop_at - last_hb);
  std::cout << "heartbeat loss: fault bit after " << to_fault * 1e3 << " ms, standstill after "
            << to_stop << " s (from 2.78 m/s at 3 m/s^2; ideal 0.1 + " << 2.78 / 3.0 << " s)\n";
  EXPECT_GT(to_fault, 0.1);
  EXPECT_LT(to_fault, 0.4);
  EXPECT_GT(to_stop, 0.1 + 2.78 / 3.0 - 0.05);
  EXPECT_LT(to_stop, 0.1 + 2.78 / 3.0 + 0.5);
  // Heartbeat back: the truck drives on.
  daemon.set_heartbeat(true);
  EXPECT_TRUE(eventually([&] { return daemon.latest<VehicleFeedback>()->speed > 0.5; }, 5s));
  EXPECT_FALSE(daemon.latest<VehicleFeedback>()->fault_heartbeat_lost);
}

TEST(TruckSimProcess, EachInjectedFaultIsVisibleOnTheBus) {
  TempDir dir;
  DaemonSide daemon(dir);
  TruckSimProcess truck(dir.path(), {"--fault", "corrupt-checksum@0.5+0.2"});
  daemon.set({0.0, 0.5, true}, cruise(1.0));
  ASSERT_TRUE(eventually([&] { return daemon.count(VehicleFeedback::kId) > 150; }, 5s))
      << truck.log();
  EXPECT_EQ(truck.control("explode on").rfind("error:", 0), 0u);
  EXPECT_EQ(truck.control("drop-feedback"),
            "error: expected 'KIND on|off|SECONDS', got 'drop-feedback'");

  // drop-feedback for 0.3 s: a gap in every frame and a jump of the alive counters.
  auto mark = daemon.received().size();
  ASSERT_EQ(truck.control("drop-feedback 0.3"), "ok");
  std::this_thread::sleep_for(700ms);  // the 0.3 s fault and after: the window examined below
  auto rx = daemon.received();
  double max_gap = 0.0;
  int lost = 0;
  {
    AliveCounterTracker tracker;
    Clock::time_point prev{};
    // From a period before the command: the gap starts right after it.
    for (std::size_t i = mark - 8; i < rx.size(); ++i) {
      if (rx[i].frame.id != VehicleFeedback::kId) continue;
      if (prev != Clock::time_point{}) max_gap = std::max(max_gap, seconds(rx[i].at - prev));
      prev = rx[i].at;
      std::uint8_t c = 0;
      ASSERT_TRUE(decode<VehicleFeedback>(rx[i].frame, &c).ok());
      lost += tracker.observe(rx[i].frame.id, c).status == CounterStatus::Lost;
    }
  }
  std::cout << "drop-feedback 0.3 s: largest VehicleFeedback gap " << max_gap << " s\n";
  EXPECT_GT(max_gap, 0.25) << truck.log();
  EXPECT_EQ(lost, 1);

  // corrupt-checksum (scheduled on the command line at 0.5 s for 0.2 s) and on command.
  mark = daemon.received().size();
  ASSERT_EQ(truck.control("corrupt-checksum 0.2"), "ok");
  std::this_thread::sleep_for(500ms);  // the 0.2 s fault and after: the window examined below
  rx = daemon.received();
  int bad = 0;
  for (std::size_t i = mark; i < rx.size(); ++i) {
    const auto d = decode_frame(rx[i].frame);
    if (!d.ok()) {
      EXPECT_EQ(d.status, CanStatus::BadChecksum) << d.error;
      ++bad;
    }
  }
  EXPECT_NEAR(bad, 4 * 20, 8);
  int early_bad = 0;
  for (std::size_t i = 0; i < 150 * 4 && i < rx.size(); ++i) {
    early_bad += decode_frame(rx[i].frame).status == CanStatus::BadChecksum;
  }
  EXPECT_NEAR(early_bad, 4 * 20, 8);  // the --fault schedule

  // freeze-pose: LocalisationPose repeats verbatim (same counter, same position) while moving.
  mark = daemon.received().size();
  ASSERT_EQ(truck.control("freeze-pose 0.3"), "ok");
  std::this_thread::sleep_for(600ms);  // the 0.3 s fault and after: the window examined below
  rx = daemon.received();
  int repeated = 0;
  {
    AliveCounterTracker tracker;
    for (std::size_t i = mark; i < rx.size(); ++i) {
      if (rx[i].frame.id != LocalisationPose::kId) continue;
      std::uint8_t c = 0;
      ASSERT_TRUE(decode<LocalisationPose>(rx[i].frame, &c).ok());
      repeated += tracker.observe(rx[i].frame.id, c).status == CounterStatus::Repeated;
    }
  }
  EXPECT_NEAR(repeated, 29, 3);

  // driver-override: the bit appears, steering stops following, the truck brakes to a standstill.
  ASSERT_EQ(truck.control("driver-override on"), "ok");
  ASSERT_TRUE(eventually([&] { return daemon.latest<VehicleFeedback>()->driver_override; }, 2s));
  daemon.set({0.3, 0.5, true}, cruise(1.0));
  ASSERT_TRUE(eventually([&] { return daemon.latest<VehicleFeedback>()->standstill; }, 3s));
  std::this_thread::sleep_for(300ms);  // under test: steering stays inactive for 300 ms
  EXPECT_FALSE(daemon.latest<SteeringFeedback>()->active);
  EXPECT_NEAR(daemon.latest<SteeringFeedback>()->angle, 0.0, 1e-4);
  EXPECT_EQ(daemon.latest<VehicleFeedback>()->speed, 0.0);
  ASSERT_EQ(truck.control("driver-override off"), "ok");
  EXPECT_TRUE(eventually([&] { return daemon.latest<SteeringFeedback>()->angle > 0.29; }, 3s));
  EXPECT_TRUE(eventually([&] { return daemon.latest<VehicleFeedback>()->speed > 0.5; }, 3s));
}

TEST(TruckSimProcess, BadCommandLinesExitNonZeroNamingTheField) {
  TempDir dir;
  const std::string out = dir / "out.txt";
  const std::string exe = DOCKPILOT_TRUCKSIM;
  EXPECT_EQ(run_to_end({exe, "--bus-socket", dir / "t", "--initial-state", "1,2,3"}, out), 2);
  EXPECT_NE(slurp(out).find("--initial-state: expected beta,delta,x,y"), std::string::npos)
      << slurp(out);
  EXPECT_EQ(run_to_end({exe, "--bus-socket", dir / "t", "--vehicle", "L1=0"}, out), 2);
  EXPECT_NE(slurp(out).find("--vehicle L1: must be > 0"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_to_end({exe, "--bus-socket", dir / "t", "--vehicle", "L9=1"}, out), 2);
  EXPECT_NE(slurp(out).find("--vehicle L9: unknown key"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_to_end({exe, "--bus-socket", dir / "t", "--plant", "wheel_slip=1"}, out), 2);
  EXPECT_NE(slurp(out).find("--plant wheel_slip: must be in [0, 1)"), std::string::npos);
  EXPECT_EQ(run_to_end({exe, "--bus-socket", dir / "t", "--fault", "explode@1"}, out), 2);
  EXPECT_NE(slurp(out).find("--fault: unknown kind 'explode'"), std::string::npos);
  EXPECT_EQ(run_to_end({exe, "--transport", "datagram"}, out), 2);
  EXPECT_NE(slurp(out).find("--bus-socket: required"), std::string::npos);
  EXPECT_EQ(run_to_end({exe, "--transport", "can"}, out), 2);
  EXPECT_NE(slurp(out).find("transport 'can'"), std::string::npos);
  // SocketCAN on this kernel (or a missing interface elsewhere): a clear message, exit 1.
  EXPECT_EQ(run_to_end({exe, "--transport", "socketcan", "--interface", "dpnosuch0"}, out), 1);
  EXPECT_NE(slurp(out).find("socketcan interface 'dpnosuch0'"), std::string::npos) << slurp(out);
  // --duration ends the run by itself.
  EXPECT_EQ(run_to_end({exe, "--bus-socket", dir / "t", "--duration", "0.2"}, out), 0);
  EXPECT_NE(slurp(out).find("trucksim: 20 steps"), std::string::npos) << slurp(out);
}

}  // namespace
}  // namespace dockpilot::can

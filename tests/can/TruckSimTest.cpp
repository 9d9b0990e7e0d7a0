// TruckSim in simulated time: the truck's safety layer, cruise control, steering ramp and faults,
// deterministic (no process, no clock).
#include "TruckSim.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "can/AliveCounterTracker.hpp"
#include "can/FrameCodec.hpp"

namespace dockpilot {
namespace {

using namespace dockpilot::can;

// Plays the daemon: sends a heartbeat and both commands before every truck step.
struct Daemon {
  TruckSim& truck;
  bool heartbeat = true;
  bool emergency_stop = false;
  SteeringCommand steering{0.0, 0.5, true};
  LongitudinalCommand longitudinal{LongitudinalMode::Cruise, Gear::Forward, 0.0, 0.0, 0.0};
  std::uint8_t counter = 0;
  std::uint16_t seq = 0;

  std::vector<CanFrame> step() {
    if (heartbeat) {
      truck.receive(encode(Heartbeat{DaemonState::Driving, emergency_stop, seq++}, counter).value);
    }
    truck.receive(encode(steering, counter).value);
    truck.receive(encode(longitudinal, counter).value);
    counter = static_cast<std::uint8_t>((counter + 1) % 16);
    return truck.step();
  }
};

template <class M>
std::optional<M> find(const std::vector<CanFrame>& frames) {
  for (const auto& f : frames) {
    if (f.id == M::kId) {
      auto d = decode<M>(f);
      if (d.ok()) return d.value;
    }
  }
  return std::nullopt;
}

TruckSim make_truck(const TruckSimParams& params = {}) {
  return TruckSim(VehicleParams{}, PlantOptions{}, params, TruckAxleState{0.0, 0.0, 10.0, 20.0});
}

TEST(TruckSim, SendsAllFourFramesEveryPeriodWithRunningCounters) {
  auto truck = make_truck();
  AliveCounterTracker tracker;
  for (int i = 0; i < 40; ++i) {
    const auto frames = truck.step();
    ASSERT_EQ(frames.size(), 4u);
    for (const auto& f : frames) {
      const auto d = decode_frame(f);
      ASSERT_TRUE(d.ok()) << d.error;
      const auto c = tracker.observe(f.id, d.value.counter);
      EXPECT_TRUE(c.status == CounterStatus::First || c.status == CounterStatus::Ok);
    }
  }
  const auto pose = find<LocalisationPose>(truck.step());
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->x, 10.0, 0.005);
  EXPECT_NEAR(pose->y, 20.0, 0.005);
}

TEST(TruckSim, WithoutAHeartbeatItNeverMoves) {
  auto truck = make_truck();
  Daemon daemon{truck};
  daemon.heartbeat = false;
  daemon.longitudinal.speed_setpoint = 2.0;
  for (int i = 0; i < 100; ++i) {
    const auto vf = find<VehicleFeedback>(daemon.step());
    ASSERT_TRUE(vf);
    EXPECT_TRUE(vf->fault_heartbeat_lost);
    EXPECT_EQ(vf->speed, 0.0);
  }
}

TEST(TruckSim, CruiseReachesTheSetPointAndHeartbeatLossBrakesToStandstill) {
  auto truck = make_truck();
  Daemon daemon{truck};
  daemon.longitudinal.speed_setpoint = 2.0;
  for (int i = 0; i < 600; ++i) daemon.step();
  EXPECT_NEAR(truck.plant().speed(), 2.0, 1e-3);
  EXPECT_EQ(truck.gear(), Gear::Forward);
  EXPECT_FALSE(truck.safety().stopping());

  daemon.heartbeat = false;
  const double t_lost = truck.time();  // last heartbeat received at this simulated time
  double t_fault = -1, t_stop = -1;
  for (int i = 0; i < 300 && t_stop < 0; ++i) {
    const auto vf = find<VehicleFeedback>(daemon.step());
    ASSERT_TRUE(vf);
    if (vf->fault_heartbeat_lost && t_fault < 0) t_fault = truck.time();
    if (t_fault < 0) {
      EXPECT_NEAR(vf->speed, 2.0, 1e-3);  // nothing happens within the timeout
    }
    if (vf->standstill && t_stop < 0) t_stop = truck.time();
  }
  // Lost when more than 100 ms passed since the last heartbeat: detected at the step after 0.1 s.
  EXPECT_NEAR(t_fault - t_lost, 0.11, 1e-6);
  // Then 2 m/s at 3 m/s^2: 0.667 s to a standstill.
  EXPECT_NEAR(t_stop - t_fault, 2.0 / 3.0, 0.011);
  // It holds the standstill although the cruise command still asks for 2 m/s.
  for (int i = 0; i < 50; ++i) daemon.step();
  EXPECT_EQ(truck.plant().speed(), 0.0);
  // Heartbeat back: the truck drives again.
  daemon.heartbeat = true;
  for (int i = 0; i < 300; ++i) daemon.step();
  EXPECT_GT(truck.plant().speed(), 1.9);
}

TEST(TruckSim, EmergencyStopInTheHeartbeatBrakesAtOnce) {
  auto truck = make_truck();
  Daemon daemon{truck};
  daemon.longitudinal.speed_setpoint = 1.0;
  for (int i = 0; i < 300; ++i) daemon.step();
  const double v0 = truck.plant().speed();
  EXPECT_NEAR(v0, 1.0, 0.01);
  daemon.emergency_stop = true;
  const auto vf = find<VehicleFeedback>(daemon.step());
  ASSERT_TRUE(vf);
  EXPECT_TRUE(vf->fault_emergency_stop);
  EXPECT_NEAR(vf->speed, v0 - 3.0 * 0.01, 0.0005 + 1e-9);  // Speed is sent in mm/s
}

TEST(TruckSim, SteeringRampsAtTheCommandedRateLimit) {
  auto truck = make_truck();
  Daemon daemon{truck};
  daemon.steering = {0.3, 0.2, true};
  double prev = 0.0;
  double t_reach = -1;
  for (int i = 0; i < 250; ++i) {
    const auto sf = find<SteeringFeedback>(daemon.step());
    ASSERT_TRUE(sf);
    EXPECT_TRUE(sf->active);
    EXPECT_LE(sf->angle - prev, 0.2 * 0.01 + 1e-4);  // one quantisation step of slack
    prev = sf->angle;
    if (t_reach < 0 && std::abs(sf->angle - 0.3) < 1e-4) t_reach = truck.time();
  }
  EXPECT_NEAR(t_reach, 1.5, 0.011);
  // The truck's own limit wins over a larger command: 0.6 rad/s (34.37 deg/s).
  daemon.steering = {-0.3, 2.0, true};
  for (int i = 0; i < 50; ++i) daemon.step();
  EXPECT_NEAR(truck.plant().steering(), 0.3 - 0.5 * VehicleParams{}.alpha_rate_max, 1e-9);
  // Disabled: holds the angle.
  daemon.steering.enable = false;
  const double held = truck.plant().steering();
  for (int i = 0; i < 50; ++i) daemon.step();
  EXPECT_EQ(truck.plant().steering(), held);
}

TEST(TruckSim, GearChangesOnlyAtStandstill) {
  auto truck = make_truck();
  Daemon daemon{truck};
  daemon.longitudinal.speed_setpoint = 1.0;
  for (int i = 0; i < 300; ++i) daemon.step();
  daemon.longitudinal.gear = Gear::Reverse;
  for (int i = 0; i < 10; ++i) daemon.step();
  EXPECT_EQ(truck.gear(), Gear::Forward);
  EXPECT_GT(truck.plant().speed(), 0.9);
  daemon.longitudinal.brake_decel = 2.0;
  for (int i = 0; i < 100; ++i) daemon.step();
  daemon.longitudinal.brake_decel = 0.0;
  for (int i = 0; i < 500; ++i) daemon.step();
  EXPECT_EQ(truck.gear(), Gear::Reverse);
  EXPECT_NEAR(truck.plant().speed(), -1.0, 1e-3);
  const auto vf = find<VehicleFeedback>(truck.step());
  EXPECT_EQ(vf->gear, Gear::Reverse);
}

TEST(TruckSim, BadCommandFramesAreIgnoredAndFlagged) {
  auto truck = make_truck();
  Daemon daemon{truck};
  for (int i = 0; i < 20; ++i) daemon.step();
  auto f = encode(SteeringCommand{0.5, 0.5, true}, 0).value;
  f.data[7] ^= 0x01;
  truck.receive(f);
  const auto vf = find<VehicleFeedback>(daemon.step());
  EXPECT_TRUE(vf->fault_command_invalid);
  EXPECT_EQ(truck.counters().invalid_commands, 1u);
  EXPECT_EQ(truck.steering_setpoint(), 0.0);  // the corrupted 0.5 rad never reached the wheel
  // A repeated counter (a stale sender) is rejected too.
  const auto again = encode(Heartbeat{}, daemon.counter).value;
  truck.receive(again);
  truck.receive(again);
  EXPECT_EQ(truck.counters().invalid_commands, 2u);
  for (int i = 0; i < 20; ++i) daemon.step();
  EXPECT_FALSE(find<VehicleFeedback>(daemon.step())->fault_command_invalid);
}

TEST(TruckSim, InjectedFaultsShowOnTheBus) {
  auto truck = make_truck();
  Daemon daemon{truck};
  daemon.longitudinal.speed_setpoint = 1.0;
  // Windows on half periods: the count of affected periods does not depend on rounding.
  truck.schedule_fault(TruckFault::DropFeedback, 0.995, 1.195);
  truck.schedule_fault(TruckFault::CorruptChecksum, 1.995, 2.095);
  truck.schedule_fault(TruckFault::FreezePose, 2.995, 3.195);
  truck.schedule_fault(TruckFault::DriverOverride, 3.995);
  AliveCounterTracker tracker;
  int dropped = 0, bad = 0, repeated = 0, lost = 0, overrides = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = truck.time();
    const auto frames = daemon.step();
    if (frames.empty()) {
      ++dropped;
      EXPECT_GE(t, 0.995);
      EXPECT_LT(t, 1.195);
    }
    for (const auto& f : frames) {
      const auto d = decode_frame(f);
      if (!d.ok()) {
        EXPECT_EQ(d.status, CanStatus::BadChecksum);
        EXPECT_GE(t, 1.995);
        EXPECT_LT(t, 2.095);
        ++bad;
        continue;
      }
      const auto c = tracker.observe(f.id, d.value.counter);
      if (c.status == CounterStatus::Repeated) {
        EXPECT_EQ(f.id, LocalisationPose::kId);
        ++repeated;
      }
      if (c.status == CounterStatus::Lost) ++lost;
      if (f.id == VehicleFeedback::kId) {
        VehicleFeedback vf;
        from_values(d.value.values, vf);
        if (vf.driver_override) {
          ++overrides;
          EXPECT_GE(t, 3.995);
        }
      }
    }
  }
  EXPECT_EQ(dropped, 20);
  EXPECT_EQ(bad, 4 * 10);
  EXPECT_EQ(repeated, 19);  // the pose frozen at its first frame, repeated for the other 19
  EXPECT_GE(lost, 4);       // the counters ran on while frames were dropped or corrupted
  EXPECT_EQ(overrides, 200);
  // Under the override the driver brakes to a standstill and DockPilot's steering is ignored.
  EXPECT_EQ(truck.plant().speed(), 0.0);
  EXPECT_TRUE(truck.safety().driver_override);
}

TEST(TruckSim, MeasurementsOutsideTheMessageSetAreLeftOutNeverWrapped) {
  TruckSim truck(VehicleParams{}, PlantOptions{}, TruckSimParams{},
                 TruckAxleState{0.0, 0.0, 1200.0, 0.0});
  const auto frames = truck.step();
  EXPECT_EQ(frames.size(), 3u);  // no LocalisationPose: x = 1200 m is beyond [-1000, 1000]
  EXPECT_FALSE(find<LocalisationPose>(frames));
  EXPECT_EQ(truck.counters().encode_failures, 1u);
  EXPECT_NE(truck.last_encode_error().find("LocalisationPose.PoseX"), std::string::npos);
}

TEST(TruckSimFaults, NamesParse) {
  for (int i = 0; i < kTruckFaultCount; ++i) {
    const auto f = static_cast<TruckFault>(i);
    EXPECT_EQ(parse_truck_fault(to_string(f)), f);
  }
  EXPECT_FALSE(parse_truck_fault("explode"));
}

}  // namespace
}  // namespace dockpilot

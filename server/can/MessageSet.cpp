#include "can/MessageSet.hpp"

#include "can/FrameCodec.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dockpilot::can {

namespace {

constexpr auto I = ByteOrder::Intel;
constexpr auto M = ByteOrder::Motorola;

SignalSpec value(std::string_view name, unsigned start, unsigned len, ByteOrder order, bool sgn,
                 double factor, double min, double max, std::string_view unit = "") {
  return SignalSpec{name, start, len, order, sgn, factor, 0.0, min, max, unit, SignalRole::Value};
}
SignalSpec flag(std::string_view name, unsigned bit) {
  return value(name, bit, 1, I, false, 1.0, 0.0, 1.0);
}
SignalSpec counter(unsigned start = 48) {
  return SignalSpec{"AliveCounter",          start, 4, I, false, 1.0, 0.0, 0.0, 15.0, "",
                    SignalRole::AliveCounter};
}
SignalSpec checksum() {
  return SignalSpec{"Checksum", 56, 8, I, false, 1.0, 0.0, 0.0, 255.0, "", SignalRole::Checksum};
}

// The table mirrors api/can/dockpilot.dbc line by line; DbcAgreementTest checks that they agree.
std::vector<MessageSpec> build() {
  std::vector<MessageSpec> set;
  set.push_back({"Heartbeat",
                 Heartbeat::kId,
                 8,
                 "DOCKPILOT",
                 {value("DaemonState", 0, 4, I, false, 1.0, 0.0, 5.0), flag("EmergencyStop", 4),
                  value("Sequence", 15, 16, M, false, 1.0, 0.0, 65535.0), counter(), checksum()}});
  set.push_back({"SteeringCommand",
                 SteeringCommand::kId,
                 8,
                 "DOCKPILOT",
                 {value("TargetAngle", 0, 16, I, true, 0.0001, -1.0, 1.0, "rad"),
                  value("RateLimit", 16, 16, I, false, 0.0001, 0.0, 2.0, "rad/s"),
                  flag("Enable", 32), counter(), checksum()}});
  set.push_back(
      {"LongitudinalCommand",
       LongitudinalCommand::kId,
       8,
       "DOCKPILOT",
       {value("Mode", 0, 2, I, false, 1.0, 0.0, 2.0), value("Gear", 2, 2, I, false, 1.0, 0.0, 2.0),
        value("SpeedSetpoint", 4, 14, I, false, 0.001, 0.0, 10.0, "m/s"),
        value("GasRequest", 18, 12, I, false, 0.001, 0.0, 2.0, "m/s^2"),
        value("BrakeDecel", 30, 13, I, false, 0.001, 0.0, 8.0, "m/s^2"), counter(), checksum()}});
  set.push_back({"SteeringFeedback",
                 SteeringFeedback::kId,
                 8,
                 "TRUCK",
                 {value("SteerAngle", 0, 16, I, true, 0.0001, -1.0, 1.0, "rad"),
                  value("SteerRate", 16, 16, I, true, 0.0001, -3.0, 3.0, "rad/s"),
                  flag("SteerActive", 32), counter(), checksum()}});
  set.push_back(
      {"VehicleFeedback",
       VehicleFeedback::kId,
       8,
       "TRUCK",
       {value("Speed", 0, 16, I, true, 0.001, -20.0, 20.0, "m/s"),
        value("Gear", 16, 2, I, false, 1.0, 0.0, 2.0), flag("DriverOverride", 18),
        flag("Standstill", 19), flag("FaultHeartbeatLost", 24), flag("FaultCommandTimeout", 25),
        flag("FaultCommandInvalid", 26), flag("FaultEmergencyStop", 27), counter(), checksum()}});
  // 18-bit positions at 1 cm: +-1310 m representable, [-1000, 1000] m valid (a 200 m yard with a
  // wide margin for the choice of the world origin).
  set.push_back({"LocalisationPose",
                 LocalisationPose::kId,
                 8,
                 "LOCALISATION",
                 {value("PoseX", 0, 18, I, true, 0.01, -1000.0, 1000.0, "m"),
                  value("PoseY", 18, 18, I, true, 0.01, -1000.0, 1000.0, "m"),
                  value("Heading", 36, 16, I, true, 0.0001, -3.1416, 3.1416, "rad"), counter(52),
                  checksum()}});
  set.push_back({"TrailerAngle",
                 TrailerAngle::kId,
                 8,
                 "LOCALISATION",
                 {value("HitchAngle", 0, 16, I, true, 0.0001, -1.6, 1.6, "rad"),
                  value("TrailerHeading", 16, 16, I, true, 0.0001, -3.1416, 3.1416, "rad"),
                  counter(), checksum()}});
  return set;
}

void expect_size(std::span<const double> v, std::size_t n, const char* what) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(n) +
                                " values, got " + std::to_string(v.size()));
  }
}

}  // namespace

std::int64_t SignalSpec::raw_minimum() const {
  // A tolerance of 1e-6 raw steps absorbs the decimal-to-binary error of factor and the limits.
  return static_cast<std::int64_t>(std::ceil((minimum - offset) / factor - 1e-6));
}
std::int64_t SignalSpec::raw_maximum() const {
  return static_cast<std::int64_t>(std::floor((maximum - offset) / factor + 1e-6));
}

const SignalSpec& MessageSpec::counter() const {
  for (const auto& s : signals) {
    if (s.role == SignalRole::AliveCounter) return s;
  }
  throw std::logic_error(std::string(name) + ": no AliveCounter signal");
}
const SignalSpec& MessageSpec::checksum() const {
  for (const auto& s : signals) {
    if (s.role == SignalRole::Checksum) return s;
  }
  throw std::logic_error(std::string(name) + ": no Checksum signal");
}
std::size_t MessageSpec::value_count() const {
  std::size_t n = 0;
  for (const auto& s : signals) n += s.role == SignalRole::Value;
  return n;
}

const std::vector<MessageSpec>& message_set() {
  // Validated once: a broken table is a programming error and must not reach the bus.
  static const std::vector<MessageSpec> set = [] {
    auto s = build();
    for (std::size_t i = 0; i < s.size(); ++i) {
      validate_spec(s[i]);
      for (std::size_t j = 0; j < i; ++j) {
        if (s[j].id == s[i].id) throw std::logic_error(std::string(s[i].name) + ": duplicate id");
      }
    }
    return s;
  }();
  return set;
}

const MessageSpec* find_message(std::uint32_t id) {
  for (const auto& m : message_set()) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

const MessageSpec& message_spec(std::uint32_t id) {
  if (const auto* m = find_message(id)) return *m;
  throw std::out_of_range("no CAN message with id " + std::to_string(id));
}

std::vector<double> to_values(const Heartbeat& m) {
  return {static_cast<double>(m.state), m.emergency_stop ? 1.0 : 0.0,
          static_cast<double>(m.sequence)};
}
std::vector<double> to_values(const SteeringCommand& m) {
  return {m.target_angle, m.rate_limit, m.enable ? 1.0 : 0.0};
}
std::vector<double> to_values(const LongitudinalCommand& m) {
  return {static_cast<double>(m.mode), static_cast<double>(m.gear), m.speed_setpoint, m.gas_request,
          m.brake_decel};
}
std::vector<double> to_values(const SteeringFeedback& m) {
  return {m.angle, m.rate, m.active ? 1.0 : 0.0};
}
std::vector<double> to_values(const VehicleFeedback& m) {
  auto b = [](bool x) { return x ? 1.0 : 0.0; };
  return {m.speed,
          static_cast<double>(m.gear),
          b(m.driver_override),
          b(m.standstill),
          b(m.fault_heartbeat_lost),
          b(m.fault_command_timeout),
          b(m.fault_command_invalid),
          b(m.fault_emergency_stop)};
}
std::vector<double> to_values(const LocalisationPose& m) {
  return {m.x, m.y, m.heading};
}
std::vector<double> to_values(const TrailerAngle& m) {
  return {m.hitch_angle, m.trailer_heading};
}

// Decoded values are range-checked raw integers, so the casts below cannot leave the enums.
void from_values(std::span<const double> v, Heartbeat& m) {
  expect_size(v, 3, "Heartbeat");
  m.state = static_cast<DaemonState>(std::lround(v[0]));
  m.emergency_stop = v[1] != 0.0;
  m.sequence = static_cast<std::uint16_t>(std::lround(v[2]));
}
void from_values(std::span<const double> v, SteeringCommand& m) {
  expect_size(v, 3, "SteeringCommand");
  m.target_angle = v[0];
  m.rate_limit = v[1];
  m.enable = v[2] != 0.0;
}
void from_values(std::span<const double> v, LongitudinalCommand& m) {
  expect_size(v, 5, "LongitudinalCommand");
  m.mode = static_cast<LongitudinalMode>(std::lround(v[0]));
  m.gear = static_cast<Gear>(std::lround(v[1]));
  m.speed_setpoint = v[2];
  m.gas_request = v[3];
  m.brake_decel = v[4];
}
void from_values(std::span<const double> v, SteeringFeedback& m) {
  expect_size(v, 3, "SteeringFeedback");
  m.angle = v[0];
  m.rate = v[1];
  m.active = v[2] != 0.0;
}
void from_values(std::span<const double> v, VehicleFeedback& m) {
  expect_size(v, 8, "VehicleFeedback");
  m.speed = v[0];
  m.gear = static_cast<Gear>(std::lround(v[1]));
  m.driver_override = v[2] != 0.0;
  m.standstill = v[3] != 0.0;
  m.fault_heartbeat_lost = v[4] != 0.0;
  m.fault_command_timeout = v[5] != 0.0;
  m.fault_command_invalid = v[6] != 0.0;
  m.fault_emergency_stop = v[7] != 0.0;
}
void from_values(std::span<const double> v, LocalisationPose& m) {
  expect_size(v, 3, "LocalisationPose");
  m.x = v[0];
  m.y = v[1];
  m.heading = v[2];
}
void from_values(std::span<const double> v, TrailerAngle& m) {
  expect_size(v, 2, "TrailerAngle");
  m.hitch_angle = v[0];
  m.trailer_heading = v[1];
}

}  // namespace dockpilot::can

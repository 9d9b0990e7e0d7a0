#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace dockpilot::can {

/// Bit numbering and byte order exactly as in a DBC file: Intel (@1) signals start at their least
/// significant bit, start_bit = byte * 8 + bit-in-byte, and grow towards higher bytes; Motorola
/// (@0) signals start at their most significant bit (same numbering) and grow towards lower bits
/// of the same byte, then continue at bit 7 of the next byte.
enum class ByteOrder { Intel, Motorola };

/// What a signal is for the codec: payload values are encoded from the caller's values, the alive
/// counter and the checksum are filled in by the codec.
enum class SignalRole { Value, AliveCounter, Checksum };

/// One signal of the message set: raw = round((physical - offset) / factor).
struct SignalSpec {
  std::string_view name;
  unsigned start_bit = 0;
  unsigned length = 0;  ///< [bit] 1..64
  ByteOrder order = ByteOrder::Intel;
  bool is_signed = false;  ///< two's complement raw value
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;  ///< physical minimum, inclusive
  double maximum = 0.0;  ///< physical maximum, inclusive
  std::string_view unit;
  SignalRole role = SignalRole::Value;

  std::int64_t raw_minimum() const;  ///< smallest raw value inside [minimum, maximum]
  std::int64_t raw_maximum() const;  ///< largest raw value inside [minimum, maximum]
};

/// One frame of the message set. The signals are in DBC order; the Value signals, in that order,
/// are the values a caller encodes and a decoder returns.
struct MessageSpec {
  std::string_view name;
  std::uint32_t id = 0;  ///< standard 11-bit identifier
  std::uint8_t dlc = 8;
  std::string_view sender;  ///< DBC node
  std::vector<SignalSpec> signals;

  const SignalSpec& counter() const;   ///< the AliveCounter signal
  const SignalSpec& checksum() const;  ///< the Checksum signal (byte aligned, 8 bit)
  std::size_t value_count() const;     ///< number of Value signals
};

/// The DockPilot bus (api/can/dockpilot.dbc): every frame the daemon and the truck exchange.
const std::vector<MessageSpec>& message_set();

/// The message with this identifier, or nullptr.
const MessageSpec* find_message(std::uint32_t id);

/// The message with this identifier; throws std::out_of_range when it is not in the set.
const MessageSpec& message_spec(std::uint32_t id);

// ---------------------------------------------------------------------------------------------
// Typed messages. Units: [rad], [rad/s], [m], [m/s], [m/s^2]; world ENU, yaw CCW from +x.

/// Run state the daemon announces in its heartbeat.
enum class DaemonState : std::uint8_t {
  Idle = 0,
  Planning = 1,
  Driving = 2,
  Paused = 3,
  Stopping = 4,
  Fault = 5
};
/// Gear: the direction of travel.
enum class Gear : std::uint8_t { Neutral = 0, Forward = 1, Reverse = 2 };
/// Longitudinal mode: how the truck is driven (thesis 5.3: cruise set-point or gas, plus brake).
enum class LongitudinalMode : std::uint8_t { Off = 0, Cruise = 1, Gas = 2 };

/// Daemon -> truck, 0x100.
struct Heartbeat {
  static constexpr std::uint32_t kId = 0x100;
  DaemonState state = DaemonState::Idle;
  bool emergency_stop = false;
  std::uint16_t sequence = 0;
  bool operator==(const Heartbeat&) const = default;
};

/// Daemon -> truck, 0x110.
struct SteeringCommand {
  static constexpr std::uint32_t kId = 0x110;
  double target_angle = 0.0;  ///< [rad] road-wheel angle set-point, + left
  double rate_limit = 0.0;    ///< [rad/s] largest rate towards the set-point
  bool enable = false;
  bool operator==(const SteeringCommand&) const = default;
};

/// Daemon -> truck, 0x111.
struct LongitudinalCommand {
  static constexpr std::uint32_t kId = 0x111;
  LongitudinalMode mode = LongitudinalMode::Off;
  Gear gear = Gear::Neutral;
  double speed_setpoint = 0.0;  ///< [m/s] cruise set-point magnitude
  double gas_request = 0.0;     ///< [m/s^2] drive acceleration magnitude (Gas mode)
  double brake_decel = 0.0;     ///< [m/s^2] deceleration magnitude, 0 = released
  bool operator==(const LongitudinalCommand&) const = default;
};

/// Truck -> daemon, 0x210.
struct SteeringFeedback {
  static constexpr std::uint32_t kId = 0x210;
  double angle = 0.0;  ///< [rad] measured road-wheel angle
  double rate = 0.0;   ///< [rad/s]
  bool active = false;
  bool operator==(const SteeringFeedback&) const = default;
};

/// Truck -> daemon, 0x211.
struct VehicleFeedback {
  static constexpr std::uint32_t kId = 0x211;
  double speed = 0.0;  ///< [m/s] rear-axle speed, negative in reverse
  Gear gear = Gear::Neutral;
  bool driver_override = false;
  bool standstill = false;
  bool fault_heartbeat_lost = false;
  bool fault_command_timeout = false;
  bool fault_command_invalid = false;
  bool fault_emergency_stop = false;
  bool any_fault() const {
    return fault_heartbeat_lost || fault_command_timeout || fault_command_invalid ||
           fault_emergency_stop;
  }
  bool operator==(const VehicleFeedback&) const = default;
};

/// Localisation -> daemon, 0x220: truck rear-axle centre (TruckAxleState x̄, ȳ, beta).
struct LocalisationPose {
  static constexpr std::uint32_t kId = 0x220;
  double x = 0.0;        ///< [m] world ENU
  double y = 0.0;        ///< [m]
  double heading = 0.0;  ///< [rad] beta, (-pi, pi]
  bool operator==(const LocalisationPose&) const = default;
};

/// Localisation -> daemon, 0x221.
struct TrailerAngle {
  static constexpr std::uint32_t kId = 0x221;
  double hitch_angle = 0.0;      ///< [rad] gamma = beta - delta
  double trailer_heading = 0.0;  ///< [rad] delta, (-pi, pi]
  bool operator==(const TrailerAngle&) const = default;
};

/// Conversions between the typed messages and the Value signals in table order.
std::vector<double> to_values(const Heartbeat& m);
std::vector<double> to_values(const SteeringCommand& m);
std::vector<double> to_values(const LongitudinalCommand& m);
std::vector<double> to_values(const SteeringFeedback& m);
std::vector<double> to_values(const VehicleFeedback& m);
std::vector<double> to_values(const LocalisationPose& m);
std::vector<double> to_values(const TrailerAngle& m);
void from_values(std::span<const double> v, Heartbeat& m);
void from_values(std::span<const double> v, SteeringCommand& m);
void from_values(std::span<const double> v, LongitudinalCommand& m);
void from_values(std::span<const double> v, SteeringFeedback& m);
void from_values(std::span<const double> v, VehicleFeedback& m);
void from_values(std::span<const double> v, LocalisationPose& m);
void from_values(std::span<const double> v, TrailerAngle& m);

}  // namespace dockpilot::can

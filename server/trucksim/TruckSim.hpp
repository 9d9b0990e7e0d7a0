#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "can/AliveCounterTracker.hpp"
#include "can/CanFrame.hpp"
#include "can/MessageSet.hpp"
#include "dockpilot/model/PlantModel.hpp"

namespace dockpilot {

/// The truck's own behaviour around the plant: its safety layer, cruise control and gateway.
struct TruckSimParams {
  double heartbeat_timeout = 0.1;  ///< [s] no valid Heartbeat for longer -> brake to standstill
  double command_timeout = 0.1;    ///< [s] no valid Steering/LongitudinalCommand for longer -> stop
  double safety_decel = 3.0;       ///< [m/s^2] safety-layer braking (heartbeat, timeout, e-stop)
  double override_decel = 2.0;     ///< [m/s^2] braking of the driver who took over
  double cruise_gain = 2.0;        ///< [1/s] cruise control: accel = gain * (set-point - speed)
  double max_drive_accel = 1.0;    ///< [m/s^2] largest drive acceleration
  double max_engine_brake = 0.5;   ///< [m/s^2] cruise deceleration without the brake
  double standstill_speed = 0.01;  ///< [m/s] |v| below this is a standstill (gear may change)
  double invalid_hold = 0.1;       ///< [s] FaultCommandInvalid stays set after a bad frame
};

/// Faults the simulated truck can inject into what it puts on the bus.
enum class TruckFault {
  DropFeedback,     ///< no truck/localisation frames at all (counters keep running)
  FreezePose,       ///< LocalisationPose repeats its last frame verbatim (counter stuck)
  CorruptChecksum,  ///< every truck frame carries a wrong checksum
  DriverOverride,   ///< the driver takes over: override bit, commands ignored, truck brakes
};
inline constexpr int kTruckFaultCount = 4;

const char* to_string(TruckFault f);
std::optional<TruckFault> parse_truck_fault(std::string_view s);

/// Why the truck is braking on its own (none of them: it follows the commands).
struct TruckSafetyState {
  bool heartbeat_lost = true;  ///< true until the first heartbeat
  bool command_timeout = true;
  bool command_invalid = false;
  bool emergency_stop = false;
  bool driver_override = false;
  bool stopping() const {
    return heartbeat_lost || command_timeout || emergency_stop || driver_override;
  }
};

/// dockpilot-trucksim's truck, free of I/O and clocks: command frames go in through receive(), each
/// step() advances the plant by one period (PlantOptions::dt) and returns the feedback and
/// localisation frames to put on the bus. Time is the plant's simulated time [s].
///
/// Longitudinal model (thesis 5.3, 6.3.1): cruise control to a set-point or a gas (acceleration)
/// request, a brake deceleration that cuts the drive, gear changes only at standstill. Steering:
/// the set-point ramps to TargetAngle at min(RateLimit, alpha_rate_max), then the plant applies
/// dead time, lag and its own rate and angle limits.
class TruckSim {
 public:
  TruckSim(const VehicleParams& vehicle, const PlantOptions& plant, const TruckSimParams& params,
           const TruckAxleState& initial);

  /// Handles one received frame at the current simulated time. Frames of other ids are ignored;
  /// bad command frames (DLC, checksum, range, repeated counter) are dropped and raise
  /// FaultCommandInvalid for invalid_hold.
  void receive(const can::CanFrame& frame);

  /// Advances one period and returns the frames to send (faults applied).
  std::vector<can::CanFrame> step();

  /// Activates a fault during [start, end) of simulated time.
  void schedule_fault(TruckFault f, double start,
                      double end = std::numeric_limits<double>::infinity());
  /// Ends every active or future window of this fault now.
  void clear_fault(TruckFault f);
  bool fault_active(TruckFault f) const;

  const PlantModel& plant() const { return plant_; }
  double time() const { return plant_.time(); }
  const TruckSafetyState& safety() const { return safety_; }
  can::Gear gear() const { return gear_; }
  double steering_setpoint() const { return setpoint_; }

  struct Counters {
    std::uint64_t commands = 0;          ///< valid command frames
    std::uint64_t invalid_commands = 0;  ///< rejected command frames
    std::uint64_t encode_failures = 0;   ///< feedback values outside the message set (not sent)
  };
  const Counters& counters() const { return counters_; }
  /// The last reason a feedback frame could not be encoded (empty if none).
  const std::string& last_encode_error() const { return last_encode_error_; }

 private:
  struct Window {
    TruckFault fault;
    double start, end;
  };
  void update_safety(double t);
  PlantCommand longitudinal(double t);
  void emit(std::vector<can::CanFrame>& out, std::uint32_t id, const std::vector<double>& values);

  VehicleParams vehicle_;
  TruckSimParams params_;
  PlantModel plant_;
  std::vector<Window> faults_;
  can::AliveCounterTracker rx_counters_;
  TruckSafetyState safety_;
  Counters counters_;
  std::string last_encode_error_;

  std::optional<double> last_heartbeat_, last_steering_, last_longitudinal_;
  double last_invalid_ = -std::numeric_limits<double>::infinity();
  can::Heartbeat heartbeat_;
  can::SteeringCommand steering_cmd_;
  can::LongitudinalCommand longitudinal_cmd_;

  can::Gear gear_ = can::Gear::Neutral;
  double setpoint_ = 0.0;  // [rad] ramped steering set-point
  double prev_steering_ = 0.0;
  std::uint8_t tx_counter_[4] = {0, 0, 0, 0};
  std::optional<can::CanFrame> frozen_pose_;
};

}  // namespace dockpilot

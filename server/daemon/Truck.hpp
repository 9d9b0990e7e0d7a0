#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot::server {

struct Config;
using SteadyTime = std::chrono::steady_clock::time_point;

/// What the control loop knows about the truck at the start of a period. World frame ENU [m],
/// yaw CCW from +x [rad].
struct TruckState {
  TruckAxleState pose;       ///< measured truck rear-axle pose and trailer heading
  double steering = 0.0;     ///< [rad] measured road-wheel angle
  double speed = 0.0;        ///< [m/s] measured speed, < 0 in reverse
  double speed_age_s = 1e9;  ///< [s] age of the speed value (a standstill needs a fresh one)
  /// [s] age of the oldest of the latest feedback messages (CAN; 0 for the in-process truck):
  /// how close the feedback came to the truck's feedback timeout
  double feedback_age_s = 0.0;
  /// Every feedback signal has been received at least once (CAN) - the truck can be driven.
  bool ready = false;
  bool driver_override = false;  ///< the driver has taken over
  /// Non-empty: the feedback cannot be trusted (stale, checksum or alive-counter error, a fault
  /// the truck reports, bus-off). Names the frame and why.
  std::string fault;
  /// `fault` is one the truck itself reports over the bus (its fault bits, bus-off), not a
  /// defect of its feedback seen by the daemon (stale, checksum, counter).
  bool fault_from_truck = false;
  /// When the evidence of `fault` (or of the override) appeared: arrival of the bad frame, or the
  /// moment the feedback became too old.
  SteadyTime fault_at{};
};

/// The run state the daemon announces to the truck (CAN Heartbeat DaemonState).
enum class TruckMode : std::uint8_t { Idle = 0, Driving = 2, Stopping = 4, Fault = 5 };

/// One period's command. accel is along the direction of travel of `gear`.
struct TruckCommand {
  TruckMode mode = TruckMode::Idle;
  bool emergency_stop = false;
  double steering = 0.0;       ///< [rad] road-wheel target, within +-alpha_max
  double steering_rate = 0.0;  ///< [rad/s] rate limit the truck may use towards it
  bool steering_enable = false;
  int gear = 0;        ///< +1 forward, -1 reverse, 0 neutral
  double accel = 0.0;  ///< [m/s^2] > 0 drive, < 0 brake, along the gear's direction
};

/// The truck the control loop drives: the in-process plant model ("sim") or a truck on the CAN
/// bus ("unix" datagram transport to dockpilot-trucksim, "socketcan" for a real bus). All calls
/// come from the control thread unless stated otherwise.
class Truck {
 public:
  virtual ~Truck() = default;

  /// The latest feedback at steady time `now`.
  virtual TruckState read(SteadyTime now) = 0;
  /// Sends (CAN) or applies for one period (sim) the command.
  virtual void command(const TruckCommand& cmd) = 0;

  /// Forget latched feedback errors (checksum, counter) - at the start of a run.
  virtual void clear_faults() {}
  /// Simulated truck only: puts it at `start` with this steering angle; false for a real truck
  /// (it is where it is).
  virtual bool place(const TrailerAxleState& start, double steering) = 0;
  /// Simulated truck only: new vehicle parameters (pose kept).
  virtual void set_vehicle(const VehicleParams& v) = 0;

  /// Starts logging every frame sent and received to a candump file (CAN transports); false when
  /// the truck has no frames to log (sim). Called by ControlLoop::start_run on an API thread
  /// (opening a file may wait on the disk), never while a log is active.
  virtual bool start_log(const std::string& path) = 0;
  /// Stops logging at once; returns what completes the file (flush, close) for another thread to
  /// run - the control thread never waits on the disk. Empty when nothing was logged.
  virtual std::function<void()> stop_log() { return {}; }

  /// Any thread: the emergency stop onto the bus now, not at the next period (CAN); the control
  /// loop keeps commanding it. No-op for the simulated truck (the next period applies it).
  virtual void emergency_now() {}

  virtual std::string transport() const = 0;  ///< "sim", "unix" or "socketcan"
};

/// The truck the configuration names ("can/transport"): SimTruck or CanTruck. Throws
/// std::runtime_error naming the transport when the bus cannot be opened.
std::unique_ptr<Truck> make_truck(const Config& config);

}  // namespace dockpilot::server

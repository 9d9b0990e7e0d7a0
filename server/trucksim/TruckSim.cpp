#include "TruckSim.hpp"

#include <algorithm>
#include <cmath>

#include "can/FrameCodec.hpp"

namespace dockpilot {

using namespace dockpilot::can;

const char* to_string(TruckFault f) {
  switch (f) {
    case TruckFault::DropFeedback:
      return "drop-feedback";
    case TruckFault::FreezePose:
      return "freeze-pose";
    case TruckFault::CorruptChecksum:
      return "corrupt-checksum";
    case TruckFault::DriverOverride:
      return "driver-override";
  }
  return "?";
}

std::optional<TruckFault> parse_truck_fault(std::string_view s) {
  for (int i = 0; i < kTruckFaultCount; ++i) {
    const auto f = static_cast<TruckFault>(i);
    if (s == to_string(f)) return f;
  }
  return std::nullopt;
}

TruckSim::TruckSim(const VehicleParams& vehicle, const PlantOptions& plant,
                   const TruckSimParams& params, const TruckAxleState& initial)
    : vehicle_(vehicle), params_(params), plant_(vehicle, plant, initial) {
  setpoint_ = plant_.steering();
  prev_steering_ = plant_.steering();
}

void TruckSim::schedule_fault(TruckFault f, double start, double end) {
  faults_.push_back({f, start, end});
}

void TruckSim::clear_fault(TruckFault f) {
  const double t = plant_.time();
  for (auto& w : faults_) {
    if (w.fault == f) w.end = std::min(w.end, t);
  }
}

bool TruckSim::fault_active(TruckFault f) const {
  const double t = plant_.time();
  return std::any_of(faults_.begin(), faults_.end(),
                     [&](const Window& w) { return w.fault == f && t >= w.start && t < w.end; });
}

void TruckSim::receive(const CanFrame& frame) {
  const double t = plant_.time();
  const bool command = frame.id == Heartbeat::kId || frame.id == SteeringCommand::kId ||
                       frame.id == LongitudinalCommand::kId;
  if (!command || frame.extended) return;  // not addressed to the truck
  auto reject = [&] {
    ++counters_.invalid_commands;
    last_invalid_ = t;
  };
  const auto d = decode_frame(frame);
  if (!d.ok()) return reject();
  // A repeated counter is a stale sender: never act on it. A jump (lost frames) is tolerated:
  // the timeouts catch a sender that stops.
  if (rx_counters_.observe(frame.id, d.value.counter).status == CounterStatus::Repeated) {
    return reject();
  }
  ++counters_.commands;
  if (frame.id == Heartbeat::kId) {
    from_values(d.value.values, heartbeat_);
    last_heartbeat_ = t;
  } else if (frame.id == SteeringCommand::kId) {
    from_values(d.value.values, steering_cmd_);
    last_steering_ = t;
  } else {
    from_values(d.value.values, longitudinal_cmd_);
    last_longitudinal_ = t;
  }
}

void TruckSim::update_safety(double t) {
  auto stale = [&](const std::optional<double>& last, double timeout) {
    return !last || t - *last > timeout + 1e-9;
  };
  safety_.heartbeat_lost = stale(last_heartbeat_, params_.heartbeat_timeout);
  safety_.command_timeout = stale(last_steering_, params_.command_timeout) ||
                            stale(last_longitudinal_, params_.command_timeout);
  safety_.command_invalid = t - last_invalid_ < params_.invalid_hold;
  safety_.emergency_stop = !safety_.heartbeat_lost && heartbeat_.emergency_stop;
  safety_.driver_override = fault_active(TruckFault::DriverOverride);
}

PlantCommand TruckSim::longitudinal(double) {
  const double dt = plant_.options().dt;
  const double v = plant_.speed();
  const double s = std::abs(v);
  const bool standstill = s < params_.standstill_speed;
  const auto& cmd = longitudinal_cmd_;

  // Gear changes only at standstill, and never while the safety layer holds the truck.
  if (standstill && !safety_.stopping()) gear_ = cmd.gear;
  const int dir = gear_ == Gear::Forward ? 1 : gear_ == Gear::Reverse ? -1 : 0;

  double a = 0.0;  // [m/s^2] along the direction of travel
  if (safety_.driver_override) {
    a = -params_.override_decel;
  } else if (safety_.stopping()) {
    a = -params_.safety_decel;
  } else if (cmd.brake_decel > 0.0) {
    a = -cmd.brake_decel;  // the brake cuts the drive
  } else if (cmd.mode == LongitudinalMode::Cruise) {
    a = std::clamp(params_.cruise_gain * (cmd.speed_setpoint - s), -params_.max_engine_brake,
                   params_.max_drive_accel);
    // Do not overshoot the set-point within one step.
    if (a > 0.0) a = std::min(a, (cmd.speed_setpoint - s) / dt);
  } else if (cmd.mode == LongitudinalMode::Gas) {
    a = std::min(cmd.gas_request, params_.max_drive_accel);
  }
  PlantCommand pc;
  pc.use_accel = true;
  pc.gear = dir;
  pc.accel = dir * a;
  return pc;
}

void TruckSim::emit(std::vector<CanFrame>& out, std::uint32_t id,
                    const std::vector<double>& values) {
  const int k = id == SteeringFeedback::kId   ? 0
                : id == VehicleFeedback::kId  ? 1
                : id == LocalisationPose::kId ? 2
                                              : 3;
  const std::uint8_t counter = tx_counter_[k];
  tx_counter_[k] = static_cast<std::uint8_t>((counter + 1) % 16);  // also for dropped frames
  auto r = encode_frame(message_spec(id), values, counter);
  if (!r.ok()) {
    // Never clamp or wrap a measurement: leave the frame out, the receiver sees it missing.
    ++counters_.encode_failures;
    last_encode_error_ = r.error;
    return;
  }
  out.push_back(r.value);
}

std::vector<CanFrame> TruckSim::step() {
  const double t = plant_.time();
  const double dt = plant_.options().dt;
  update_safety(t);
  // Faults are judged at the start of the period, like the safety state.
  const bool drop = fault_active(TruckFault::DropFeedback);
  const bool freeze = fault_active(TruckFault::FreezePose);
  const bool corrupt = fault_active(TruckFault::CorruptChecksum);

  // Steering set-point: follows the command only when DockPilot has the wheel.
  const bool steering_active = !safety_.driver_override && !safety_.heartbeat_lost &&
                               !safety_.command_timeout && steering_cmd_.enable;
  if (steering_active) {
    const double rate = std::min(steering_cmd_.rate_limit, vehicle_.alpha_rate_max);
    const double target =
        std::clamp(steering_cmd_.target_angle, -vehicle_.alpha_max, vehicle_.alpha_max);
    setpoint_ += std::clamp(target - setpoint_, -rate * dt, rate * dt);
  } else {
    setpoint_ = plant_.steering();  // hold the current angle
  }
  PlantCommand pc = longitudinal(t);
  pc.steering = setpoint_;
  plant_.step(pc);

  std::vector<CanFrame> out;
  const double steering = plant_.steering();
  emit(out, SteeringFeedback::kId,
       to_values(SteeringFeedback{steering, (steering - prev_steering_) / dt, steering_active}));
  prev_steering_ = steering;

  VehicleFeedback vf;
  vf.speed = plant_.speed();
  vf.gear = gear_;
  vf.driver_override = safety_.driver_override;
  vf.standstill = std::abs(plant_.speed()) < params_.standstill_speed;
  vf.fault_heartbeat_lost = safety_.heartbeat_lost;
  vf.fault_command_timeout = safety_.command_timeout;
  vf.fault_command_invalid = safety_.command_invalid;
  vf.fault_emergency_stop = safety_.emergency_stop;
  emit(out, VehicleFeedback::kId, to_values(vf));

  const TruckAxleState& m = plant_.measured();
  const std::size_t pose_index = out.size();
  emit(out, LocalisationPose::kId, to_values(LocalisationPose{m.x, m.y, wrap_angle(m.beta)}));
  const bool pose_sent = out.size() > pose_index;
  emit(out, TrailerAngle::kId,
       to_values(TrailerAngle{hitch_angle(m.beta, m.delta), wrap_angle(m.delta)}));

  // Faults on what goes onto the bus.
  if (freeze) {
    if (!frozen_pose_ && pose_sent) frozen_pose_ = out[pose_index];
    if (frozen_pose_) {
      if (pose_sent) {
        out[pose_index] = *frozen_pose_;
      } else {
        out.insert(out.begin() + static_cast<long>(pose_index), *frozen_pose_);
      }
    }
  } else {
    frozen_pose_.reset();
  }
  if (corrupt) {
    for (auto& f : out) f.data[7] = static_cast<std::uint8_t>(~f.data[7]);
  }
  if (drop) out.clear();
  return out;
}

}  // namespace dockpilot

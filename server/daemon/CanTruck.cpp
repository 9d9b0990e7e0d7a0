#include "daemon/CanTruck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "can/FrameCodec.hpp"
#include "can/RealtimeThread.hpp"

namespace dockpilot::server {

using namespace dockpilot::can;

namespace {

constexpr std::uint32_t kFeedbackIds[4] = {SteeringFeedback::kId, VehicleFeedback::kId,
                                           LocalisationPose::kId, TrailerAngle::kId};

int feedback_index(std::uint32_t id) {
  for (int i = 0; i < 4; ++i)
    if (kFeedbackIds[i] == id) return i;
  return -1;
}

std::string frame_name(std::uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, " (0x%03X)", id);
  const MessageSpec* s = find_message(id);
  return (s ? std::string(s->name) : std::string("frame")) + buf;
}

double ms(SteadyTime::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

}  // namespace

CanTruck::CanTruck(const Params& params) : params_(params), work_(io_.get_executor()) {
  auto r = CanTransport::open(io_, params_.transport);
  if (!r.ok()) throw std::runtime_error("can: " + r.error);
  bus_ = std::move(r.value);
  bus_->start([this](const CanFrame& f) { on_frame(f); },
              [this](const BusEvent& e) { on_bus_event(e); });
  io_thread_ = std::thread([this] {
    if (auto why = set_realtime_priority(params_.realtime_priority); !why.empty())
      spdlog::warn("can reader: normal scheduling ({})", why);
    // Last resort: a handler that throws latches a fault (the control loop stops the truck on
    // it) and the reader goes on; the thread never ends with std::terminate.
    for (;;) {
      try {
        io_.run();
        return;
      } catch (const std::exception& e) {
        spdlog::error("can reader: {}", e.what());
        latch(std::string("internal error in the CAN reader: ") + e.what(),
              std::chrono::steady_clock::now());
      } catch (...) {
        spdlog::error("can reader: non-standard exception");
        latch("internal error in the CAN reader", std::chrono::steady_clock::now());
      }
    }
  });
}

CanTruck::~CanTruck() {
  work_.reset();
  io_.stop();
  if (io_thread_.joinable()) io_thread_.join();
  bus_->stop();  // after the io thread: no handler runs any more
  if (auto finish = stop_log()) finish();
}

std::string CanTruck::transport() const {
  return params_.transport.type == TransportType::SocketCan ? "socketcan" : "unix";
}

void CanTruck::latch(const std::string& why, SteadyTime at) {
  if (!latched_.empty()) return;
  latched_ = why;
  latched_at_ = at;
}

void CanTruck::on_frame(const CanFrame& f) {
  const auto now = std::chrono::steady_clock::now();
  const int k = f.extended ? -1 : feedback_index(f.id);
  if (k < 0) return;  // not a feedback frame (e.g. another node's)
  const auto d = decode_frame(f);
  std::lock_guard lock(mutex_);
  if (!d.ok()) {
    latch(std::string(d.status == CanStatus::BadChecksum ? "checksum error" : "bad frame") +
              " on " + frame_name(f.id) + ": " + d.error,
          now);
    return;
  }
  const CounterCheck c = counters_.observe(f.id, d.value.counter);
  if (c.status == CounterStatus::Repeated) {
    latch("alive counter error on " + frame_name(f.id) + ": counter " +
              std::to_string(d.value.counter) + " repeated (frozen sender)",
          now);
    return;  // never act on a stale frame
  }
  if (c.status == CounterStatus::Lost) {
    latch("alive counter error on " + frame_name(f.id) + ": " + std::to_string(c.lost) +
              " frame(s) lost",
          now);
  }
  switch (k) {
    case 0:
      from_values(d.value.values, steering_);
      break;
    case 1:
      from_values(d.value.values, vehicle_);
      if (vehicle_.driver_override) {
        if (!override_since_) override_since_ = now;
      } else {
        override_since_.reset();
      }
      if (vehicle_.any_fault()) {
        if (!truck_fault_since_) truck_fault_since_ = now;
      } else {
        truck_fault_since_.reset();
      }
      break;
    case 2:
      from_values(d.value.values, pose_);
      break;
    default:
      from_values(d.value.values, trailer_);
      break;
  }
  last_rx_[static_cast<std::size_t>(k)] = now;
}

void CanTruck::on_bus_event(const BusEvent& e) {
  const auto now = std::chrono::steady_clock::now();
  spdlog::warn("can: bus event: {}", e.text);
  if (e.bus_off) {
    std::lock_guard lock(mutex_);
    latch("CAN bus-off: " + e.text, now);
  }
}

TruckState CanTruck::read(SteadyTime now) {
  TruckState s;
  std::lock_guard lock(mutex_);
  s.ready =
      std::all_of(last_rx_.begin(), last_rx_.end(), [](const auto& t) { return t.has_value(); });
  s.pose = {pose_.heading, trailer_.trailer_heading, pose_.x, pose_.y};
  s.steering = steering_.angle;
  s.speed = vehicle_.speed;
  if (last_rx_[1]) s.speed_age_s = std::chrono::duration<double>(now - *last_rx_[1]).count();
  s.driver_override = override_since_.has_value();
  if (s.driver_override) s.fault_at = *override_since_;
  if (!latched_.empty()) {
    s.fault = latched_;
    s.fault_at = latched_at_;
    return s;
  }
  const auto timeout = std::chrono::duration_cast<SteadyTime::duration>(
      std::chrono::duration<double>(params_.feedback_timeout_s));
  for (const auto& t : last_rx_) {
    if (t)
      s.feedback_age_s =
          std::max(s.feedback_age_s, std::chrono::duration<double>(now - *t).count());
  }
  for (int k = 0; k < 4; ++k) {
    const auto& t = last_rx_[static_cast<std::size_t>(k)];
    if (t && now - *t > timeout) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "feedback older than %.0f ms: %s last received %.1f ms ago",
                    params_.feedback_timeout_s * 1e3, frame_name(kFeedbackIds[k]).c_str(),
                    ms(now - *t));
      s.fault = buf;
      s.fault_at = *t + timeout;
      return s;
    }
  }
  if (truck_fault_since_) {
    std::string why;
    auto add = [&](bool on, const char* what) {
      if (on) why += (why.empty() ? "" : ", ") + std::string(what);
    };
    add(vehicle_.fault_heartbeat_lost, "heartbeat lost");
    add(vehicle_.fault_command_timeout, "command timeout");
    add(vehicle_.fault_command_invalid, "invalid command");
    add(vehicle_.fault_emergency_stop, "emergency stop active");
    s.fault = "the truck reports a fault: " + why;
    s.fault_from_truck = true;
    s.fault_at = *truck_fault_since_;
  }
  return s;
}

void CanTruck::clear_faults() {
  std::lock_guard lock(mutex_);
  latched_.clear();
}

void CanTruck::send_locked(const TruckCommand& cmd) {
  Heartbeat hb;
  hb.state = static_cast<DaemonState>(cmd.mode);
  hb.emergency_stop = cmd.emergency_stop;
  hb.sequence = sequence_++;
  SteeringCommand sc;
  sc.target_angle = cmd.steering;
  sc.rate_limit = std::clamp(cmd.steering_rate, 0.0, 2.0);
  sc.enable = cmd.steering_enable;
  LongitudinalCommand lc;
  lc.gear = cmd.gear > 0 ? Gear::Forward : cmd.gear < 0 ? Gear::Reverse : Gear::Neutral;
  if (cmd.gear != 0 && cmd.accel > 0.0 && !cmd.emergency_stop) {
    lc.mode = LongitudinalMode::Gas;
    lc.gas_request = std::min(cmd.accel, 2.0);  // DBC range; the truck caps it lower anyway
  } else {
    lc.mode = LongitudinalMode::Off;
    // Braking is never weakened: beyond the message range it is the largest request.
    lc.brake_decel =
        cmd.gear == 0 && cmd.accel >= 0.0 ? params_.hold_brake : std::min(-cmd.accel, 8.0);
    if (cmd.emergency_stop) lc.brake_decel = 8.0;
    if (lc.brake_decel <= 0.0) lc.brake_decel = 0.0;
  }
  auto send = [&](auto msg, int k) {
    auto f = encode(msg, tx_counter_[k]);
    if (!f.ok()) {
      // Out-of-range commands are refused by the codec, never wrapped: the frame is missing and
      // the truck's command timeout stops it. The control loop's limits make this unreachable.
      if (encode_failures_++ % 100 == 0) spdlog::error("can: command not sent: {}", f.error);
      return;
    }
    tx_counter_[k] = static_cast<std::uint8_t>((tx_counter_[k] + 1) % 16);
    const auto r = bus_->send(f.value);
    (void)r;  // counted in the transport's tx_dropped; the truck's timeouts cover a lost frame
  };
  send(hb, 0);
  send(sc, 1);
  send(lc, 2);
  last_cmd_ = cmd;
}

void CanTruck::command(const TruckCommand& cmd) {
  std::lock_guard lock(tx_mutex_);
  send_locked(cmd);
}

void CanTruck::emergency_now() {
  std::lock_guard lock(tx_mutex_);
  TruckCommand c = last_cmd_;
  c.mode = TruckMode::Stopping;
  c.emergency_stop = true;
  c.accel = -8.0;
  send_locked(c);
}

bool CanTruck::start_log(const std::string& path) {
  if (auto finish = stop_log()) finish();
  log_ = std::make_shared<CandumpWriter>(path);
  bus_->set_log(log_);
  return true;
}

std::function<void()> CanTruck::stop_log() {
  if (!log_) return {};
  if (bus_) bus_->set_log(nullptr);
  // Frames handled right now may still hold the writer; the last reference closes it.
  return [log = std::move(log_)]() mutable {
    log->flush();
    log.reset();
  };
}

}  // namespace dockpilot::server

#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include "can/AliveCounterTracker.hpp"
#include "can/CanTransport.hpp"
#include "can/MessageSet.hpp"
#include "can/PiMutex.hpp"
#include "daemon/Truck.hpp"

namespace dockpilot::server {

/// A truck on the CAN bus (api/can/dockpilot.dbc): dockpilot-trucksim over the AF_UNIX datagram
/// transport ("unix") or a real truck over SocketCAN ("socketcan").
///
/// Reception runs on an io thread of its own: every frame is decoded (DLC, CRC-8, ranges) and its
/// alive counter checked at arrival, and the latest value of each feedback message is kept with
/// its arrival time. A checksum or counter error is latched (with the arrival time) until
/// clear_faults(); staleness (no frame of a feedback message for longer than feedback_timeout) is
/// judged at read(). command() encodes Heartbeat, SteeringCommand and LongitudinalCommand and
/// sends them without blocking, each with its own alive counter.
class CanTruck : public Truck {
 public:
  struct Params {
    can::TransportConfig transport;
    double feedback_timeout_s = 0.1;  ///< [s] older feedback stops the truck
    double hold_brake = 1.0;    ///< [m/s^2] brake request at standstill in neutral (parking hold)
    int realtime_priority = 0;  ///< SCHED_FIFO priority of the reader thread, 0 = none
  };
  /// Opens the bus; throws std::runtime_error naming the transport and why when it cannot.
  explicit CanTruck(const Params& params);
  ~CanTruck() override;

  TruckState read(SteadyTime now) override;
  void command(const TruckCommand& cmd) override;
  void clear_faults() override;
  bool place(const TrailerAxleState&, double) override { return false; }
  void set_vehicle(const VehicleParams&) override {}
  bool start_log(const std::string& path) override;
  std::function<void()> stop_log() override;
  void emergency_now() override;
  std::string transport() const override;

  can::CanTransport::Stats stats() const { return bus_->stats(); }

 private:
  void on_frame(const can::CanFrame& f);
  void on_bus_event(const can::BusEvent& e);
  void latch(const std::string& why, SteadyTime at);  // mutex_ held
  void send_locked(const TruckCommand& cmd);          // tx_mutex_ held

  Params params_;
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::unique_ptr<can::CanTransport> bus_;
  std::thread io_thread_;

  mutable can::PiMutex mutex_;  // reception state (reader and control thread)
  can::AliveCounterTracker counters_;
  can::SteeringFeedback steering_;
  can::VehicleFeedback vehicle_;
  can::LocalisationPose pose_;
  can::TrailerAngle trailer_;
  std::array<std::optional<SteadyTime>, 4> last_rx_;  // steering, vehicle, pose, trailer
  std::string latched_;
  SteadyTime latched_at_{};
  std::optional<SteadyTime> override_since_, truck_fault_since_;

  can::PiMutex tx_mutex_;  // command() on the control thread, emergency_now() from any thread
  std::uint8_t tx_counter_[3] = {0, 0, 0};
  std::uint16_t sequence_ = 0;
  TruckCommand last_cmd_;
  std::uint64_t encode_failures_ = 0;
  std::shared_ptr<can::CandumpWriter> log_;
};

}  // namespace dockpilot::server

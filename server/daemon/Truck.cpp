#include "daemon/Truck.hpp"

#include "daemon/CanTruck.hpp"
#include "daemon/Config.hpp"
#include "daemon/SimTruck.hpp"

namespace dockpilot::server {

std::unique_ptr<Truck> make_truck(const Config& config) {
  if (config.can.transport == "sim")
    return std::make_unique<SimTruck>(config.vehicle, config.plant, config.sim_initial);
  CanTruck::Params p;
  p.transport.type = config.can.transport == "socketcan" ? can::TransportType::SocketCan
                                                         : can::TransportType::Datagram;
  p.transport.interface = config.can.interface;
  p.transport.local_path = config.can.local;
  p.transport.peer_path = config.can.remote;
  p.feedback_timeout_s = config.can.feedback_timeout_s;
  p.realtime_priority = config.control.realtime_priority;
  return std::make_unique<CanTruck>(p);
}

}  // namespace dockpilot::server

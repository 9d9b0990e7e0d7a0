#include "daemon/SimTruck.hpp"

namespace dockpilot::server {

SimTruck::SimTruck(const VehicleParams& vehicle, const PlantOptions& plant,
                   const TrailerAxleState& initial)
    : vehicle_(vehicle),
      options_(plant),
      plant_(std::make_unique<PlantModel>(vehicle, plant, to_truck_axle(initial, vehicle))) {}

TruckState SimTruck::read(SteadyTime) {
  TruckState s;
  s.pose = plant_->measured();
  s.steering = plant_->steering();
  s.speed = plant_->speed();
  s.speed_age_s = 0.0;
  s.ready = true;
  return s;
}

void SimTruck::command(const TruckCommand& cmd) {
  PlantCommand pc;
  pc.steering = cmd.steering;
  pc.use_accel = true;
  pc.gear = cmd.gear;
  pc.accel = cmd.gear * cmd.accel;
  if (cmd.gear == 0) pc.accel = 0.0;
  plant_->step(pc);
}

bool SimTruck::place(const TrailerAxleState& start, double steering) {
  plant_ = std::make_unique<PlantModel>(vehicle_, options_, to_truck_axle(start, vehicle_),
                                        steering, 0.0);
  return true;
}

void SimTruck::set_vehicle(const VehicleParams& v) {
  vehicle_ = v;
  plant_ = std::make_unique<PlantModel>(v, options_, plant_->truth(), plant_->steering(), 0.0);
}

}  // namespace dockpilot::server

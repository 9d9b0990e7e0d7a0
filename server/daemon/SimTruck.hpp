#pragma once

#include <memory>

#include "daemon/Truck.hpp"
#include "dockpilot/model/PlantModel.hpp"

namespace dockpilot::server {

/// The in-process simulated truck ("can.transport": "sim"): PlantModel advanced by one period per
/// command(). Its feedback is always fresh and valid; it never overrides.
class SimTruck : public Truck {
 public:
  SimTruck(const VehicleParams& vehicle, const PlantOptions& plant,
           const TrailerAxleState& initial);

  TruckState read(SteadyTime now) override;
  void command(const TruckCommand& cmd) override;
  bool place(const TrailerAxleState& start, double steering) override;
  void set_vehicle(const VehicleParams& v) override;
  bool start_log(const std::string&) override { return false; }
  std::string transport() const override { return "sim"; }

  const PlantModel& plant() const { return *plant_; }

 private:
  VehicleParams vehicle_;
  PlantOptions options_;
  std::unique_ptr<PlantModel> plant_;
};

}  // namespace dockpilot::server

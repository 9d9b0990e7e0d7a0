#include "dockpilot/collision/VehicleFootprint.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dockpilot {
namespace {

void validate(const Footprint& f, const char* name) {
  const std::string n(name);
  if (!std::isfinite(f.length) || f.length <= 0.0)
    throw std::invalid_argument("/vehicle/" + n + "/length: must be finite and > 0");
  if (!std::isfinite(f.width) || f.width <= 0.0)
    throw std::invalid_argument("/vehicle/" + n + "/width: must be finite and > 0");
  if (!std::isfinite(f.rear_overhang) || f.rear_overhang < 0.0 || f.rear_overhang >= f.length)
    throw std::invalid_argument("/vehicle/" + n + "/rear_overhang: must be in [0, length)");
}

}  // namespace

VehicleFootprint::VehicleFootprint(const VehicleParams& params) : params_(params) {
  validate(params.truck, "truck");
  validate(params.trailer, "trailer");
  if (!std::isfinite(params.L1) || !std::isfinite(params.H))
    throw std::invalid_argument("/vehicle/L1, /vehicle/H: must be finite");
  truck_center_ = 0.5 * params.truck.length - params.truck.rear_overhang;
  trailer_center_ = 0.5 * params.trailer.length - params.trailer.rear_overhang;
}

BodyRects VehicleFootprint::pose(const TruckAxleState& s) const {
  return pose(s, std::cos(s.beta), std::sin(s.beta), std::cos(s.delta), std::sin(s.delta));
}

BodyRects VehicleFootprint::pose(const TruckAxleState& s, double cb, double sb, double cd,
                                 double sd) const {
  // Trailer axle = hitch - L1 (cos delta, sin delta), hitch = truck axle + H (cos beta, sin beta).
  const double tx = s.x + params_.H * cb - params_.L1 * cd;
  const double ty = s.y + params_.H * sb - params_.L1 * sd;
  BodyRects r;
  r.truck = {{s.x + truck_center_ * cb, s.y + truck_center_ * sb},
             cb,
             sb,
             0.5 * params_.truck.length,
             0.5 * params_.truck.width};
  r.trailer = {{tx + trailer_center_ * cd, ty + trailer_center_ * sd},
               cd,
               sd,
               0.5 * params_.trailer.length,
               0.5 * params_.trailer.width};
  return r;
}

}  // namespace dockpilot

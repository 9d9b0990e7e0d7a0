#pragma once

#include "dockpilot/collision/OrientedRect.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// The two posed body rectangles of a truck-trailer configuration.
struct BodyRects {
  OrientedRect truck;
  OrientedRect trailer;
};

/// Poses the truck and trailer footprints (VehicleParams::truck / ::trailer) from a truck-axle
/// configuration P̄ = [beta, delta, x̄, ȳ]: the truck body lies along beta with its rear axle at
/// (x̄, ȳ); the trailer body lies along delta with its axle at to_trailer_axle(P̄), i.e.
/// (x̄, ȳ) + H (cos beta, sin beta) - L1 (cos delta, sin delta) (3.1).
class VehicleFootprint {
 public:
  /// Throws std::invalid_argument when a footprint has a non-positive or non-finite length or
  /// width, or a rear overhang outside [0, length).
  explicit VehicleFootprint(const VehicleParams& params);

  const VehicleParams& params() const { return params_; }

  /// Distance from the truck rear axle forward to the truck rectangle's centre [m].
  double truck_center_offset() const { return truck_center_; }
  /// Distance from the trailer axle forward to the trailer rectangle's centre [m].
  double trailer_center_offset() const { return trailer_center_; }

  BodyRects pose(const TruckAxleState& s) const;
  /// Same with cos/sin of beta and delta already computed.
  BodyRects pose(const TruckAxleState& s, double cb, double sb, double cd, double sd) const;

 private:
  VehicleParams params_;
  double truck_center_;
  double trailer_center_;
};

}  // namespace dockpilot

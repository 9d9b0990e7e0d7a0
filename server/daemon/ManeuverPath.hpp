#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "model/TruckTrailerState.hpp"
#include "model/VehicleParams.hpp"

namespace dockpilot::server {

/// The reference of one maneuver for its guidance point: the truck rear axle forward, the
/// trailer axle in reverse (5.1). heading is the direction of travel along increasing s.
struct GuidePoint {
  double x = 0.0, y = 0.0;  ///< [m] world ENU
  double heading = 0.0;     ///< [rad] direction of travel
  double s = 0.0;           ///< [m] arc length of the guidance point
};

struct ManeuverPath {
  bool reverse = false;
  std::vector<GuidePoint> points;  ///< at least 2, strictly increasing s
  double initial_steering = 0.0;   ///< [rad] steering angle at the maneuver start
  TrailerAxleState start;          ///< planned configuration at the start
  TrailerAxleState end;            ///< planned configuration at the end
  double length() const { return points.back().s; }

  struct Projection {
    double s = 0.0;        ///< [m] arc length of the foot point
    double e_lat = 0.0;    ///< [m] > 0 when the point is left of the path (along travel)
    double heading = 0.0;  ///< [rad] path heading at the foot point
  };
  /// Projection searched in [hint - 1 m, hint + window]; beyond the end the last segment is
  /// extended so the lateral error stays meaningful.
  Projection project(double x, double y, double hint, double window = 5.0) const;
  /// The path point `lookahead` metres (Euclidean) from (x, y), searched forward from `from_s`;
  /// the end extended along its tangent when the remaining path is closer than that.
  GuidePoint lookahead(double x, double y, double from_s, double lookahead) const;
};

/// A plan (issue 4 format) ready to execute.
struct ExecutablePlan {
  std::vector<ManeuverPath> maneuvers;
  TrailerAxleState goal;  ///< final configuration (end of the last maneuver)
};

/// Decodes the "maneuvers" of a plan. Throws std::invalid_argument naming the field when a
/// maneuver has fewer than two distinct samples or a bad direction.
ExecutablePlan executable_plan_from_json(const nlohmann::json& plan, const VehicleParams& vehicle);

}  // namespace dockpilot::server

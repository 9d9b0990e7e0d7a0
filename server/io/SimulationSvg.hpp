#pragma once

#include <string>

#include "dockpilot/control/ClosedLoopSimulator.hpp"
#include "io/SimulationJson.hpp"
#include "io/SvgWriter.hpp"

namespace dockpilot::io {

/// Corners of a body footprint (counter-clockwise) for a body whose rear axle centre is at
/// (x, y) with heading yaw [rad], world frame [m]: dockpilot::footprint_corners (the one corner
/// computation, scene/SceneGeometry) as SVG points.
std::vector<svg::Vec2> footprint_points(double x, double y, double yaw, const Footprint& f);

/// The plot of one `dockpilot simulate` run: the path with the truck-axle and trailer-axle
/// traces and a few footprints along the way (equal aspect, metres), then lateral error,
/// steering angle (command and actual, with +-alpha_max) and hitch angle (with the reference
/// and +-gamma_max) against time.
std::string simulation_svg(const SimulationInput& in, const SimulationResult& result);

}  // namespace dockpilot::io

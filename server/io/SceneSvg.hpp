#pragma once

#include <string>

#include "io/SvgWriter.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Drawing options of scene_svg().
struct SceneSvgOptions {
  double px_per_m = 10.0;    ///< [px/m] scale (same on both axes)
  double margin_m = 4.0;     ///< [m] space drawn around the workspace and the grid
  bool target_ghost = true;  ///< draw the vehicle's footprint at the target slot's final pose
};

/// SVG picture of a scene, world y up: workspace, occupied cells, static obstacles coloured by
/// type with their safety zone as a halo (the shape grown by the zone: a stroke of twice the
/// margin with round joins is exactly the Minkowski sum with a disc), moving objects at their
/// current pose with the predicted trajectory and ghosts at the predicted poses (halo grown by
/// unpredicted_extra as well when there is no prediction), slots with their ids (target
/// highlighted), and the truck and trailer footprints at the initial pose.
std::string scene_svg(const Scenario& s, const SceneSvgOptions& opt = {});

/// The scene layers of scene_svg() (workspace, occupancy, slots, target ghost, static and moving
/// obstacles, the vehicle at its initial pose) drawn into `doc` through `view` (world y up), so
/// other pictures (the run plot of `dockpilot run --svg`) show the same scene under their data.
void draw_scene(svg::SvgDocument& doc, const svg::ViewTransform& view, const Scenario& s,
                const SceneSvgOptions& opt = {});

/// Colour used for an obstacle type (also in the legend).
const char* obstacle_colour(ObstacleType t);

}  // namespace dockpilot

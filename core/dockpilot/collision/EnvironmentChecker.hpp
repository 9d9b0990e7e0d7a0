#pragma once

#include <optional>

#include "dockpilot/collision/CircleCover.hpp"
#include "dockpilot/collision/IntegralImage.hpp"
#include "dockpilot/collision/VehicleFootprint.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Parameters of level 1.
struct EnvironmentCheckParams {
  /// [m] longest footprint segment one middle circle covers (CircleCover). Smaller = tighter
  /// cover beside the body (fewer false positives), more look-ups.
  double circle_spacing = 0.5;
  /// Circles across the width in each end slab (CircleCover); 1 = no end slabs.
  int end_pieces = 4;
  /// Axis-aligned rectangles per circle (CircleCover); 1 = bounding square.
  int rects_per_circle = 3;
  /// Ask the integral image about each body's bounding box first and skip its circles when the
  /// box holds no occupied cell (a sound shortcut: the box contains the footprint).
  bool aabb_prefilter = true;
};

/// Level 1 of the two-level collision check (thesis 4.4, Figure 4.11): the maneuverable space.
/// A pose collides when a body leaves the workspace bounds (exact: a rectangle is inside an
/// axis-aligned box iff its bounding box is) or when the circle-rectangle cover of a body meets an
/// occupied grid cell, answered by the integral image in O(1) per rectangle (4.13), (4.14).
///
/// Conservative by construction: the circles cover the footprint, the rectangles cover the
/// circles, and the cell range of each rectangle is rounded outward, so a pose whose footprint
/// touches an occupied cell is never reported free. Cells outside the grid count as free (the
/// workspace bounds are checked separately).
class EnvironmentChecker {
 public:
  /// Throws std::invalid_argument naming the field when the workspace is empty or not finite,
  /// the grid inconsistent, or the parameters out of range.
  EnvironmentChecker(const Workspace& workspace, const std::optional<OccupancyGrid>& grid,
                     const VehicleParams& vehicle, const EnvironmentCheckParams& params = {});

  /// True when a body rectangle, grown by `inflation` [m] on every side, leaves the workspace.
  bool outside_workspace(const BodyRects& bodies, double inflation = 0.0) const;
  /// True when the cover of a body, for footprints grown by `inflation` [m], meets an occupied
  /// cell (the circle radius grows by inflation).
  bool grid_collides(const BodyRects& bodies, double inflation = 0.0) const;
  /// Level 1: outside_workspace || grid_collides.
  bool collides(const BodyRects& bodies, double inflation = 0.0) const {
    return outside_workspace(bodies, inflation) || grid_collides(bodies, inflation);
  }

  const CircleCover& truck_cover() const { return truck_cover_; }
  const CircleCover& trailer_cover() const { return trailer_cover_; }
  const IntegralImage& integral_image() const { return image_; }
  const Workspace& workspace() const { return workspace_; }

 private:
  bool body_collides(const OrientedRect& body, const CircleCover& cover, double inflation) const;

  Workspace workspace_;
  EnvironmentCheckParams params_;
  IntegralImage image_;
  CircleCover truck_cover_;
  CircleCover trailer_cover_;
};

}  // namespace dockpilot

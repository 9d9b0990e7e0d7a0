#pragma once

#include <vector>

#include "model/VehicleParams.hpp"

namespace dockpilot {

/// Half extents of one axis-aligned rectangle of a circle's rectangle cover, for a unit radius.
struct UnitRect {
  double half_x = 1.0;
  double half_y = 1.0;
};

/// Circle-rectangle decomposition of one body footprint (thesis 4.4, ref. [40]).
///
/// Circles: the footprint rectangle (length L, width W) is cut along its length into n equal
/// segments L/n x W; each segment is inscribed in a circle of radius r = sqrt((L/2n)^2 + (W/2)^2)
/// centred on it, so the circles cover the footprint exactly (no part of the rectangle is left
/// out) and, being rotation invariant, only their centres move with the pose.
///
/// Rectangles: each circle is covered by k axis-aligned rectangles centred on it, rectangle j
/// (1..k) with half extents r (cos phi_{j-1}, sin phi_j), phi_j = j pi / (2k). A point of the
/// circle at angle theta in [phi_{j-1}, phi_j] (any quadrant, by symmetry) has |x| <= r cos
/// phi_{j-1} and |y| <= r sin phi_j, so the union covers the disc; k = 1 is the circumscribed
/// square. The cover overshoots the circle by at most r (sqrt(1 + sin(pi/2k)) - 1).
class CircleCover {
 public:
  /// circles >= 1, rects_per_circle >= 1; throws std::invalid_argument otherwise.
  CircleCover(const Footprint& footprint, int circles, int rects_per_circle);

  /// Circles needed so that no segment is longer than max_segment [m]: ceil(L / max_segment).
  static int circles_for(const Footprint& footprint, double max_segment);

  int circles() const { return static_cast<int>(offsets_.size()); }
  /// [m] circle radius.
  double radius() const { return radius_; }
  /// [m] half length L / 2n of the footprint segment inscribed in each circle.
  double segment_half_length() const { return segment_half_; }
  /// [m] centre of circle i along the body heading, measured from the footprint rectangle's
  /// centre (forward positive).
  const std::vector<double>& offsets() const { return offsets_; }
  /// Rectangle cover of a unit circle; scale by the (inflated) radius.
  const std::vector<UnitRect>& unit_rects() const { return rects_; }

 private:
  double radius_ = 0.0;
  double segment_half_ = 0.0;
  std::vector<double> offsets_;
  std::vector<UnitRect> rects_;
};

}  // namespace dockpilot

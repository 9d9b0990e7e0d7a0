#pragma once

#include <vector>

#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot {

/// Half extents of one axis-aligned rectangle of a circle's rectangle cover, for a unit radius.
struct UnitRect {
  double half_x = 1.0;
  double half_y = 1.0;
};

/// One piece of the footprint: a sub-rectangle (half extents along x half_length, across
/// half_width, body frame) centred at (along, across) from the footprint rectangle's centre, and
/// the circle of radius hypot(half_length, half_width) it is inscribed in.
struct CoverPiece {
  double along = 0.0;        ///< [m] forward of the footprint centre
  double across = 0.0;       ///< [m] left of the footprint centre
  double half_length = 0.0;  ///< [m]
  double half_width = 0.0;   ///< [m]
  double radius = 0.0;       ///< [m]
};

/// A run of consecutive pieces along the body, [first, last), spanning [along_min, along_max]
/// of the body frame (full width): asked about as one box before its pieces.
struct CoverChunk {
  double along_min = 0.0;  ///< [m]
  double along_max = 0.0;  ///< [m]
  int first = 0;
  int last = 0;
};

/// Circle-rectangle decomposition of one body footprint (thesis 4.4, ref. [40]).
///
/// Circles: the footprint rectangle (length L, width W) is tiled by sub-rectangles, each
/// inscribed in a circle centred on it, so the circles cover the footprint exactly and, being
/// rotation invariant, only their centres move with the pose. The middle of the body is cut along
/// its length into n segments of at most `circle_spacing` x W; one such circle (radius about W/2)
/// would bulge far beyond the front and rear faces, so each end gets a slab of depth
/// d = r - a (r, a: radius and half length of a middle segment, i.e. the middle circles end
/// flush with the faces) cut across the width into `end_pieces` and along its depth into as
/// many rows as keep the end pieces about square, each in a smaller circle.
///
/// Rectangles: each circle is covered by k axis-aligned rectangles centred on it, rectangle j
/// (0..k-1) with half extents r (cos phi_j, sin phi_{j+1}), phi_j = j pi / (2k). A point of the
/// circle at angle theta in [phi_j, phi_{j+1}] (any quadrant, by symmetry) has |x| <= r cos phi_j
/// and |y| <= r sin phi_{j+1}, so the union covers the disc; k = 1 is the circumscribed square.
/// The union overshoots the circle by at most r (sqrt(1 + sin(pi/2k)) - 1). At check time each
/// rectangle is also clipped to the bounding box of its piece (which holds the piece too).
class CircleCover {
 public:
  /// circle_spacing > 0, end_pieces >= 1 (1: no end slabs, the segments run to the faces),
  /// rects_per_circle >= 1; throws std::invalid_argument otherwise.
  /// chunk_length > 0 [m]: the pieces are grouped into runs about that long, so that a check
  /// can skip a whole run when the box around it holds no occupied cell.
  CircleCover(const Footprint& footprint, double circle_spacing, int end_pieces,
              int rects_per_circle, double chunk_length = 3.0);

  /// Pieces ordered by `along` (rear to front).
  const std::vector<CoverPiece>& pieces() const { return pieces_; }
  /// Pieces grouped into chunks of about chunk_length [m] along the body (see constructor).
  const std::vector<CoverChunk>& chunks() const { return chunks_; }
  int circles() const { return static_cast<int>(pieces_.size()); }
  /// Rectangle cover of a unit circle; scale by the (inflated) radius.
  const std::vector<UnitRect>& unit_rects() const { return rects_; }

 private:
  std::vector<CoverPiece> pieces_;
  std::vector<CoverChunk> chunks_;
  std::vector<UnitRect> rects_;
};

}  // namespace dockpilot

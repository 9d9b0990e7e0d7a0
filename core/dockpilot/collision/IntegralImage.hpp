#pragma once

#include <cstdint>
#include <vector>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Integral image of an occupancy grid (4.13): I(c, r) = number of occupied cells with column < c
/// and row < r, stored with one row and column of zero padding so that the count of any cell
/// rectangle is four look-ups (4.14). Built once per grid update, O(width x height).
class IntegralImage {
 public:
  IntegralImage() = default;
  /// Throws std::invalid_argument when the grid is inconsistent (non-positive size or
  /// resolution, non-finite origin, cells.size() != width * height).
  explicit IntegralImage(const OccupancyGrid& grid);

  bool empty() const { return width_ == 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  double origin_x() const { return origin_x_; }
  double origin_y() const { return origin_y_; }
  double resolution() const { return resolution_; }

  /// (4.14): occupied cells in columns [c0, c1] x rows [r0, r1] (inclusive), clipped to the
  /// grid; 0 when the clipped range is empty.
  std::int32_t count_cells(int c0, int r0, int c1, int r1) const;

  /// Occupied cells whose closed square meets the closed world rectangle [x0, x1] x [y0, y1]
  /// [m], or a superset of them: the cell indices are rounded outward (by 1e-6 cell), so a cell
  /// that only touches the rectangle, or lies within floating-point noise of it, counts. Cells
  /// outside the grid are free. A NaN coordinate counts as occupied (1).
  std::int32_t count_world(double x0, double y0, double x1, double y1) const;

  /// Raw padded image value I(c, r), 0 <= c <= width, 0 <= r <= height (4.13).
  std::int32_t at(int c, int r) const { return data_[static_cast<std::size_t>(r) * stride_ + c]; }

 private:
  int width_ = 0, height_ = 0, stride_ = 0;
  double origin_x_ = 0.0, origin_y_ = 0.0, resolution_ = 1.0, inv_resolution_ = 1.0;
  std::vector<std::int32_t> data_;
};

}  // namespace dockpilot

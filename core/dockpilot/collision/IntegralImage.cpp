#include "dockpilot/collision/IntegralImage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dockpilot {
namespace {

/// floor() to int for values well inside the int range (callers clamp first).
inline int floor_int(double v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<double>(i));
}

}  // namespace

IntegralImage::IntegralImage(const OccupancyGrid& grid) {
  if (grid.width <= 0) throw std::invalid_argument("/grid/width: must be > 0");
  if (grid.height <= 0) throw std::invalid_argument("/grid/height: must be > 0");
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0.0)
    throw std::invalid_argument("/grid/resolution: must be finite and > 0");
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y))
    throw std::invalid_argument("/grid/origin: must be finite");
  if (grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height)
    throw std::invalid_argument("/grid/cells: must hold width * height values");
  width_ = grid.width;
  height_ = grid.height;
  stride_ = width_ + 1;
  origin_x_ = grid.origin_x;
  origin_y_ = grid.origin_y;
  resolution_ = grid.resolution;
  inv_resolution_ = 1.0 / grid.resolution;
  data_.assign(static_cast<std::size_t>(stride_) * (height_ + 1), 0);
  // (4.13), row by row: I(c+1, r+1) = I(c+1, r) + sum of row r up to column c.
  for (int r = 0; r < height_; ++r) {
    std::int32_t row_sum = 0;
    const std::int32_t* below = &data_[static_cast<std::size_t>(r) * stride_];
    std::int32_t* out = &data_[static_cast<std::size_t>(r + 1) * stride_];
    for (int c = 0; c < width_; ++c) {
      row_sum += grid.cells[static_cast<std::size_t>(r) * width_ + c] != 0 ? 1 : 0;
      out[c + 1] = below[c + 1] + row_sum;
    }
  }
}

std::int32_t IntegralImage::count_cells(int c0, int r0, int c1, int r1) const {
  c0 = std::max(c0, 0);
  r0 = std::max(r0, 0);
  c1 = std::min(c1, width_ - 1);
  r1 = std::min(r1, height_ - 1);
  if (c0 > c1 || r0 > r1) return 0;
  // (4.14) on the padded image.
  return at(c1 + 1, r1 + 1) - at(c0, r1 + 1) - at(c1 + 1, r0) + at(c0, r0);
}

std::int32_t IntegralImage::count_world(double x0, double y0, double x1, double y1) const {
  if (width_ == 0) return 0;
  // Cell c covers [c, c+1) in grid units; the closed rectangle [u0, u1] meets the closed square of
  // every c with floor(u0) - (u0 is integral) <= c <= floor(u1). Growing the range by a tiny
  // amount instead of testing integrality rounds outward and absorbs rounding in the transform.
  constexpr double kOutward = 1e-6;  // [cells]
  if (std::isnan(x0 + y0 + x1 + y1)) return 1;
  const double lim = 4.0 * (std::max(width_, height_) + 2);
  const double u0 = std::clamp((x0 - origin_x_) * inv_resolution_ - kOutward, -2.0, lim);
  const double u1 = std::clamp((x1 - origin_x_) * inv_resolution_ + kOutward, -2.0, lim);
  const double v0 = std::clamp((y0 - origin_y_) * inv_resolution_ - kOutward, -2.0, lim);
  const double v1 = std::clamp((y1 - origin_y_) * inv_resolution_ + kOutward, -2.0, lim);
  return count_cells(floor_int(u0), floor_int(v0), floor_int(u1), floor_int(v1));
}

}  // namespace dockpilot

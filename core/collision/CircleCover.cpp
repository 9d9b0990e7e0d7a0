#include "collision/CircleCover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

CircleCover::CircleCover(const Footprint& footprint, int circles, int rects_per_circle) {
  if (circles < 1) throw std::invalid_argument("circles: must be >= 1");
  if (rects_per_circle < 1) throw std::invalid_argument("rects_per_circle: must be >= 1");
  const double seg = footprint.length / circles;
  segment_half_ = 0.5 * seg;
  radius_ = std::hypot(segment_half_, 0.5 * footprint.width);
  offsets_.resize(static_cast<std::size_t>(circles));
  for (int i = 0; i < circles; ++i) offsets_[i] = -0.5 * footprint.length + (i + 0.5) * seg;
  const double step = 0.5 * std::numbers::pi / rects_per_circle;
  rects_.resize(static_cast<std::size_t>(rects_per_circle));
  for (int j = 0; j < rects_per_circle; ++j) {
    // Exact ends: cos(0) = 1 and sin(pi/2) = 1, so the extreme rectangles reach the full radius.
    rects_[j].half_x = j == 0 ? 1.0 : std::cos(j * step);
    rects_[j].half_y = j == rects_per_circle - 1 ? 1.0 : std::sin((j + 1) * step);
  }
}

int CircleCover::circles_for(const Footprint& footprint, double max_segment) {
  if (!(max_segment > 0.0) || !std::isfinite(max_segment))
    throw std::invalid_argument("circle_spacing: must be finite and > 0");
  return std::max(1, static_cast<int>(std::ceil(footprint.length / max_segment - 1e-9)));
}

}  // namespace dockpilot

#include "dockpilot/collision/CircleCover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

CircleCover::CircleCover(const Footprint& footprint, double circle_spacing, int end_pieces,
                         int rects_per_circle, double chunk_length) {
  if (!std::isfinite(chunk_length) || !(chunk_length > 0.0))
    throw std::invalid_argument("chunk_length: must be finite and > 0");
  if (!std::isfinite(circle_spacing) || !(circle_spacing > 0.0))
    throw std::invalid_argument("circle_spacing: must be finite and > 0");
  if (end_pieces < 1 || end_pieces > 64)
    throw std::invalid_argument("end_pieces: must be in [1, 64]");
  if (rects_per_circle < 1 || rects_per_circle > 64)
    throw std::invalid_argument("rects_per_circle: must be in [1, 64]");
  const double L = footprint.length, hw = 0.5 * footprint.width;
  // Depth of the end slabs: the middle circles (half length a0 = spacing / 2) end flush with
  // the faces. Slabs that would leave no middle part are dropped.
  double slab = 0.0;
  if (end_pieces > 1) {
    const double a0 = 0.5 * circle_spacing;
    slab = std::hypot(a0, hw) - a0;
    if (L - 2.0 * slab < circle_spacing) slab = 0.0;
  }
  const double middle = L - 2.0 * slab;
  const int n = std::max(1, static_cast<int>(std::ceil(middle / circle_spacing - 1e-9)));
  const double a = 0.5 * middle / n;
  for (int i = 0; i < n; ++i)
    pieces_.push_back({-0.5 * L + slab + (2 * i + 1) * a, 0.0, a, hw, std::hypot(a, hw)});
  if (slab > 0.0) {
    // End pieces about square (2 pw across, at most 2 pw deep): an elongated piece would bulge
    // sideways by about its half length at 45 deg.
    const double pw = hw / end_pieces;
    const int rows = std::max(1, static_cast<int>(std::ceil(slab / (2.0 * pw) - 1e-9)));
    const double pd = 0.5 * slab / rows;  // half depth of one end piece
    for (int side = 0; side < 2; ++side)
      for (int q = 0; q < rows; ++q) {
        const double along = side == 0 ? -0.5 * L + (2 * q + 1) * pd : 0.5 * L - (2 * q + 1) * pd;
        for (int j = 0; j < end_pieces; ++j)
          pieces_.push_back({along, -hw + (2 * j + 1) * pw, pd, pw, std::hypot(pd, pw)});
      }
  }
  std::stable_sort(pieces_.begin(), pieces_.end(),
                   [](const CoverPiece& a, const CoverPiece& b) { return a.along < b.along; });
  const int n_chunks = std::max(1, static_cast<int>(std::ceil(L / chunk_length - 1e-9)));
  for (int k = 0; k < n_chunks; ++k) {
    // Pieces whose centre falls in the k-th equal part of the length; the chunk spans them.
    const double lo = -0.5 * L + k * L / n_chunks, hi = -0.5 * L + (k + 1) * L / n_chunks;
    CoverChunk c{0.0, 0.0, static_cast<int>(pieces_.size()), 0};
    for (int i = 0; i < static_cast<int>(pieces_.size()); ++i) {
      const CoverPiece& p = pieces_[i];
      if (p.along < lo || (p.along >= hi && k + 1 < n_chunks)) continue;
      if (c.first > i) {
        c.first = i;
        c.along_min = p.along - p.half_length;
        c.along_max = p.along + p.half_length;
      }
      c.last = i + 1;
      c.along_min = std::min(c.along_min, p.along - p.half_length);
      c.along_max = std::max(c.along_max, p.along + p.half_length);
    }
    if (c.last > c.first) chunks_.push_back(c);
  }
  const double step = 0.5 * std::numbers::pi / rects_per_circle;
  rects_.resize(static_cast<std::size_t>(rects_per_circle));
  for (int j = 0; j < rects_per_circle; ++j) {
    // Exact ends: cos(0) = 1 and sin(pi/2) = 1, so the extreme rectangles reach the full radius.
    rects_[j].half_x = j == 0 ? 1.0 : std::cos(j * step);
    rects_[j].half_y = j == rects_per_circle - 1 ? 1.0 : std::sin((j + 1) * step);
  }
}

}  // namespace dockpilot

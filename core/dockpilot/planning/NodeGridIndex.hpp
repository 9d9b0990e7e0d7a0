#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>
#include <vector>

namespace dockpilot {

/// Spatial hash of tree nodes on square cells of edge `cell` [m], keyed by a world point (x, y).
/// best() finds the nodes of lowest score without scanning the tree: the score must be bounded
/// below by the Euclidean distance from the query point (true for the arc length L_b of a
/// pure-pursuit arc, and for L_p = root path length + L_b), so cells are visited ring by ring and
/// the search stops once no farther ring can hold a better node.
class NodeGridIndex {
 public:
  explicit NodeGridIndex(double cell = 4.0) : cell_(cell) {}

  void clear() {
    cells_.clear();
    count_ = 0;
  }
  void insert(int id, double x, double y);
  /// Removes id stored at (x, y) (the point it was inserted with).
  void erase(int id, double x, double y);
  std::size_t size() const { return count_; }

  /// Up to k node ids of lowest finite score(id), ascending (ties by id); score(id) must be
  /// >= the distance from (x, y) to the node's point. Returns how many nodes were scored.
  int best(double x, double y, int k, const std::function<double(int)>& score,
           std::vector<std::pair<double, int>>& out) const;
  /// The same with score(id, cutoff): once k nodes are held, cutoff is the k-th lowest score,
  /// and score may return +infinity for a node it can show scores above it (a cheap lower
  /// bound first); the result is the same as with the exact score.
  int best(double x, double y, int k, const std::function<double(int, double)>& score,
           std::vector<std::pair<double, int>>& out) const;

 private:
  static std::int64_t key(std::int64_t ix, std::int64_t iy) {
    return (ix << 32) ^ (iy & 0xffffffffLL);
  }
  std::int64_t coord(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }

  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
  std::size_t count_ = 0;
  std::int64_t ix_min_ = std::numeric_limits<std::int64_t>::max(),
               ix_max_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t iy_min_ = std::numeric_limits<std::int64_t>::max(),
               iy_max_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace dockpilot

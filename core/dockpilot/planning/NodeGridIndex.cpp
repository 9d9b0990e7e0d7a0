#include "dockpilot/planning/NodeGridIndex.hpp"

#include <algorithm>

namespace dockpilot {

void NodeGridIndex::insert(int id, double x, double y) {
  const std::int64_t ix = coord(x), iy = coord(y);
  cells_[key(ix, iy)].push_back(id);
  ++count_;
  ix_min_ = std::min(ix_min_, ix);
  ix_max_ = std::max(ix_max_, ix);
  iy_min_ = std::min(iy_min_, iy);
  iy_max_ = std::max(iy_max_, iy);
}

void NodeGridIndex::erase(int id, double x, double y) {
  auto it = cells_.find(key(coord(x), coord(y)));
  if (it == cells_.end()) return;
  auto& v = it->second;
  auto pos = std::find(v.begin(), v.end(), id);
  if (pos == v.end()) return;
  v.erase(pos);
  --count_;
  if (v.empty()) cells_.erase(it);
}

int NodeGridIndex::best(double x, double y, int k, const std::function<double(int)>& score,
                        std::vector<std::pair<double, int>>& out) const {
  return best(x, y, k, std::function<double(int, double)>([&](int id, double) { return score(id); }),
              out);
}

int NodeGridIndex::best(double x, double y, int k,
                        const std::function<double(int, double)>& score,
                        std::vector<std::pair<double, int>>& out) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  out.clear();
  if (count_ == 0 || k <= 0) return 0;
  const std::int64_t cx = coord(x), cy = coord(y);
  // Rings beyond this radius hold no cell of the tree.
  const std::int64_t r_max =
      std::max({cx - ix_min_, ix_max_ - cx, cy - iy_min_, iy_max_ - cy, std::int64_t{0}});
  int scored = 0;
  auto visit = [&](std::int64_t ix, std::int64_t iy) {
    auto it = cells_.find(key(ix, iy));
    if (it == cells_.end()) return;
    for (int id : it->second) {
      ++scored;
      const double sc = score(id, static_cast<int>(out.size()) < k ? kInf : out.back().first);
      if (!std::isfinite(sc)) continue;
      const std::pair<double, int> item{sc, id};
      if (static_cast<int>(out.size()) < k) {
        out.insert(std::upper_bound(out.begin(), out.end(), item), item);
      } else if (item < out.back()) {
        out.pop_back();
        out.insert(std::upper_bound(out.begin(), out.end(), item), item);
      }
    }
  };
  for (std::int64_t r = 0; r <= r_max; ++r) {
    // Every point of ring r is at least (r - 1) cells away from the query point.
    const double lower = static_cast<double>(std::max<std::int64_t>(0, r - 1)) * cell_;
    if (static_cast<int>(out.size()) == k && out.back().first <= lower) break;
    if (r == 0) {
      visit(cx, cy);
      continue;
    }
    for (std::int64_t ix = cx - r; ix <= cx + r; ++ix) {
      visit(ix, cy - r);
      visit(ix, cy + r);
    }
    for (std::int64_t iy = cy - r + 1; iy <= cy + r - 1; ++iy) {
      visit(cx - r, iy);
      visit(cx + r, iy);
    }
  }
  return scored;
}

}  // namespace dockpilot
